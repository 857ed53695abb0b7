//! The generic grid runner: experiment files ([`config`]), the plan of cells and its shards
//! ([`plan`]), the results folder and its formats ([`results`]), MCAP logs ([`log`]), the
//! interface to what a cell computes ([`computer`]) and the scheduler ([`schedule`]).
//!
//! A *cell* is one (vocabulary, head, ground) combination. What a cell computes is behind
//! [`CellComputer`], so the scheduling, storage, resume and logging here are independent of the
//! analyses; nothing here imports the paper's modules (`cell`, `learning`, `diversity`,
//! `paper`). The CLI picks the computer (`src/bin/runner/commands/mod.rs`, `cell_computer`).
//!
//! Determinism: a cell's inputs are the experiment, its identity, a seed derived from (experiment
//! seed, cell identity) alone, and — for a cell with a prerequisite — the prerequisite's record
//! exactly as stored on disk. Thread count, completion order and interruptions cannot change them.

pub mod computer;
pub mod config;
pub mod log;
pub mod plan;
pub mod progress;
pub mod results;
pub mod schedule;

pub use computer::{
    CellComputer, CellContext, CellError, CellOutput, LogKind, ModelCache, config_hash,
};
pub use config::{ConfigError, Experiment, LogLevel};
pub use log::{CellLog, FrameScalars, LogError};
pub use plan::{CellEstimate, CellId, cell_seed, sub_seed};
pub use results::{CellRecord, Status, log_path};
pub use schedule::{RunError, RunOptions, RunReport, check, compute_cell, plan, run};
