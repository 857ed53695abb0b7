//! The results folder:
//!
//! ```text
//! <out>/experiment.json        configuration (canonical) and its hash
//! <out>/cells/<key>.json       one record per cell, written atomically
//! <out>/logs/<key>.mcap        one log per cell (if the logging level asks for it)
//! <out>/summary.csv, summary.json
//! <out>/learning_curves.csv, learning_evaluations.csv   per-episode learning, tidy long format
//! <out>/compact/<vocabulary>.jsonl   compact lines (docs/ensemble-results.md), read only
//! ```
//!
//! Every file is written to a temporary name in the same folder, synced, renamed and the folder
//! synced, so a kill at any moment leaves either the old file or the new one. A cell counts as
//! done only if its record parses, is for this cell and carries this configuration's hash, or,
//! with no record, if a compact line of its vocabulary's file carries this hash and a final
//! status ([`Store::load_compact`]; a run never writes compact files, `runner ensemble compact`
//! does).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use super::CellId;
use super::compact::{self, CompactCell};
use super::shard::Shard;
use crate::robot::{Ground, Head};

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
    /// Why the cell wrote no MCAP log although its experiment logs (absent when it wrote one,
    /// or when the experiment logs nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log: Option<String>,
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
    #[error("{} is in use by {why} (lock file {}); wait for it or use --out DIR", path.display(), lock.display())]
    Busy {
        path: PathBuf,
        lock: PathBuf,
        why: String,
    },
    /// A compact file that cannot be read (the message names the file and line).
    #[error("{0}; fix or remove the file (a run recomputes the cells it held)")]
    Compact(String),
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

/// `<host>-<pid>`: unique among the processes that may share a folder on shared storage.
fn process_token() -> &'static str {
    static TOKEN: OnceLock<String> = OnceLock::new();
    TOKEN.get_or_init(|| {
        let host: String = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .unwrap_or_default()
            .chars()
            .filter(|c| c.is_ascii_alphanumeric() || *c == '-')
            .take(64)
            .collect();
        format!("{host}-{}", std::process::id())
    })
}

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
    static FAULTS: OnceLock<Faults> = OnceLock::new();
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
    let tmp = dir.join(format!(".{name}{TEMP_MARK}{}-{n}", process_token()));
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
    parse_record(
        &std::fs::read(out.join(Store::cell_file(cell))).ok()?,
        hash,
        cell,
    )
}

/// A record's file: pretty JSON and a newline.
fn record_bytes(record: &CellRecord) -> Vec<u8> {
    let mut bytes = serde_json::to_vec_pretty(record).expect("JSON serialises");
    bytes.push(b'\n');
    bytes
}

/// The record in `bytes` if it is a complete record of `cell` for config `hash`.
pub fn parse_record(bytes: &[u8], hash: &str, cell: &CellId) -> Option<CellRecord> {
    let record: CellRecord = serde_json::from_slice(bytes).ok()?;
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

impl ExperimentRecord {
    /// The bytes of `experiment.json`: pretty JSON and a newline.
    pub fn file_bytes(&self) -> Vec<u8> {
        let mut bytes = serde_json::to_vec_pretty(self).expect("JSON serialises");
        bytes.push(b'\n');
        bytes
    }

    /// Reads `<dir>/experiment.json`; the error names the file (and what to check).
    pub fn read(dir: &Path) -> Result<ExperimentRecord, (PathBuf, String)> {
        let meta = dir.join("experiment.json");
        let bytes = std::fs::read(&meta).map_err(|e| {
            let why =
                format!("{e}; is this a results folder (runner <experiment.yaml> --out DIR)?");
            (meta.clone(), why)
        })?;
        serde_json::from_slice(&bytes).map_err(|e| (meta, format!("not an experiment record: {e}")))
    }

    /// The grid's axes as recorded, each in file order.
    pub fn grid_axes(&self) -> Result<RecordedAxes, String> {
        let grid = &self.config["grid"];
        let names = |key: &str| -> Result<Vec<String>, String> {
            grid[key]
                .as_array()
                .ok_or_else(|| format!("config.grid.{key} is not a list"))?
                .iter()
                .map(|v| {
                    v.as_str()
                        .map(str::to_owned)
                        .ok_or_else(|| format!("config.grid.{key} holds a non-string"))
                })
                .collect()
        };
        let heads = names("heads")?
            .iter()
            .map(|h| h.parse::<Head>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("config.grid.heads: {e}"))?;
        let grounds = names("grounds")?
            .iter()
            .map(|g| g.parse::<Ground>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("config.grid.grounds: {e}"))?;
        Ok(RecordedAxes {
            vocabularies: names("vocabularies")?,
            heads,
            grounds,
        })
    }
}

/// A results folder's grid axes as `experiment.json` records them.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedAxes {
    pub vocabularies: Vec<String>,
    pub heads: Vec<Head>,
    pub grounds: Vec<Ground>,
}

