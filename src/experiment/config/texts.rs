//! Text that must stay text: scalars of a vocabularies document that YAML would retype (a plain
//! `000000` is the number 0) are refused with the advice to quote them.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Deserializer};
use serde_saphyr::{Location, Spanned};

use super::ConfigError;
use super::ranges;
use super::wording::{shown, source_at};

/// A scalar of a vocabularies document that must be text, as YAML typed it: a plain `000000`
/// is the number 0 to YAML (and to the JSON the configuration is stored as), so it is refused
/// with the advice to quote it rather than silently stored as `0.0`.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Typed {
    Text,
    /// What YAML read instead, e.g. "the number 0".
    Other(String),
}

pub(super) struct TypedVisitor;

impl<'de> serde::de::Visitor<'de> for TypedVisitor {
    type Value = Typed;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("text")
    }
    fn visit_str<E: serde::de::Error>(self, _: &str) -> Result<Typed, E> {
        Ok(Typed::Text)
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<Typed, E> {
        Ok(Typed::Other(format!("the boolean {v}")))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Typed, E> {
        Ok(Typed::Other(format!("the number {v}")))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Typed, E> {
        Ok(Typed::Other(format!("the number {v}")))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Typed, E> {
        Ok(Typed::Other(format!("the number {}", ranges::num(v))))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<Typed, E> {
        Ok(Typed::Other("null (no value)".into()))
    }
    // Lists and mappings are the vocabulary parser's to report (a wrong shape, not a type).
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Typed, A::Error> {
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {}
        Ok(Typed::Text)
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Typed, A::Error> {
        while map
            .next_entry::<serde::de::IgnoredAny, serde::de::IgnoredAny>()?
            .is_some()
        {}
        Ok(Typed::Text)
    }
}

impl<'de> Deserialize<'de> for Typed {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match d.deserialize_any(TypedVisitor) {
            Err(e) if e.to_string().starts_with("non-finite float") => {
                Ok(Typed::Other("a number that is not finite".into()))
            }
            other => other,
        }
    }
}

pub(super) fn untyped() -> Spanned<Typed> {
    Spanned::new(Typed::Text, Location::UNKNOWN, Location::UNKNOWN)
}

#[derive(Deserialize)]
pub(super) struct TypedPrimitive {
    #[serde(default = "untyped")]
    pub(super) name: Spanned<Typed>,
    #[serde(default = "untyped")]
    pub(super) motors: Spanned<Typed>,
}

#[derive(Deserialize)]
pub(super) struct TypedVocabulary {
    #[serde(default = "untyped")]
    pub(super) name: Spanned<Typed>,
    #[serde(default)]
    pub(super) primitives: Vec<TypedPrimitive>,
}

#[derive(Deserialize)]
pub(super) struct TypedDocument {
    #[serde(default)]
    pub(super) vocabularies: Vec<TypedVocabulary>,
}

/// Refuses a vocabulary name, primitive name or motor string that YAML reads as something
/// other than text (`motors: 000000`, `name: 1e3`, `name: true`, `motors: ~`), at its location
/// in `text` (the vocabularies file, or the experiment file for inline vocabularies), showing
/// what the user wrote and how to quote it. A document of another shape is left to the
/// vocabulary parser, which says what is wrong with it.
pub(super) fn check_texts(path: &Path, text: &str) -> Result<(), ConfigError> {
    let Ok(doc) = serde_saphyr::from_str::<TypedDocument>(text) else {
        return Ok(());
    };
    let refuse = |what: &str, v: &Spanned<Typed>| -> Result<(), ConfigError> {
        let Typed::Other(read_as) = &v.value else {
            return Ok(());
        };
        let written = source_at(text, v.referenced);
        let message = if written.is_empty() {
            match what {
                "motors" => {
                    "motors has no value; write the six symbols in quotes, e.g. '000000'".to_owned()
                }
                _ => format!(
                    "{what} has no value; write one, in quotes if it could be read as a number"
                ),
            }
        } else {
            format!(
                "{what} {} is read by YAML as {read_as}; quote it: '{}'",
                shown(&written),
                shown(&written.replace('\'', "''"))
            )
        };
        Err(ConfigError::at(path, v.referenced, message))
    };
    for v in &doc.vocabularies {
        refuse("vocabulary name", &v.name)?;
        for p in &v.primitives {
            refuse("primitive name", &p.name)?;
            refuse("motors", &p.motors)?;
        }
    }
    Ok(())
}
