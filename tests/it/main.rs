//! The integration tests (the library API and the `runner` binary) as one test binary, one
//! module per subject: a library edit relinks one binary instead of one per subject.
//!
//! The modules share one process. A test that needs the process to itself (one that measures
//! the process's resident memory) re-runs itself alone in a child process of this binary with
//! [`common::alone`]. One subject's tests: `cargo test --release --test it shard::`; one test:
//! `cargo test --release --test it -- --exact shard::groups_follow_the_computers_prerequisites`.

mod common;

mod architecture;
mod bad_input;
mod cli;
mod compact;
mod compare;
mod config_all_vocabularies;
mod crash_resume;
mod ensemble_sample;
mod experiment_config;
mod experiment_runner;
mod faults;
mod foundation;
mod fuzz_config;
mod gait;
mod initial_export;
mod integrity;
mod knockdown;
mod learning;
mod long_run;
mod mcap_log;
mod physics;
mod render;
mod replay;
mod runner_cli;
mod search;
mod shard;
mod shared_simulation;
mod smoke_grid;
mod standing;
mod table2_committed;
