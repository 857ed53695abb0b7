//! MiniDog6M experiment runner: reproduces "Standing up with motor primitives".
//!
//! Layers, each using only those above it in this list: [`mujoco`] (FFI and safe types) ←
//! [`robot`] (MiniDog6M, servos, grounds, gait, postures, knockdown, standing) ← [`primitives`]
//! (motor primitives, vocabularies, Co and Flx) ← [`search`], [`diversity`] (the BDI),
//! [`robustness`] ← [`cell`] (one grid cell) ← [`experiment`] (experiment files, the grid
//! scheduler, results, MCAP logs; it reaches the cells through its `CellComputer` trait) ←
//! [`bench`]. See ARCHITECTURE.md.

pub mod bench;
pub mod cell;
pub mod diversity;
pub mod experiment;
pub mod files;
pub mod interval;
pub mod learning;
pub mod mujoco;
pub mod ops;
pub mod paper;
pub mod primitives;
pub mod report;
pub mod robot;
pub mod robustness;
pub mod search;
pub mod text;
