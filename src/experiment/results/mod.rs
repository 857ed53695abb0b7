//! The results folder and its on-disk formats: cell records and `experiment.json`
//! ([`record`]), atomic writes ([`atomic`]), the folder with its locks and resume ([`folder`]),
//! the summaries ([`summary`]) and the compact lines with their seal ([`compact`]).
//!
//! ```text
//! <out>/experiment.json        configuration (canonical) and its hash
//! <out>/cells/<key>.json       one record per cell, written atomically
//! <out>/logs/<key>.mcap        one log per cell (if the logging level asks for it)
//! <out>/summary.csv, summary.json, and the computer's summary files
//! <out>/compact/<vocabulary>.jsonl   compact lines (docs/ensemble-results.md), read only
//! ```

pub mod atomic;
pub mod compact;
pub mod error;
pub mod folder;
pub mod record;
pub mod summary;

pub use atomic::{atomic_write, atomic_write_via, sync_dir};
pub use error::StoreError;
pub use folder::{LOCK_PREFIX, ResultsFolder, log_path};
pub use record::{
    CellRecord, EXPERIMENT_FORMAT, EXPERIMENT_FORMAT_WITHOUT_DIGEST, ExperimentRecord, FORMAT,
    FORMAT_WITHOUT_DIGEST, RecordedAxes, Status, Stored, file_sha256, parse_record, sha256_hex,
};
pub use summary::{SUMMARY_FILES, SummaryFile, SummaryRow};
