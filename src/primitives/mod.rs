//! Motor primitives, vocabularies and the paper's classification indices (Section 2).
//!
//! Mostly pure logic on the six motors' discrete levels (primitive, vocabulary, indices,
//! grammar), checked by fast unit tests; `execute` is the one path that runs a primitive on the
//! robot and `transitions` remembers its decision steps for everything that simulates them.

pub mod execute;
pub mod grammar;
pub mod indices;
pub mod primitive;
pub mod task;
pub mod transitions;
pub mod vocabulary;

pub use execute::{Stop, commanded_targets, execute, execute_observed};
pub use indices::{IndexTable, PrimitiveIndices, Ratio, VocabularyIndices};
pub use primitive::{Level, NamedPrimitive, Primitive, PrimitiveError};
pub use task::StandUpTask;
pub use transitions::{Path, StartId, StepRecord, StoreStats, TransitionStore, decision_step};
pub use vocabulary::{Vocabularies, Vocabulary, VocabularyError};
