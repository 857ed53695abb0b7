//! MiniDog6M experiment runner: reproduces "Standing up with motor primitives".
//!
//! Layers, each using only those above it in this list: [`mujoco`] (FFI and safe types) ←
//! [`robot`] (MiniDog6M, servos, grounds, gait, postures, knockdown). See ARCHITECTURE.md.

pub mod bench;
pub mod learning;
pub mod mujoco;
pub mod robot;
pub mod search;