/// An opened results folder, locked for this process.
pub struct Store {
    out: PathBuf,
    experiment: String,
    hash: String,
    /// The shard this process runs; `None`: the whole folder is ours.
    shard: Option<Shard>,
    _locks: Vec<File>,
}

/// The lock files (empty; only their locks matter). `.lock`: held exclusively by a run of the
/// whole grid or a merge, shared by shard runs. `.lock-meta`: held by a shard run while it reads
/// or writes `experiment.json` and the summaries. `.lock-of-<N>`: shared by every shard run of an
/// N-way partition. `.lock-shard-<I>-of-<N>`: held by the run of shard I/N.
pub const LOCK_PREFIX: &str = ".lock";

fn open_lock(path: &Path) -> Result<File, StoreError> {
    File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(path)
        .map_err(io_err(path))
}

/// Whether another process holds a lock on `file` (found by trying to take it exclusively).
fn held_elsewhere(file: &File) -> bool {
    match file.try_lock() {
        Ok(()) => {
            let _ = file.unlock();
            false
        }
        Err(_) => true,
    }
}

/// Refuses another configuration's results (unless `fresh`) and folders that are not results.
fn check_folder(out: &Path, record: &ExperimentRecord, fresh: bool) -> Result<(), StoreError> {
    let meta_path = out.join("experiment.json");
    let compare = |bytes: &[u8]| {
        let stored = serde_json::from_slice::<ExperimentRecord>(bytes)
            .map(|r| r.config_hash)
            .unwrap_or_else(|_| "unreadable".into());
        if stored != record.config_hash && !fresh {
            return Err(StoreError::OtherConfig {
                path: out.to_owned(),
                stored,
                current: record.config_hash.clone(),
            });
        }
        Ok(())
    };
    match std::fs::read(&meta_path) {
        Ok(bytes) => compare(&bytes),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let ours = |name: &str| {
                matches!(name, "cells" | "logs")
                    || name.starts_with(LOCK_PREFIX)
                    || (name.starts_with('.') && name.contains(TEMP_MARK))
            };
            let names: Vec<String> = std::fs::read_dir(out)
                .map_err(io_err(out))?
                .filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            // A shard starting beside another may see the other's experiment.json appear
            // between the read above and the listing: then it is a results folder after all.
            if names.iter().any(|n| n == "experiment.json") {
                return match std::fs::read(&meta_path) {
                    Ok(bytes) => compare(&bytes),
                    Err(e) => Err(io_err(&meta_path)(e)),
                };
            }
            if names.iter().any(|n| !ours(n)) {
                return Err(StoreError::NotResults {
                    path: out.to_owned(),
                });
            }
            Ok(())
        }
        Err(e) => Err(io_err(&meta_path)(e)),
    }
}

/// Creates the results folder, with a message that says what to do if it cannot be.
fn create_results_dir(out: &Path) -> Result<(), StoreError> {
    std::fs::create_dir_all(out).map_err(|e| StoreError::Io {
        path: out.to_owned(),
        message: format!("cannot create the results folder: {e}; choose another with --out DIR"),
    })
}

impl Store {
    /// Opens (creating if needed) `out` for an experiment with config hash `record.config_hash`:
    /// refuses another configuration's results unless `fresh`, which discards them. Removes
    /// temporary files and unfinished logs an interrupted run left behind. Holds the folder
    /// exclusively: no other run or shard may use it meanwhile.
    pub fn open(out: &Path, record: &ExperimentRecord, fresh: bool) -> Result<Store, StoreError> {
        // Refuse before creating anything (not even the folder or its lock file); checked
        // again under the lock below.
        if out.is_dir() {
            check_folder(out, record, fresh)?;
        }
        create_results_dir(out)?;
        let lock_path = out.join(LOCK_PREFIX);
        let lock = open_lock(&lock_path)?;
        if lock.try_lock().is_err() {
            return Err(StoreError::Locked {
                path: out.to_owned(),
                lock: lock_path,
            });
        }
        let store = Store {
            out: out.to_owned(),
            experiment: record.experiment.clone(),
            hash: record.config_hash.clone(),
            shard: None,
            _locks: vec![lock],
        };
        check_folder(out, record, fresh)?;
        store.clean(fresh, None)?;
        store.write_meta(record)?;
        Ok(store)
    }

