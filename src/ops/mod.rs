//! Operations on results folders and logs, one per subcommand that is not a run (as cargo keeps
//! them in `ops`): each `src/bin/runner/commands/*.rs` parses its arguments, calls one of these
//! and prints.

pub mod compare;
pub mod ensemble_compact;
pub mod ensemble_verify;
pub mod film;
pub mod initial_export;
pub mod merge;
pub mod physics_variants;
pub mod upgrade;
