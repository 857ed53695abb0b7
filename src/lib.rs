//! MiniDog6M experiment runner: reproduces "Standing up with motor primitives".
//!
//! Layers, each using only those above it in this list: [`mujoco`] (FFI and safe types) ←
//! [`robot`] (MiniDog6M, servos, grounds, gait, postures, knockdown) ← [`search`] ←
//! [`experiment`] (experiment files, the grid scheduler, results, MCAP logs; it reaches the
//! analyses only through its `CellComputer` trait). See ARCHITECTURE.md.

pub mod bench;
pub mod experiment;
pub mod mujoco;
pub mod robot;
pub mod search;