    /// Opens `out` for shard `shard`, whose cells are `cells`: other shards of the same
    /// partition may use the folder at the same time (each writes only its own cells' files;
    /// `experiment.json` and the summaries are written under `.lock-meta`). Refuses a folder in
    /// use by a whole-grid run, a merge, the same shard, or shards of another partition, whose
    /// cells would overlap. Removes only this shard's leftovers; never discards results.
    pub fn open_shard(
        out: &Path,
        record: &ExperimentRecord,
        shard: Shard,
        cells: &[CellId],
    ) -> Result<Store, StoreError> {
        if out.is_dir() {
            check_folder(out, record, false)?;
        }
        create_results_dir(out)?;
        let busy = |lock: PathBuf, why: String| StoreError::Busy {
            path: out.to_owned(),
            lock,
            why,
        };
        let main_path = out.join(LOCK_PREFIX);
        let main = open_lock(&main_path)?;
        if main.try_lock_shared().is_err() {
            return Err(busy(
                main_path,
                "a run of the whole grid or a merge".to_owned(),
            ));
        }
        let of_name = format!("{LOCK_PREFIX}-of-{}", shard.count);
        let of = open_lock(&out.join(&of_name))?;
        // Blocking: others hold it exclusively only for the instant of the check below.
        of.lock_shared().map_err(io_err(&out.join(&of_name)))?;
        for entry in std::fs::read_dir(out).map_err(io_err(out))?.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let Some(count) = name.strip_prefix(&format!("{LOCK_PREFIX}-of-")) else {
                continue;
            };
            if name == of_name {
                continue;
            }
            if let Ok(other) = File::options().write(true).open(entry.path())
                && held_elsewhere(&other)
            {
                return Err(busy(
                    entry.path(),
                    format!(
                        "shards of a {count}-way partition (this is shard {shard}; the cells \
                         of different partitions overlap)"
                    ),
                ));
            }
        }
        let own_path = out.join(format!(
            "{LOCK_PREFIX}-shard-{}-of-{}",
            shard.index, shard.count
        ));
        let own = open_lock(&own_path)?;
        if own.try_lock().is_err() {
            return Err(busy(own_path, format!("another run of shard {shard}")));
        }
        let store = Store {
            out: out.to_owned(),
            experiment: record.experiment.clone(),
            hash: record.config_hash.clone(),
            shard: Some(shard),
            _locks: vec![main, of, own],
        };
        {
            let _meta = store.lock_meta()?;
            check_folder(out, record, false)?;
            store.clean_root_temps()?;
            store.write_meta(record)?;
        }
        store.clean(false, Some(cells))?;
        Ok(store)
    }

    /// While a shard run holds the returned lock, no other shard of this folder reads or writes
    /// `experiment.json` or the summaries. `None` for a store that holds the folder exclusively.
    pub fn lock_meta(&self) -> Result<Option<File>, StoreError> {
        if self.shard.is_none() {
            return Ok(None);
        }
        let path = self.out.join(format!("{LOCK_PREFIX}-meta"));
        let lock = open_lock(&path)?;
        lock.lock().map_err(io_err(&path))?;
        Ok(Some(lock))
    }

    fn write_meta(&self, record: &ExperimentRecord) -> Result<(), StoreError> {
        let bytes = record.file_bytes();
        atomic_write(&self.out.join("experiment.json"), &bytes)?;
        std::fs::create_dir_all(self.cells_dir()).map_err(io_err(&self.cells_dir()))
    }

    /// Removes leftovers of interrupted runs; with `fresh`, every result too. With `own` (a
    /// shard's cells), only those cells' leftovers: other shards may be writing theirs.
    fn clean(&self, fresh: bool, own: Option<&[CellId]>) -> Result<(), StoreError> {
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
        let Some(own) = own else {
            remove_if(&self.out, &|n| {
                temp(n) || (fresh && SUMMARY_FILES.contains(&n))
            })?;
            remove_if(&self.cells_dir(), &|n| {
                temp(n) || (fresh && n.ends_with(".json"))
            })?;
            return remove_if(&self.logs_dir(), &|n| {
                temp(n) || n.ends_with(".partial") || (fresh && n.ends_with(".mcap"))
            });
        };
        let keys: std::collections::BTreeSet<String> = own.iter().map(CellId::key).collect();
        // `.<key>.json.tmp-…` and `<key>.mcap.partial`.
        let owned = |n: &str, ext: &str| {
            let n = n.split(TEMP_MARK).next().unwrap_or(n);
            let n = n.strip_suffix(".partial").unwrap_or(n);
            let n = n.strip_prefix('.').unwrap_or(n);
            n.strip_suffix(ext).is_some_and(|k| keys.contains(k))
        };
        remove_if(&self.cells_dir(), &|n| temp(n) && owned(n, ".json"))?;
        remove_if(&self.logs_dir(), &|n| {
            (temp(n) || n.ends_with(".partial")) && owned(n, ".mcap")
        })
    }

    fn clean_root_temps(&self) -> Result<(), StoreError> {
        for entry in std::fs::read_dir(&self.out)
            .map_err(io_err(&self.out))?
            .flatten()
        {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with('.')
                && name.contains(TEMP_MARK)
                && entry.file_type().is_ok_and(|t| t.is_file())
            {
                std::fs::remove_file(entry.path()).map_err(io_err(&entry.path()))?;
            }
        }
        Ok(())
    }

    /// The shard this store was opened for (`None`: the whole folder).
    pub fn shard(&self) -> Option<Shard> {
        self.shard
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

    /// The compact lines of `vocabularies` that stand for cells of this configuration (see
    /// [`read_compact`]), by cell key.
    pub fn load_compact(
        &self,
        vocabularies: &[String],
    ) -> Result<BTreeMap<String, CompactCell>, StoreError> {
        read_compact(&self.out, &self.hash, vocabularies)
    }

    /// Read-only: how many of `cells` have a final record for config `hash` in `out`, or, with
    /// no record, a final compact line of that hash (unreadable compact files count nothing).
    pub fn count_complete(out: &Path, hash: &str, cells: &[CellId]) -> usize {
        let stored = std::fs::read(out.join("experiment.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<ExperimentRecord>(&b).ok());
        if stored.is_none_or(|r| r.config_hash != hash) {
            return 0;
        }
        let mut vocabularies: Vec<String> = cells.iter().map(|c| c.vocabulary.clone()).collect();
        vocabularies.dedup();
        let compact = read_compact(out, hash, &vocabularies).unwrap_or_default();
        cells
            .iter()
            .filter(|c| {
                read_record(out, hash, c).is_some_and(|r| r.is_final())
                    || compact.get(&c.key()).is_some_and(|l| l.cell == **c)
            })
            .count()
    }

    /// `timings/`: what each cell cost in the run that computed it (mj_step calls simulated and
    /// as defined per phase, wall seconds per phase) and `run.json` for the run as a whole.
    /// Beside the records, not in them: these depend on scheduling and the machine.
    pub fn timings_dir(&self) -> PathBuf {
        self.out.join("timings")
    }

    /// Writes `timings/<name>.json` atomically.
    pub fn write_timings(&self, name: &str, timings: &serde_json::Value) -> Result<(), StoreError> {
        let dir = self.timings_dir();
        std::fs::create_dir_all(&dir).map_err(|e| StoreError::Io {
            path: dir.clone(),
            message: e.to_string(),
        })?;
        let mut bytes = serde_json::to_vec_pretty(timings).expect("JSON serialises");
        bytes.push(b'\n');
        atomic_write(&dir.join(format!("{name}.json")), &bytes)
    }

    /// Writes a cell's record and returns it as a later run will read it back, so dependent
    /// cells see the same input whether their prerequisite ran now or earlier.
    pub fn write_cell(&self, record: &CellRecord) -> Result<CellRecord, StoreError> {
        let path = self.cell_path(&record.cell);
        let bytes = record_bytes(record);
        atomic_write(&path, &bytes)?;
        serde_json::from_slice(&bytes).map_err(|e| StoreError::Io {
            path,
            message: format!("record does not read back: {e}"),
        })
    }

    /// A record as a later run reads it back from the file [`Store::write_cell`] writes.
    pub fn as_stored(record: &CellRecord) -> CellRecord {
        serde_json::from_slice(&record_bytes(record)).expect("a written record reads back")
    }

    /// Writes `summary.json` and `summary.csv` for the cells in grid order; `None` = not done;
    /// and the records' learning runs as `learning_curves.csv` and `learning_evaluations.csv`.
    /// A shard's store must hold [`Store::lock_meta`] from reading the records to here.
    pub fn write_summary(
        &self,
        cells: &[CellId],
        records: &[Option<CellRecord>],
    ) -> Result<(), StoreError> {
        self.write_summary_with(cells, records, &BTreeMap::new())
    }

    /// [`Store::write_summary`], where a cell with no record but a line in `compact` (by cell
    /// key) is listed with what the line says: its status and reason, `file`
    /// `compact/<vocabulary>.jsonl`, and no values. `counts.compact` (present only when some
    /// are) says how many rows came from compact lines; they count under their status too.
    pub fn write_summary_with(
        &self,
        cells: &[CellId],
        records: &[Option<CellRecord>],
        compact: &BTreeMap<String, CompactCell>,
    ) -> Result<(), StoreError> {
        if self.shard.is_some() {
            // Temporary files a killed shard left here; no one else writes here under the lock.
            self.clean_root_temps()?;
        }
        let rows: Vec<SummaryRow> = cells
            .iter()
            .zip(records)
            .map(|(cell, record)| match record {
                None => match compact.get(&cell.key()) {
                    Some(line) => SummaryRow::compact(cell, line),
                    None => SummaryRow::new(cell, None),
                },
                Some(r) => SummaryRow::new(cell, Some(r)),
            })
            .collect();
        let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
        let from_compact = rows
            .iter()
            .filter(|r| r.file.starts_with("compact/"))
            .count();
        let mut json = serde_json::json!({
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
        if from_compact > 0 {
            json["counts"]["compact"] = from_compact.into();
        }
        let mut bytes = serde_json::to_vec_pretty(&json).expect("JSON serialises");
        bytes.push(b'\n');
        atomic_write(&self.out.join("summary.json"), &bytes)?;
        atomic_write(&self.out.join("summary.csv"), summary_csv(&rows).as_bytes())?;
        let (curves, evaluations) = learning_csvs(cells, records);
        atomic_write(&self.out.join(LEARNING_CURVES), curves.as_bytes())?;
        atomic_write(&self.out.join(LEARNING_EVALUATIONS), evaluations.as_bytes())
    }
}

/// The summaries [`Store::write_summary`] writes (`--fresh` removes them).
pub const SUMMARY_FILES: [&str; 4] = [
    "summary.csv",
    "summary.json",
    LEARNING_CURVES,
    LEARNING_EVALUATIONS,
];
/// One row per (cell, learning seed, training episode): whether that ε-greedy training
/// episode succeeded.
pub const LEARNING_CURVES: &str = "learning_curves.csv";
/// One row per (cell, learning seed, greedy evaluation): the greedy policy's success share.
pub const LEARNING_EVALUATIONS: &str = "learning_evaluations.csv";

/// `learning_curves.csv` and `learning_evaluations.csv`, in grid order, then by seed index and
/// episode. From full records' `result.learning.runs` only (compact lines keep no episodes).
/// `seed` is the learning seed's index; in the curves `episode` numbers the training episodes
/// from 1 and `success` is 0 or 1; in the evaluations `episode` is the training episodes done
/// before the greedy evaluation (0: before any).
fn learning_csvs(cells: &[CellId], records: &[Option<CellRecord>]) -> (String, String) {
    use std::fmt::Write as _;
    let mut curves = String::from("vocabulary,head,ground,seed,episode,success\n");
    let mut evaluations =
        String::from("vocabulary,head,ground,seed,episode,greedy_success_share\n");
    for (cell, record) in cells.iter().zip(records) {
        let Some(runs) = record
            .as_ref()
            .and_then(|r| r.result.get("learning")?.get("runs")?.as_array())
        else {
            continue;
        };
        let id = format!(
            "{},{},{}",
            csv_field(&cell.vocabulary),
            csv_field(cell.head.name()),
            csv_field(&cell.ground.name())
        );
        for run in runs {
            let Some(seed) = run.get("seed_index").and_then(serde_json::Value::as_u64) else {
                continue;
            };
            let episodes = run.get("success").and_then(serde_json::Value::as_array);
            for (i, s) in episodes.into_iter().flatten().enumerate() {
                let s = u8::from(s.as_bool().unwrap_or(false));
                writeln!(curves, "{id},{seed},{},{s}", i + 1).expect("a String takes it");
            }
            let evals = run.get("evaluations").and_then(serde_json::Value::as_array);
            for e in evals.into_iter().flatten() {
                let (Some(after), Some(share)) = (
                    e.get("after_episodes").and_then(serde_json::Value::as_u64),
                    e.get("success").and_then(serde_json::Value::as_f64),
                ) else {
                    continue;
                };
                writeln!(evaluations, "{id},{seed},{after},{}", share_text(share))
                    .expect("a String takes it");
            }
        }
    }
    (curves, evaluations)
}

/// A share as its shortest exact decimal text, whole numbers without a fraction (`0`, `1`).
fn share_text(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

/// One row of the summaries: identity, status, the cell's seed and the result's scalar values
/// by dotted path.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    pub vocabulary: String,
    pub head: String,
    pub ground: String,
    pub status: String,
    pub reason: Option<String>,
    pub file: String,
    /// The cell's seed (a u64) as decimal text: JSON readers that hold numbers as doubles
    /// (jq 1.6, JavaScript) would round seeds above 2^53. `None` for a missing cell.
    pub seed: Option<String>,
    /// Without the result's top-level keys that repeat a leading column with the same value
    /// (`vocabulary`, `head`, `ground`); one that differs is kept as `result.<key>`.
    pub values: std::collections::BTreeMap<String, serde_json::Value>,
}

/// The summaries' leading columns, before the result's values.
const LEADING_COLUMNS: [&str; 7] = [
    "vocabulary",
    "head",
    "ground",
    "status",
    "reason",
    "file",
    "seed",
];

/// Nesting depth of result objects flattened into summary columns.
const FLATTEN_DEPTH: usize = 3;

impl SummaryRow {
    fn new(cell: &CellId, record: Option<&CellRecord>) -> SummaryRow {
        let mut values = std::collections::BTreeMap::new();
        if let Some(r) = record {
            flatten("", &r.result, FLATTEN_DEPTH, &mut values);
        }
        let mut row = SummaryRow {
            vocabulary: cell.vocabulary.clone(),
            head: cell.head.name().into(),
            ground: cell.ground.name(),
            status: record.map_or("missing", |r| r.status.name()).into(),
            reason: record.and_then(|r| r.reason.clone()),
            file: Store::cell_file(cell),
            seed: record.map(|r| r.seed.to_string()),
            values: std::collections::BTreeMap::new(),
        };
        row.values = values
            .into_iter()
            .filter_map(|(k, v)| match row.leading(&k) {
                Some(same) if v.as_str() == Some(same) => None,
                Some(_) => Some((format!("result.{k}"), v)),
                None => Some((k, v)),
            })
            .collect();
        row
    }

    /// The value of leading column `name` (`Some("")` for an empty one), `None` if `name` is
    /// not a leading column.
    fn leading(&self, name: &str) -> Option<&str> {
        Some(match name {
            "vocabulary" => &self.vocabulary,
            "head" => &self.head,
            "ground" => &self.ground,
            "status" => &self.status,
            "reason" => self.reason.as_deref().unwrap_or(""),
            "file" => &self.file,
            "seed" => self.seed.as_deref().unwrap_or(""),
            _ => return None,
        })
    }

    /// A cell known only by its compact line: status and reason, no values.
    fn compact(cell: &CellId, line: &CompactCell) -> SummaryRow {
        SummaryRow {
            vocabulary: cell.vocabulary.clone(),
            head: cell.head.name().into(),
            ground: cell.ground.name(),
            status: line.status.name().into(),
            reason: line.reason.clone(),
            file: format!("compact/{}.jsonl", cell.vocabulary),
            seed: Some(line.seed.to_string()),
            values: std::collections::BTreeMap::new(),
        }
    }
}

/// The compact lines under `out/compact` of `vocabularies` that stand for a cell of config
/// `hash`: of that hash, status final (ok or diverged), by cell key. A line counts for a cell
/// as a record does, but holds no full record, which a dependent cell needs (the runner
/// recomputes such a prerequisite, docs/ensemble-results.md).
pub fn read_compact(
    out: &Path,
    hash: &str,
    vocabularies: &[String],
) -> Result<BTreeMap<String, CompactCell>, StoreError> {
    let mut cells = compact::read_vocabularies(out, vocabularies).map_err(StoreError::Compact)?;
    cells.retain(|_, c| c.is_final_for(hash));
    Ok(cells)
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
    let header: Vec<String> = LEADING_COLUMNS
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
            csv_field(r.seed.as_deref().unwrap_or("")),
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
