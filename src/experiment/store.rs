//! The results folder:
//!
//! ```text
//! <out>/experiment.json        configuration (canonical) and its hash
//! <out>/cells/<key>.json       one record per cell, written atomically
//! <out>/logs/<key>.mcap        one log per cell (if the logging level asks for it)
//! <out>/summary.csv, summary.json
//! ```
//!
//! Every file is written to a temporary name in the same folder, synced, renamed and the folder
//! synced, so a kill at any moment leaves either the old file or the new one. A cell counts as
//! done only if its record parses, is for this cell and carries this configuration's hash.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use super::CellId;

/// Version of the cell record layout.
pub const FORMAT: u32 = 1;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    Failed,
    Diverged,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Diverged => "diverged",
        }
    }
}

/// The content of `cells/<key>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellRecord {
    pub format: u32,
    pub experiment: String,
    pub config_hash: String,
    pub cell: CellId,
    pub seed: u64,
    pub status: Status,
    pub reason: Option<String>,
    pub result: serde_json::Value,
}

impl CellRecord {
    /// Whether a stored record stands: failed cells are redone (their failure may be fixed).
    pub fn is_final(&self) -> bool {
        self.status != Status::Failed
    }
}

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
    #[error("{} is in use by another runner (lock file {}); wait for it or use --out DIR", path.display(), lock.display())]
    Locked { path: PathBuf, lock: PathBuf },
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> StoreError + '_ {
    move |e| StoreError::Io {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

/// Makes a folder's entries (a rename) durable. Best effort: not every filesystem can.
pub fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Temporary files start with `.` and contain this, so leftovers are recognised and removed.
const TEMP_MARK: &str = ".tmp-";

/// Test hooks for the reliability tests (docs/reliability.md), read once from the environment:
/// `RUNNER_FAULT_WRITE_LIMIT=N` lets this process write N bytes of result files in all and fails
/// the write that goes past it like a full disk (after writing what fits); and
/// `RUNNER_FAULT_WRITE_DELAY_MS=N` pauses N ms in the middle of every result file, so a test
/// can kill the runner while a file is half written.
struct Faults {
    write_limit: Option<u64>,
    write_delay: std::time::Duration,
}

fn faults() -> &'static Faults {
    static FAULTS: std::sync::OnceLock<Faults> = std::sync::OnceLock::new();
    FAULTS.get_or_init(|| {
        let var = |name: &str| std::env::var(name).ok().and_then(|v| v.trim().parse().ok());
        Faults {
            write_limit: var("RUNNER_FAULT_WRITE_LIMIT"),
            write_delay: std::time::Duration::from_millis(
                var("RUNNER_FAULT_WRITE_DELAY_MS").unwrap_or(0),
            ),
        }
    })
}

/// Bytes written through [`atomic_write`] so far (for `RUNNER_FAULT_WRITE_LIMIT`).
static WRITTEN: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `f`, honouring the test hooks.
fn write_contents(f: &mut File, bytes: &[u8]) -> std::io::Result<()> {
    let faults = faults();
    let allowed = match faults.write_limit {
        None => bytes.len(),
        Some(limit) => {
            let before = WRITTEN.fetch_add(bytes.len() as u64, Ordering::SeqCst);
            limit.saturating_sub(before).min(bytes.len() as u64) as usize
        }
    };
    let (first, rest) = bytes[..allowed].split_at(allowed / 2);
    f.write_all(first)?;
    if !faults.write_delay.is_zero() {
        f.flush()?;
        std::thread::sleep(faults.write_delay);
    }
    f.write_all(rest)?;
    if allowed < bytes.len() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::StorageFull,
            "No space left on device (RUNNER_FAULT_WRITE_LIMIT)",
        ));
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: temp file in the same folder, fsync, rename, fsync dir.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}{TEMP_MARK}{}-{n}", std::process::id()));
    let result = (|| {
        let mut f = File::create(&tmp)?;
        write_contents(&mut f, bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path)(e));
    }
    sync_dir(dir);
    Ok(())
}

