//! The experiment file as written: the schema serde reads (`deny_unknown_fields`), before any
//! included file is resolved.

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

use serde::{Deserialize, Deserializer};
use serde_saphyr::Spanned;

use super::scalars::{
    Depth, Episodes, Flag, HeadName, Jobs, LogLevelFile, MemoryBytes, Name, Seconds, Seed, Seeds,
    Timestep, Unit, Written,
};
use crate::robot::Ground;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ExperimentFile {
    pub(super) name: Name,
    pub(super) seed: Seed,
    #[serde(default)]
    pub(super) jobs: Option<Jobs>,
    pub(super) grid: GridFile,
    pub(super) search: SearchFile,
    #[serde(default)]
    pub(super) gait: Option<Spanned<PathBuf>>,
    #[serde(default)]
    pub(super) knockdown: Option<Overrides>,
    #[serde(default)]
    pub(super) servo: Option<Overrides>,
    #[serde(default)]
    pub(super) criteria: Option<Overrides>,
    #[serde(default)]
    pub(super) learning: Option<Spanned<LearningFile>>,
    #[serde(default)]
    pub(super) logging: LogLevelFile,
    pub(super) vocabularies: Spanned<serde_json::Value>,
    #[serde(default)]
    pub(super) mjcf: Option<Spanned<PathBuf>>,
    #[serde(default)]
    pub(super) physics: Option<PhysicsFile>,
}

/// `physics:` — overrides of the MJCF's physics for every head, and per head.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PhysicsFile {
    #[serde(default)]
    pub(super) timestep: Option<Timestep>,
    #[serde(default)]
    pub(super) memory_bytes: Option<MemoryBytes>,
    #[serde(default)]
    pub(super) heads: BTreeMap<HeadName, PhysicsHeadFile>,
    // The robot's physical parameters (docs/physics.md), for every head alike.
    #[serde(default)]
    pub(super) friction: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) servo_kp: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) servo_kv: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) servo_torque: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) armature: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) joint_damping: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) leg_spring: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) head_mass: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) contact_timeconst: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PhysicsHeadFile {
    #[serde(default)]
    pub(super) timestep: Option<Timestep>,
    #[serde(default)]
    pub(super) memory_bytes: Option<MemoryBytes>,
}

/// Field-by-field replacements of a parameter struct's defaults.
pub(super) type Overrides = BTreeMap<String, Spanned<Written>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GridFile {
    /// A list of names, or `all`; see [`VocabularyAxis`].
    pub(super) vocabularies: Spanned<VocabularyAxis>,
    pub(super) heads: Spanned<Vec<Spanned<HeadName>>>,
    pub(super) grounds: Spanned<Vec<Spanned<Ground>>>,
}

/// `grid.vocabularies` as written: names of vocabularies in the vocabularies document (each with
/// its location, for the errors about it), or `all`: every vocabulary the document defines, in
/// its order (expanded to the names once the document is read, see [`all_vocabularies`]).
#[derive(Debug)]
pub(super) enum VocabularyAxis {
    All,
    Listed(Vec<Spanned<Name>>),
}

pub(super) const VOCABULARY_AXIS_RULE: &str = "valid: a list of vocabulary names such as [V1, V2], or all \
     (every vocabulary of the vocabularies document, in its order)";

/// Accepts a sequence of names or the string `all`, without buffering (serde-saphyr's [`Spanned`]
/// locations of the listed names survive only if they are read straight from the YAML).
pub(super) struct VocabularyAxisVisitor;

impl<'de> serde::de::Visitor<'de> for VocabularyAxisVisitor {
    type Value = VocabularyAxis;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a list of vocabulary names, or all")
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> Result<VocabularyAxis, A::Error> {
        let mut names = Vec::new();
        while let Some(name) = seq.next_element::<Spanned<Name>>()? {
            names.push(name);
        }
        Ok(VocabularyAxis::Listed(names))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<VocabularyAxis, E> {
        if v == "all" {
            return Ok(VocabularyAxis::All);
        }
        Err(E::custom(format!(
            "grid.vocabularies: '{v}' is neither a list of vocabulary names nor all; \
             {VOCABULARY_AXIS_RULE}"
        )))
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<VocabularyAxis, E> {
        Err(not_an_axis("an empty value"))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, _: A) -> Result<VocabularyAxis, A::Error> {
        Err(not_an_axis("a mapping"))
    }
}

pub(super) fn not_an_axis<E: serde::de::Error>(what: impl fmt::Display) -> E {
    E::custom(format!(
        "grid.vocabularies: {what} is neither a list of vocabulary names nor all; \
         {VOCABULARY_AXIS_RULE}"
    ))
}

impl<'de> Deserialize<'de> for VocabularyAxis {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(VocabularyAxisVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SearchFile {
    pub(super) depth: Depth,
    pub(super) hold_s: Spanned<Seconds>,
    #[serde(default = "yes")]
    pub(super) sensitivity: Flag,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LearningFile {
    #[serde(default = "yes")]
    pub(super) enabled: Flag,
    #[serde(default)]
    pub(super) epsilon: Option<Unit>,
    #[serde(default)]
    pub(super) alpha: Option<Unit>,
    #[serde(default)]
    pub(super) gamma: Option<Unit>,
    #[serde(default)]
    pub(super) lambda: Option<Unit>,
    #[serde(default)]
    pub(super) seeds: Option<Seeds>,
    #[serde(default)]
    pub(super) episodes: Option<Episodes>,
    #[serde(default)]
    pub(super) grounds: Option<Vec<Spanned<Ground>>>,
}

pub(super) fn yes() -> Flag {
    Flag(true)
}
