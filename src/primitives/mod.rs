//! Motor primitives, vocabularies and the paper's classification indices (Section 2).
//!
//! Pure logic on the six motors' discrete levels: nothing here touches the simulator, so the
//! indices and the vocabulary file are checked by fast unit tests.

pub mod execute;
pub mod grammar;
pub mod indices;
pub mod primitive;
pub mod vocabulary;

pub use execute::{commanded_targets, execute, execute_observed};
pub use indices::{IndexTable, PrimitiveIndices, Ratio, VocabularyIndices};
pub use primitive::{Level, NamedPrimitive, Primitive, PrimitiveError};
pub use vocabulary::{Vocabularies, Vocabulary, VocabularyError};