/// A complete record of `cell` for config `hash` under `out`, if there is one.
fn read_record(out: &Path, hash: &str, cell: &CellId) -> Option<CellRecord> {
    let bytes = std::fs::read(out.join(Store::cell_file(cell))).ok()?;
    let record: CellRecord = serde_json::from_slice(&bytes).ok()?;
    (record.format == FORMAT && record.config_hash == hash && record.cell == *cell)
        .then_some(record)
}

/// The content of `experiment.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentRecord {
    pub format: u32,
    pub experiment: String,
    pub config_hash: String,
    pub mujoco: String,
    pub computer: String,
    pub config: serde_json::Value,
}

/// An opened results folder, locked for this process.
pub struct Store {
    out: PathBuf,
    experiment: String,
    hash: String,
    _lock: File,
}

impl Store {
    /// Opens (creating if needed) `out` for an experiment with config hash `record.config_hash`:
    /// refuses another configuration's results unless `fresh`, which discards them. Removes
    /// temporary files and unfinished logs an interrupted run left behind.
    pub fn open(out: &Path, record: &ExperimentRecord, fresh: bool) -> Result<Store, StoreError> {
        // Refuse before creating anything (not even the folder or its lock file); checked
        // again under the lock below.
        if out.is_dir() {
            Store::check_folder(out, record, fresh)?;
        }
        std::fs::create_dir_all(out).map_err(|e| StoreError::Io {
            path: out.to_owned(),
            message: format!(
                "cannot create the results folder: {e}; choose another with --out DIR"
            ),
        })?;
        let lock_path = out.join(".lock");
        let lock = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(io_err(&lock_path))?;
        if lock.try_lock().is_err() {
            return Err(StoreError::Locked {
                path: out.to_owned(),
                lock: lock_path,
            });
        }
        Store::check_folder(out, record, fresh)?;
        let store = Store {
            out: out.to_owned(),
            experiment: record.experiment.clone(),
            hash: record.config_hash.clone(),
            _lock: lock,
        };
        store.clean(fresh)?;
        let mut bytes = serde_json::to_vec_pretty(record).expect("JSON serialises");
        bytes.push(b'\n');
        atomic_write(&out.join("experiment.json"), &bytes)?;
        std::fs::create_dir_all(store.cells_dir()).map_err(io_err(&store.cells_dir()))?;
        Ok(store)
    }

