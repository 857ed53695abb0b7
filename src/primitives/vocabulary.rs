//! Vocabularies: named sets of named primitives, the actions a stand-up sequence is made of.
//!
//! The six of the study live in `experiments/vocabularies.yaml` (design: docs/vocabularies.md).
//! Every way in, the file or serde, goes through the same checks, so a vocabulary in hand is
//! always well formed.

use serde::{Deserialize, Serialize};

use super::{NamedPrimitive, Primitive};

/// Fewest and most primitives a vocabulary may hold (the study's design range).
pub const MIN_PRIMITIVES: usize = 4;
pub const MAX_PRIMITIVES: usize = 8;

/// Why a vocabulary or a vocabulary file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum VocabularyError {
    #[error("vocabulary file: {0}")]
    Yaml(#[from] serde_saphyr::Error),
    #[error("the vocabulary file lists no vocabularies")]
    NoVocabularies,
    #[error("vocabulary name '{0}' appears more than once")]
    DuplicateVocabulary(String),
    #[error(
        "vocabulary '{vocabulary}' has {count} primitives; it needs {MIN_PRIMITIVES} to {MAX_PRIMITIVES}"
    )]
    Size { vocabulary: String, count: usize },
    #[error(
        "vocabulary '{vocabulary}': name '{name}' is empty or has white space or a control character; sequences print names space-separated, and names reach file names and terminals"
    )]
    BadName { vocabulary: String, name: String },
    #[error("vocabulary '{vocabulary}': primitive name '{name}' appears more than once")]
    DuplicatePrimitive { vocabulary: String, name: String },
    #[error(
        "vocabulary '{vocabulary}': '{first}' and '{second}' are both {motors}; one action would count twice"
    )]
    DuplicateMotors {
        vocabulary: String,
        first: String,
        second: String,
        motors: Primitive,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVocabulary {
    name: String,
    primitives: Vec<NamedPrimitive>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVocabularies {
    vocabularies: Vec<RawVocabulary>,
}

/// A named set of 4–8 primitives with distinct names and distinct motor patterns, in file order
/// (the order is the action numbering a learner uses).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "RawVocabulary")]
pub struct Vocabulary {
    name: String,
    primitives: Vec<NamedPrimitive>,
}

impl Vocabulary {
    pub fn new(
        name: impl Into<String>,
        primitives: Vec<NamedPrimitive>,
    ) -> Result<Vocabulary, VocabularyError> {
        let name = name.into();
        let bad_name = |n: &str| {
            n.is_empty()
                || n.chars()
                    .any(|c| c.is_whitespace() || crate::text::acts_on_terminal(c))
        };
        if bad_name(&name) {
            return Err(VocabularyError::BadName {
                vocabulary: name.clone(),
                name,
            });
        }
        if !(MIN_PRIMITIVES..=MAX_PRIMITIVES).contains(&primitives.len()) {
            return Err(VocabularyError::Size {
                vocabulary: name,
                count: primitives.len(),
            });
        }
        for (i, p) in primitives.iter().enumerate() {
            if bad_name(&p.name) {
                return Err(VocabularyError::BadName {
                    vocabulary: name,
                    name: p.name.clone(),
                });
            }
            if let Some(earlier) = primitives[..i].iter().find(|q| q.name == p.name) {
                return Err(VocabularyError::DuplicatePrimitive {
                    vocabulary: name,
                    name: earlier.name.clone(),
                });
            }
            if let Some(earlier) = primitives[..i].iter().find(|q| q.motors == p.motors) {
                return Err(VocabularyError::DuplicateMotors {
                    vocabulary: name,
                    first: earlier.name.clone(),
                    second: p.name.clone(),
                    motors: p.motors,
                });
            }
        }
        Ok(Vocabulary { name, primitives })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn primitives(&self) -> &[NamedPrimitive] {
        &self.primitives
    }

    /// The primitive a sequence step names.
    pub fn get(&self, name: &str) -> Option<&Primitive> {
        self.primitives
            .iter()
            .find(|p| p.name == name)
            .map(|p| &p.motors)
    }
}

impl TryFrom<RawVocabulary> for Vocabulary {
    type Error = VocabularyError;

    fn try_from(raw: RawVocabulary) -> Result<Vocabulary, VocabularyError> {
        Vocabulary::new(raw.name, raw.primitives)
    }
}

/// The vocabularies of a study, with distinct names, in file order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Vocabularies {
    vocabularies: Vec<Vocabulary>,
}

impl Vocabularies {
    /// V1–V6 of `experiments/vocabularies.yaml`, compiled in.
    pub fn builtin() -> Vocabularies {
        Vocabularies::from_yaml(include_str!("../../experiments/vocabularies.yaml"))
            .expect("experiments/vocabularies.yaml is valid")
    }

    pub fn from_yaml(yaml: &str) -> Result<Vocabularies, VocabularyError> {
        // Raw first, so a rule broken inside a vocabulary comes back as its own variant.
        let raw: RawVocabularies = serde_saphyr::from_str(yaml)?;
        Vocabularies::new(
            raw.vocabularies
                .into_iter()
                .map(Vocabulary::try_from)
                .collect::<Result<_, _>>()?,
        )
    }

    pub fn new(vocabularies: Vec<Vocabulary>) -> Result<Vocabularies, VocabularyError> {
        if vocabularies.is_empty() {
            return Err(VocabularyError::NoVocabularies);
        }
        for (i, v) in vocabularies.iter().enumerate() {
            if vocabularies[..i].iter().any(|w| w.name == v.name) {
                return Err(VocabularyError::DuplicateVocabulary(v.name.clone()));
            }
        }
        Ok(Vocabularies { vocabularies })
    }

    pub fn all(&self) -> &[Vocabulary] {
        &self.vocabularies
    }

    pub fn get(&self, name: &str) -> Option<&Vocabulary> {
        self.vocabularies.iter().find(|v| v.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::Level;

    fn yaml(body: &str) -> String {
        format!("vocabularies:\n{body}")
    }

    const FOUR: &str = "    primitives:\n      - { name: a, motors: \"000000\" }\n      - { name: b, motors: \"++++00\" }\n      - { name: c, motors: \"----00\" }\n      - { name: d, motors: \"0000x+\" }\n";

    #[test]
    fn builtin_file_holds_v1_to_v6() {
        let v = Vocabularies::builtin();
        let names: Vec<&str> = v.all().iter().map(Vocabulary::name).collect();
        assert_eq!(names, ["V1", "V2", "V3", "V4", "V5", "V6"]);
        for voc in v.all() {
            // Every vocabulary can reach the home posture of the legs (needed to stand).
            assert!(
                voc.primitives()
                    .iter()
                    .any(|p| p.motors.legs().iter().all(|&l| l == Level::Mid)),
                "{} has no primitive with all legs mid",
                voc.name()
            );
        }
    }

    #[test]
    fn get_finds_primitives_by_name() {
        let v = Vocabularies::from_yaml(&yaml(&format!("  - name: T\n{FOUR}"))).unwrap();
        let t = v.get("T").unwrap();
        assert_eq!(
            t.get("b").map(ToString::to_string).as_deref(),
            Some("++++00")
        );
        assert!(t.get("z").is_none());
        assert!(v.get("U").is_none());
    }

    #[test]
    fn rejects_malformed_files() {
        let three = "    primitives:\n      - { name: a, motors: \"000000\" }\n      - { name: b, motors: \"++++00\" }\n      - { name: c, motors: \"----00\" }\n";
        let dup_name = FOUR.replace("name: d", "name: a");
        let dup_motors = FOUR.replace("0000x+", "++++00");
        let bad_motor = FOUR.replace("0000x+", "0000y+");
        let spaced = FOUR.replace("name: d", "name: \"d e\"");
        type Check = fn(&VocabularyError) -> bool;
        let cases: Vec<(String, Check)> = vec![
            (yaml(&format!("  - name: T\n{three}")), |e| {
                matches!(e, VocabularyError::Size { count: 3, .. })
            }),
            (yaml(&format!("  - name: T\n{dup_name}")), |e| {
                matches!(e, VocabularyError::DuplicatePrimitive { .. })
            }),
            (
                yaml(&format!("  - name: T\n{dup_motors}")),
                |e| matches!(e, VocabularyError::DuplicateMotors { first, second, .. } if first == "b" && second == "d"),
            ),
            (yaml(&format!("  - name: T\n{spaced}")), |e| {
                matches!(e, VocabularyError::BadName { .. })
            }),
            (
                yaml(&format!("  - name: T\n{FOUR}  - name: T\n{FOUR}")),
                |e| matches!(e, VocabularyError::DuplicateVocabulary(n) if n == "T"),
            ),
            ("vocabularies: []\n".into(), |e| {
                matches!(e, VocabularyError::NoVocabularies)
            }),
            (yaml(&format!("  - name: T\n{bad_motor}")), |e| {
                e.to_string().contains("position 5")
            }),
            (
                yaml(&format!("  - name: T\n    colour: red\n{FOUR}")),
                |e| matches!(e, VocabularyError::Yaml(_)),
            ),
        ];
        for (text, check) in cases {
            let err = Vocabularies::from_yaml(&text).expect_err(&text);
            assert!(check(&err), "{text}\n→ {err}");
        }
    }

    #[test]
    fn nine_primitives_are_too_many() {
        let prims: Vec<NamedPrimitive> = [
            "000000", "+00000", "-00000", "0+0000", "0-0000", "00+000", "00-000", "000+00",
            "000-00",
        ]
        .iter()
        .enumerate()
        .map(|(i, m)| NamedPrimitive {
            name: format!("p{i}"),
            motors: m.parse().unwrap(),
        })
        .collect();
        assert!(Vocabulary::new("T", prims[..8].to_vec()).is_ok());
        assert!(matches!(
            Vocabulary::new("T", prims),
            Err(VocabularyError::Size { count: 9, .. })
        ));
    }
}
