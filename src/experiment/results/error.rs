//! Why a results folder could not be read or written.

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{}: {message}", path.display())]
    Io { path: PathBuf, message: String },
    #[error(
        "{} holds results of another configuration (config hash {} there, {} now); re-run \
         with --fresh to discard them, or write elsewhere with --out DIR",
        path.display(), short(stored), short(current)
    )]
    OtherConfig {
        path: PathBuf,
        stored: String,
        current: String,
    },
    #[error(
        "{} is not empty and is not a results folder (it has no experiment.json); choose \
         another folder with --out DIR",
        path.display()
    )]
    NotResults { path: PathBuf },
    #[error(
        "{} has {what} but no experiment.json: it was deleted or never written, so the results \
         there cannot be checked against a configuration; run again with --fresh to discard \
         them, or restore {}",
        path.display(), path.join("experiment.json").display()
    )]
    Orphaned { path: PathBuf, what: String },
    #[error("{} is in use by another runner (lock file {}); wait for it or use --out DIR", path.display(), lock.display())]
    Locked { path: PathBuf, lock: PathBuf },
    #[error("{} is in use by {why} (lock file {}); wait for it or use --out DIR", path.display(), lock.display())]
    Busy {
        path: PathBuf,
        lock: PathBuf,
        why: String,
    },
    /// `runner upgrade` refused the folder (the message says why and what to do).
    #[error("{message}")]
    Upgrade { message: String },
    /// A compact file that cannot be read (the message names the file and line).
    #[error("{0}")]
    Compact(String),
}

pub(super) fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}

pub(crate) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> StoreError + '_ {
    move |e| StoreError::Io {
        path: path.to_owned(),
        message: e.to_string(),
    }
}