    /// Whether `out` may take this configuration's results: it holds the same configuration's
    /// (or, with `fresh`, any configuration's) results, or nothing but runner files.
    fn check_folder(out: &Path, record: &ExperimentRecord, fresh: bool) -> Result<(), StoreError> {
        let meta_path = out.join("experiment.json");
        match std::fs::read(&meta_path) {
            Ok(bytes) => {
                let stored = serde_json::from_slice::<ExperimentRecord>(&bytes)
                    .map(|r| r.config_hash)
                    .unwrap_or_else(|_| "unreadable".into());
                if stored != record.config_hash && !fresh {
                    return Err(StoreError::OtherConfig {
                        path: out.to_owned(),
                        stored,
                        current: record.config_hash.clone(),
                    });
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let ours = |name: &str| {
                    matches!(name, ".lock" | "cells" | "logs")
                        || (name.starts_with('.') && name.contains(TEMP_MARK))
                };
                let foreign = std::fs::read_dir(out)
                    .map_err(io_err(out))?
                    .filter_map(Result::ok)
                    .any(|e| !ours(&e.file_name().to_string_lossy()));
                if foreign {
                    return Err(StoreError::NotResults {
                        path: out.to_owned(),
                    });
                }
            }
            Err(e) => return Err(io_err(&meta_path)(e)),
        }
        Ok(())
    }

    /// Removes leftovers of interrupted runs; with `fresh`, every result too.
    fn clean(&self, fresh: bool) -> Result<(), StoreError> {
        let remove_if = |dir: &Path, pred: &dyn Fn(&str) -> bool| -> Result<(), StoreError> {
            let Ok(entries) = std::fs::read_dir(dir) else {
                return Ok(());
            };
            for entry in entries.filter_map(Result::ok) {
                let name = entry.file_name().to_string_lossy().into_owned();
                if entry.file_type().is_ok_and(|t| t.is_file()) && pred(&name) {
                    std::fs::remove_file(entry.path()).map_err(io_err(&entry.path()))?;
                }
            }
            Ok(())
        };
        let temp = |n: &str| n.starts_with('.') && n.contains(TEMP_MARK);
        remove_if(&self.out, &|n| {
            temp(n) || (fresh && matches!(n, "summary.csv" | "summary.json"))
        })?;
        remove_if(&self.cells_dir(), &|n| {
            temp(n) || (fresh && n.ends_with(".json"))
        })?;
        remove_if(&self.logs_dir(), &|n| {
            temp(n) || n.ends_with(".partial") || (fresh && n.ends_with(".mcap"))
        })?;
        Ok(())
    }

    pub fn out(&self) -> &Path {
        &self.out
    }
    pub fn config_hash(&self) -> &str {
        &self.hash
    }
    pub fn cells_dir(&self) -> PathBuf {
        self.out.join("cells")
    }
    pub fn logs_dir(&self) -> PathBuf {
        self.out.join("logs")
    }
    /// `cells/<key>.json`, relative to the results folder.
    pub fn cell_file(cell: &CellId) -> String {
        format!("cells/{}.json", cell.key())
    }
    pub fn cell_path(&self, cell: &CellId) -> PathBuf {
        self.out.join(Store::cell_file(cell))
    }

    /// The stored record of `cell` if it is complete and of this configuration.
    pub fn load(&self, cell: &CellId) -> Option<CellRecord> {
        read_record(&self.out, &self.hash, cell).filter(|r| r.experiment == self.experiment)
    }

    /// Read-only: how many of `cells` have a final record for config `hash` in `out`.
    pub fn count_complete(out: &Path, hash: &str, cells: &[CellId]) -> usize {
        let stored = std::fs::read(out.join("experiment.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<ExperimentRecord>(&b).ok());
        if stored.is_none_or(|r| r.config_hash != hash) {
            return 0;
        }
        cells
            .iter()
            .filter(|c| read_record(out, hash, c).is_some_and(|r| r.is_final()))
            .count()
    }

    /// Writes a cell's record and returns it as a later run will read it back, so dependent
    /// cells see the same input whether their prerequisite ran now or earlier.
    pub fn write_cell(&self, record: &CellRecord) -> Result<CellRecord, StoreError> {
        let path = self.cell_path(&record.cell);
        let mut bytes = serde_json::to_vec_pretty(record).expect("JSON serialises");
        bytes.push(b'\n');
        atomic_write(&path, &bytes)?;
        serde_json::from_slice(&bytes).map_err(|e| StoreError::Io {
            path,
            message: format!("record does not read back: {e}"),
        })
    }

    /// Writes `summary.json` and `summary.csv` for the cells in grid order; `None` = not done.
    pub fn write_summary(
        &self,
        cells: &[CellId],
        records: &[Option<CellRecord>],
    ) -> Result<(), StoreError> {
        let rows: Vec<SummaryRow> = cells
            .iter()
            .zip(records)
            .map(|(cell, record)| SummaryRow::new(cell, record.as_ref()))
            .collect();
        let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
        let json = serde_json::json!({
            "experiment": self.experiment,
            "config_hash": self.hash,
            "counts": {
                "cells": rows.len(),
                "ok": count("ok"),
                "failed": count("failed"),
                "diverged": count("diverged"),
                "missing": count("missing"),
            },
            "cells": rows,
        });
        let mut bytes = serde_json::to_vec_pretty(&json).expect("JSON serialises");
        bytes.push(b'\n');
        atomic_write(&self.out.join("summary.json"), &bytes)?;
        atomic_write(&self.out.join("summary.csv"), summary_csv(&rows).as_bytes())
    }
}

/// One row of the summaries: identity, status and the result's scalar values by dotted path.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    pub vocabulary: String,
    pub head: String,
    pub ground: String,
    pub status: String,
    pub reason: Option<String>,
    pub file: String,
    pub values: std::collections::BTreeMap<String, serde_json::Value>,
}

/// Nesting depth of result objects flattened into summary columns.
const FLATTEN_DEPTH: usize = 3;

impl SummaryRow {
    fn new(cell: &CellId, record: Option<&CellRecord>) -> SummaryRow {
        let mut values = std::collections::BTreeMap::new();
        if let Some(r) = record {
            flatten("", &r.result, FLATTEN_DEPTH, &mut values);
        }
        SummaryRow {
            vocabulary: cell.vocabulary.clone(),
            head: cell.head.name().into(),
            ground: cell.ground.name(),
            status: record.map_or("missing", |r| r.status.name()).into(),
            reason: record.and_then(|r| r.reason.clone()),
            file: Store::cell_file(cell),
            values,
        }
    }
}

/// Scalars (numbers, booleans, strings) of nested objects, keyed by dotted path; arrays are
/// summarised by their length.
fn flatten(
    prefix: &str,
    v: &serde_json::Value,
    depth: usize,
    out: &mut std::collections::BTreeMap<String, serde_json::Value>,
) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        serde_json::Value::Object(map) if depth > 0 => {
            for (k, v) in map {
                flatten(&key(k), v, depth - 1, out);
            }
        }
        serde_json::Value::Array(items) if !prefix.is_empty() => {
            out.insert(format!("{prefix}.len"), items.len().into());
        }
        serde_json::Value::Number(_)
        | serde_json::Value::Bool(_)
        | serde_json::Value::String(_)
            if !prefix.is_empty() =>
        {
            out.insert(prefix.to_owned(), v.clone());
        }
        _ => {}
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

fn summary_csv(rows: &[SummaryRow]) -> String {
    let columns: std::collections::BTreeSet<&String> =
        rows.iter().flat_map(|r| r.values.keys()).collect();
    let mut out = String::new();
    let header: Vec<String> = ["vocabulary", "head", "ground", "status", "reason", "file"]
        .into_iter()
        .map(str::to_owned)
        .chain(columns.iter().map(|c| csv_field(c)))
        .collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for r in rows {
        let mut fields = vec![
            csv_field(&r.vocabulary),
            csv_field(&r.head),
            csv_field(&r.ground),
            csv_field(&r.status),
            csv_field(r.reason.as_deref().unwrap_or("")),
            csv_field(&r.file),
        ];
        for c in &columns {
            fields.push(match r.values.get(*c) {
                None | Some(serde_json::Value::Null) => String::new(),
                Some(serde_json::Value::String(s)) => csv_field(s),
                Some(other) => csv_field(&other.to_string()),
            });
        }
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        for (raw, cell) in [
            ("plain", "plain"),
            ("a,b", "\"a,b\""),
            ("say \"hi\"", "\"say \"\"hi\"\"\""),
            ("two\nlines", "\"two\nlines\""),
            ("", ""),
        ] {
            assert_eq!(csv_field(raw), cell, "{raw}");
        }
    }

    #[test]
    fn a_results_folder_has_one_runner_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let record = ExperimentRecord {
            format: FORMAT,
            experiment: "x".into(),
            config_hash: "ab".repeat(32),
            mujoco: String::new(),
            computer: String::new(),
            config: serde_json::Value::Null,
        };
        let first = Store::open(dir.path(), &record, false).unwrap();
        let err = Store::open(dir.path(), &record, false).err().unwrap();
        assert!(
            err.to_string().contains("in use by another runner"),
            "{err}"
        );
        drop(first);
        Store::open(dir.path(), &record, false).unwrap();
    }

    #[test]
    fn results_flatten_to_dotted_scalars() {
        let v = serde_json::json!({
            "n": 1, "s": "x", "b": true, "nothing": null,
            "deep": { "a": { "b": 1, "too_deep": { "c": 1 } }, "list": [1, 2] },
        });
        let mut out = std::collections::BTreeMap::new();
        flatten("", &v, FLATTEN_DEPTH, &mut out);
        let keys: Vec<&str> = out.keys().map(String::as_str).collect();
        assert_eq!(keys, ["b", "deep.a.b", "deep.list.len", "n", "s"]);
    }
}
