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
//! synced, so a kill at any moment leaves either the old file or the new one (plots too: drawn
//! to a temporary name, then renamed). A cell counts as done only if its record parses, is for
//! this cell and carries this configuration's hash and a digest that matches its content, and
//! the log it says it wrote is there with the digest it recorded; or, with no record, if a
//! compact line of its vocabulary's file carries this hash and a final status
//! ([`Store::load_compact`]; a run never writes compact files, `runner ensemble compact` does).
//!
//! A cell record (format 2) carries `digest`, the sha256 of its canonical content
//! ([`CellRecord::content_digest`]: the record's compact JSON, serde_json's sorted maps, with
//! `digest` absent), and `log_sha256`, the sha256 of `logs/<key>.mcap` when the cell wrote one.
//! A flipped digit or an edited seed no longer passes as computed: a run recomputes such a
//! cell, `runner report`, `runner merge` and `runner compare` refuse it. Format-1 records (no
//! digest) get one from `runner upgrade DIR` ([`upgrade`]), which trusts their content as
//! format 1 did.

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

/// Version of the cell record layout: 2 added `digest` and `log_sha256`.
pub const FORMAT: u32 = 2;
/// The cell record layout before digests; `runner upgrade` turns it into [`FORMAT`].
pub const FORMAT_WITHOUT_DIGEST: u32 = 1;
/// Version of the `experiment.json` layout: 2 added `digest`, the sha256 of its own content.
pub const EXPERIMENT_FORMAT: u32 = 2;
/// The `experiment.json` layout before its digest; `runner upgrade` turns it into
/// [`EXPERIMENT_FORMAT`].
pub const EXPERIMENT_FORMAT_WITHOUT_DIGEST: u32 = 1;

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
    /// sha256 (hex) of `logs/<key>.mcap` as the cell wrote it; absent when it wrote none. A run
    /// recomputes a cell whose log is missing or differs, so the log comes back.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log_sha256: Option<String>,
    /// sha256 (hex) of the rest of the record ([`CellRecord::content_digest`]), set when the
    /// record is stored ([`CellRecord::sealed`]); absent in format 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

impl CellRecord {
    /// Whether a stored record stands: failed cells are redone (their failure may be fixed).
    pub fn is_final(&self) -> bool {
        self.status != Status::Failed
    }

    /// sha256 (hex) of the record's canonical content: its compact JSON (fields in declaration
    /// order, maps sorted) with `digest` absent. Reformatting the file keeps it; changing any
    /// value does not.
    pub fn content_digest(&self) -> String {
        let mut content = self.clone();
        content.digest = None;
        sha256_hex(&serde_json::to_vec(&content).expect("JSON serialises"))
    }

    /// The record as stored: format [`FORMAT`], its values as they read back from the file
    /// (float_roundtrip makes that exact) and the digest of that content.
    pub fn sealed(&self) -> CellRecord {
        let mut record = self.clone();
        record.format = FORMAT;
        record.digest = None;
        let mut record: CellRecord =
            serde_json::from_slice(&record_bytes(&record)).expect("a record reads back");
        record.digest = Some(record.content_digest());
        record
    }

    /// Whether the record carries a digest that matches its content.
    pub fn digest_matches(&self) -> bool {
        self.digest.as_deref() == Some(self.content_digest().as_str())
    }
}

/// Lower-case hex sha256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Lower-case hex sha256 of a file, read in pieces (logs may be large).
pub fn file_sha256(path: &Path) -> std::io::Result<String> {
    use sha2::{Digest, Sha256};
    use std::io::Read;
    let mut file = File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.update(&buf[..n]);
    }
    Ok(hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// What a stored cell file holds, as a run, a report or a merge judge it.
#[derive(Debug, Clone, PartialEq)]
pub enum Stored {
    /// No file.
    Absent,
    /// A record of this cell and configuration whose digest matches its content.
    Valid(CellRecord),
    /// A record (digest intact) of this cell for another configuration.
    Other(CellRecord),
    /// A record (digest intact) of another cell: copied, renamed or swapped into this cell's
    /// file. Never read as this cell's result: report, merge and compare refuse it, a run
    /// recomputes the cell.
    Misplaced(CellRecord),
    /// A format-1 record of this cell and configuration: no digest to check it by.
    WithoutDigest(CellRecord),
    /// A record whose digest is missing or does not match its content: edited or damaged.
    Corrupt,
    /// Not a cell record this runner reads (truncated, not JSON, another layout): why.
    Unreadable(String),
}

impl Stored {
    /// Judges the bytes of the record file of `cell` for config `hash`.
    pub fn judge(bytes: &[u8], hash: &str, cell: &CellId) -> Stored {
        let record: CellRecord = match serde_json::from_slice(bytes) {
            Ok(r) => r,
            Err(e) => return Stored::Unreadable(format!("not a complete cell record ({e})")),
        };
        let ours = record.config_hash == hash && record.cell == *cell;
        match record.format {
            FORMAT if !record.digest_matches() => Stored::Corrupt,
            FORMAT | FORMAT_WITHOUT_DIGEST if record.cell != *cell => Stored::Misplaced(record),
            FORMAT if ours => Stored::Valid(record),
            FORMAT => Stored::Other(record),
            FORMAT_WITHOUT_DIGEST if ours => Stored::WithoutDigest(record),
            FORMAT_WITHOUT_DIGEST => Stored::Other(record),
            other => Stored::Unreadable(format!(
                "record format {other}; this runner reads format {FORMAT} (and {} through \
                 `runner upgrade`)",
                FORMAT_WITHOUT_DIGEST
            )),
        }
    }

    /// Reads and judges `path`, the record file of `cell` for config `hash`.
    pub fn read(path: &Path, hash: &str, cell: &CellId) -> Stored {
        match std::fs::read(path) {
            Ok(bytes) => Stored::judge(&bytes, hash, cell),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Stored::Absent,
            Err(e) => Stored::Unreadable(format!("cannot read: {e}")),
        }
    }

    /// Why a report or a merge refuses this file, and what to do (`None`: it does not). `dir`:
    /// the results folder the file is in.
    pub fn refusal(&self, dir: &Path) -> Option<String> {
        let redo = format!(
            "re-run the experiment on {} to recompute it (`runner <experiment.yaml> --out {}`), \
             or restore the file",
            dir.display(),
            dir.display()
        );
        Some(match self {
            Stored::Absent | Stored::Valid(_) | Stored::Other(_) => return None,
            Stored::Corrupt => format!(
                "its digest does not match its content: the file was edited or damaged after \
                 it was written; {redo}"
            ),
            Stored::Misplaced(record) => format!(
                "it holds the record of cell {} (whose file is {}), not of the cell its name \
                 says: a file copied, renamed or swapped; {redo}",
                record.cell.key(),
                Store::cell_file(&record.cell)
            ),
            Stored::WithoutDigest(_) => format!(
                "a record of format {FORMAT_WITHOUT_DIGEST}, which carries no digest to check \
                 it by; run `runner upgrade {}` to add the digests (it trusts the records' \
                 content as format {FORMAT_WITHOUT_DIGEST} did)",
                dir.display()
            ),
            Stored::Unreadable(why) => format!("{why}; {redo}"),
        })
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

/// Writes `path` atomically through `write`, which writes a whole file at the path it is given:
/// a temporary name in the same folder that keeps `path`'s extension (a writer may pick the
/// format by it), then fsync, rename, fsync dir. For writers that want a path (the plots' PNG
/// encoder); [`atomic_write`] for bytes. `RUNNER_FAULT_WRITE_DELAY_MS` pauses before the rename.
pub fn atomic_write_via(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), StoreError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}{TEMP_MARK}{}-{n}{ext}", process_token()));
    let result = write(&tmp).and_then(|()| {
        let f = File::open(&tmp).map_err(|e| e.to_string())?;
        f.sync_all().map_err(|e| e.to_string())?;
        drop(f);
        let delay = faults().write_delay;
        if !delay.is_zero() {
            std::thread::sleep(delay);
        }
        std::fs::rename(&tmp, path).map_err(|e| e.to_string())
    });
    if let Err(message) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(StoreError::Io {
            path: path.to_owned(),
            message,
        });
    }
    sync_dir(dir);
    Ok(())
}

/// A complete record of `cell` for config `hash` under `out` whose digest matches, if there is
/// one.
fn read_record(out: &Path, hash: &str, cell: &CellId) -> Option<CellRecord> {
    match Stored::read(&out.join(Store::cell_file(cell)), hash, cell) {
        Stored::Valid(r) => Some(r),
        _ => None,
    }
}

/// A record's file: pretty JSON and a newline.
fn record_bytes(record: &CellRecord) -> Vec<u8> {
    let mut bytes = serde_json::to_vec_pretty(record).expect("JSON serialises");
    bytes.push(b'\n');
    bytes
}

/// The record in `bytes` if it is a complete record of `cell` for config `hash` whose digest
/// matches its content ([`Stored::judge`] says why not).
pub fn parse_record(bytes: &[u8], hash: &str, cell: &CellId) -> Option<CellRecord> {
    match Stored::judge(bytes, hash, cell) {
        Stored::Valid(r) => Some(r),
        _ => None,
    }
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
    /// sha256 of the record's compact JSON without this field (format 2): an edited
    /// configuration whose config hash was kept is told from the one the results were made of.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

impl ExperimentRecord {
    /// The bytes of `experiment.json`: the record sealed (format [`EXPERIMENT_FORMAT`], its
    /// digest), pretty JSON and a newline.
    pub fn file_bytes(&self) -> Vec<u8> {
        let mut bytes = serde_json::to_vec_pretty(&self.sealed()).expect("JSON serialises");
        bytes.push(b'\n');
        bytes
    }

    /// sha256 of the record's compact JSON with `digest` absent.
    pub fn content_digest(&self) -> String {
        let mut content = self.clone();
        content.digest = None;
        sha256_hex(&serde_json::to_vec(&content).expect("JSON serialises"))
    }

    /// The record as written: format [`EXPERIMENT_FORMAT`] and the digest of that content.
    pub fn sealed(&self) -> ExperimentRecord {
        let mut r = self.clone();
        r.format = EXPERIMENT_FORMAT;
        r.digest = None;
        r.digest = Some(r.content_digest());
        r
    }

    /// Reads `<dir>/experiment.json` and checks its digest: an edited or damaged file, or one
    /// of format 1 (no digest: `runner upgrade DIR` adds it), is refused. The error names the
    /// file and what to do.
    pub fn read(dir: &Path) -> Result<ExperimentRecord, (PathBuf, String)> {
        let (meta, record) = Self::read_unchecked(dir)?;
        record.verified(meta, dir)
    }

    /// This record as read from `meta` (the experiment.json of `dir`), if its digest matches;
    /// else why not, as [`ExperimentRecord::read`] says it.
    pub fn verified(
        self,
        meta: PathBuf,
        dir: &Path,
    ) -> Result<ExperimentRecord, (PathBuf, String)> {
        match self.format {
            EXPERIMENT_FORMAT if self.digest.as_deref() == Some(&self.content_digest()) => Ok(self),
            EXPERIMENT_FORMAT => Err((
                meta,
                "its digest does not match its content: the file was edited or damaged after \
                 the run wrote it (a configuration that is not the one the results were made \
                 of); restore it, or re-run the experiment with --fresh"
                    .to_owned(),
            )),
            EXPERIMENT_FORMAT_WITHOUT_DIGEST => Err((
                meta,
                format!(
                    "format {EXPERIMENT_FORMAT_WITHOUT_DIGEST}, which carries no digest to check \
                     it by; run `runner upgrade {}` to add it (it trusts the file's content)",
                    dir.display()
                ),
            )),
            other => Err((
                meta,
                format!("experiment.json format {other}; this runner reads {EXPERIMENT_FORMAT}"),
            )),
        }
    }

    /// Reads `<dir>/experiment.json` without checking its digest (for `runner upgrade`).
    pub fn read_unchecked(dir: &Path) -> Result<(PathBuf, ExperimentRecord), (PathBuf, String)> {
        let meta = dir.join("experiment.json");
        let bytes = crate::files::read_bytes(&meta, crate::files::TEXT_LIMIT).map_err(|e| {
            let why =
                format!("{e}; is this a results folder (runner <experiment.yaml> --out DIR)?");
            (meta.clone(), why)
        })?;
        let record = serde_json::from_slice(&bytes)
            .map_err(|e| (meta.clone(), format!("not an experiment record: {e}")))?;
        Ok((meta, record))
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
/// N-way partition. `.lock-shard-<I>-of-<N>`: held by the run of shard I/N. They hold no bytes:
/// created empty in one open and never written, so no kill can leave one half written, and their
/// names start with `.lock`, which nothing takes for a result (a folder holding only lock files
/// is an empty one; compare and merge read `cells/` alone).
pub const LOCK_PREFIX: &str = ".lock";

fn open_lock(path: &Path) -> Result<File, StoreError> {
    File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(path)
        .map_err(io_err(path))
}

/// The whole folder's lock (`.lock`, exclusive): held by a whole run and by `runner upgrade`.
fn lock_folder(dir: &Path) -> Result<File, StoreError> {
    let lock_path = dir.join(LOCK_PREFIX);
    let lock = open_lock(&lock_path)?;
    if lock.try_lock().is_err() {
        return Err(StoreError::Locked {
            path: dir.to_owned(),
            lock: lock_path,
        });
    }
    Ok(lock)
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

/// Refuses another configuration's results (unless `fresh`), folders that are not results, and
/// results without their experiment.json (unless `fresh`). Ok(true): such orphaned results,
/// which `fresh` discards.
fn check_folder(out: &Path, record: &ExperimentRecord, fresh: bool) -> Result<bool, StoreError> {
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
        Ok(false)
    };
    match std::fs::read(&meta_path) {
        Ok(bytes) => compare(&bytes),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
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
            if names.iter().any(|n| !runner_written(n)) {
                return Err(StoreError::NotResults {
                    path: out.to_owned(),
                });
            }
            // Only the runner's files, but results without their experiment.json: it was
            // deleted (or the folder copied without it). --fresh discards them.
            let found = names
                .iter()
                .filter(|n| holds_results(&out.join(n)))
                .min_by_key(|n| (n.as_str() != "cells", n.as_str()));
            match found {
                Some(name) if !fresh => Err(StoreError::Orphaned {
                    path: out.to_owned(),
                    what: if out.join(name).is_dir() {
                        format!("{name}/")
                    } else {
                        name.clone()
                    },
                }),
                found => Ok(found.is_some()),
            }
        }
        Err(e) => Err(io_err(&meta_path)(e)),
    }
}

/// The names the runner writes at the top of a results folder (experiment.json aside): a
/// folder holding only these is the runner's own.
fn runner_written(name: &str) -> bool {
    matches!(
        name,
        "cells"
            | "logs"
            | "timings"
            | "plots"
            | "render"
            | "compact"
            | "table2.json"
            | "table2.md"
            | "report.md"
            | "seed_runs.json"
    ) || SUMMARY_FILES.contains(&name)
        || name.starts_with(LOCK_PREFIX)
        || is_temp(name)
}

/// Whether `path` (a runner-written name at the top of a results folder) holds results: a file
/// other than a lock or a temporary one, or a folder with any file in it.
fn holds_results(path: &Path) -> bool {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    if name.starts_with(LOCK_PREFIX) || is_temp(&name) {
        return false;
    }
    if !path.is_dir() {
        return true;
    }
    std::fs::read_dir(path)
        .map(|entries| entries.flatten().next().is_some())
        .unwrap_or(true)
}

/// A temporary file of [`atomic_write`] (or of [`atomic_write_via`]).
fn is_temp(name: &str) -> bool {
    name.starts_with('.') && name.contains(TEMP_MARK)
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
        let lock = lock_folder(out)?;
        let store = Store {
            out: out.to_owned(),
            experiment: record.experiment.clone(),
            hash: record.config_hash.clone(),
            shard: None,
            _locks: vec![lock],
        };
        let orphaned = check_folder(out, record, fresh)?;
        store.clean(fresh, orphaned, None)?;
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
        store.clean(false, false, Some(cells))?;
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
    fn clean(&self, fresh: bool, orphaned: bool, own: Option<&[CellId]>) -> Result<(), StoreError> {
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
        let temp = is_temp;
        let Some(own) = own else {
            // A folder that lost its experiment.json (`orphaned`) loses, with --fresh, what
            // described its results too: the report, its plots and the timings.
            let orphaned = fresh && orphaned;
            remove_if(&self.out, &|n| {
                temp(n)
                    || (fresh && SUMMARY_FILES.contains(&n))
                    || (orphaned && REPORT_FILES.contains(&n))
            })?;
            remove_if(&self.out.join("plots"), &|n| {
                temp(n) || (orphaned && (n.ends_with(".svg") || n.ends_with(".png")))
            })?;
            remove_if(&self.timings_dir(), &|n| {
                temp(n) || (orphaned && n.ends_with(".json"))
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
    /// no record, a final compact line of that hash. Damaged compact files are refused, as a
    /// run refuses them (`runner check` says so instead of counting nothing).
    pub fn count_complete(out: &Path, hash: &str, cells: &[CellId]) -> Result<usize, StoreError> {
        let stored = std::fs::read(out.join("experiment.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<ExperimentRecord>(&b).ok());
        if stored.is_none_or(|r| r.config_hash != hash) {
            return Ok(0);
        }
        let mut vocabularies: Vec<String> = cells.iter().map(|c| c.vocabulary.clone()).collect();
        vocabularies.dedup();
        let compact = read_compact(out, hash, &vocabularies)?;
        Ok(cells
            .iter()
            .filter(|c| {
                read_record(out, hash, c).is_some_and(|r| r.is_final())
                    || compact.get(&c.key()).is_some_and(|l| l.cell == **c)
            })
            .count())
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
    /// The record is stored [`CellRecord::sealed`]: with its digest.
    pub fn write_cell(&self, record: &CellRecord) -> Result<CellRecord, StoreError> {
        let path = self.cell_path(&record.cell);
        let sealed = record.sealed();
        let bytes = record_bytes(&sealed);
        atomic_write(&path, &bytes)?;
        serde_json::from_slice(&bytes).map_err(|e| StoreError::Io {
            path,
            message: format!("record does not read back: {e}"),
        })
    }

    /// A record as a later run reads it back from the file [`Store::write_cell`] writes.
    pub fn as_stored(record: &CellRecord) -> CellRecord {
        record.sealed()
    }

    /// What the record file of `cell` holds ([`Stored`]).
    pub fn examine(&self, cell: &CellId) -> Stored {
        match Stored::read(&self.cell_path(cell), &self.hash, cell) {
            Stored::Valid(r) if r.experiment != self.experiment => Stored::Other(r),
            other => other,
        }
    }

    /// Why the log `record` says its cell wrote is not as written (`None`: it is, or the
    /// record names none): missing, or its sha256 differs (truncated, damaged). Reads the log
    /// once (sha256 only; no message is parsed). A folder with no `logs/` at all carries no
    /// logs (a clone of committed results: logs are never committed), so its records stand.
    pub fn log_problem(&self, record: &CellRecord) -> Option<String> {
        let want = record.log_sha256.as_deref()?;
        if !self.logs_dir().is_dir() {
            return None;
        }
        let path = super::log_path(&self.logs_dir(), &record.cell.key());
        match file_sha256(&path) {
            Ok(got) if got == want => None,
            Ok(_) => Some(format!(
                "{}: the log differs from the one its record {} names (sha256): truncated or \
                 damaged",
                path.display(),
                self.cell_path(&record.cell).display()
            )),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Some(format!(
                "{}: missing, though its record {} says the cell wrote it",
                path.display(),
                self.cell_path(&record.cell).display()
            )),
            Err(e) => Some(format!("{}: cannot read: {e}", path.display())),
        }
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

/// What [`upgrade`] did to a results folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Upgrade {
    /// Records given their digest (format 1 to 2), by file (`cells/<key>.json`).
    pub upgraded: Vec<String>,
    /// Records of format 2 already, digest intact: left as they were.
    pub current: usize,
    /// Of the upgraded, those whose log (`logs/<key>.mcap`) was there: its sha256 went into
    /// the record, so a later run regenerates it if it goes missing.
    pub logs: usize,
    /// Records of another configuration, left as they were (a run ignores them).
    pub foreign: Vec<String>,
    /// Whether experiment.json was of format 1 and was given its digest.
    pub experiment_sealed: bool,
}

/// `runner upgrade DIR`: gives every format-1 record of results folder `dir` (which carried no
/// digest) its digest and, where its log is there, the log's sha256, rewriting it atomically.
/// The records' content is trusted as format 1 trusted it: a record edited before the upgrade
/// keeps the edit. Idempotent. Checks everything before writing anything: a folder that is not
/// a results folder, or holds a record that is not one (unreadable, misnamed, an unknown
/// format) or one whose digest does not match, is refused and left as it was.
pub fn upgrade(dir: &Path) -> Result<Upgrade, StoreError> {
    if !dir.join("experiment.json").is_file() {
        let why = if dir.is_dir() {
            "it has no experiment.json"
        } else {
            "there is no such folder"
        };
        return Err(StoreError::Upgrade {
            message: format!(
                "{} is not a results folder ({why}); runner upgrade rewrites the cell records \
                 of a folder a run wrote (runner <experiment.yaml> --out DIR)",
                dir.display()
            ),
        });
    }
    let refuse = |path: &Path, why: &str| StoreError::Upgrade {
        message: format!(
            "{}: {why}; runner upgrade rewrites the cell records of a folder a run wrote",
            path.display()
        ),
    };
    let (meta, experiment) =
        ExperimentRecord::read_unchecked(dir).map_err(|(path, why)| refuse(&path, &why))?;
    // Format 1 (no digest) is sealed, trusted as format 1 trusted it; format 2 must be intact.
    let seal_meta = experiment.format == EXPERIMENT_FORMAT_WITHOUT_DIGEST;
    if !seal_meta {
        experiment
            .clone()
            .verified(meta.clone(), dir)
            .map_err(|(path, why)| refuse(&path, &why))?;
    }
    let write_meta = |done: &mut Upgrade| -> Result<(), StoreError> {
        if seal_meta {
            atomic_write(&meta, &experiment.file_bytes())?;
            done.experiment_sealed = true;
        }
        Ok(())
    };
    let mut done = Upgrade {
        upgraded: Vec::new(),
        current: 0,
        logs: 0,
        foreign: Vec::new(),
        experiment_sealed: false,
    };
    let cells = dir.join("cells");
    if !cells.is_dir() {
        write_meta(&mut done)?;
        return Ok(done);
    }
    let lock = lock_folder(dir)?;
    let mut names: Vec<String> = std::fs::read_dir(&cells)
        .map_err(io_err(&cells))?
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n.ends_with(".json"))
        .collect();
    names.sort();
    let mut problems = Vec::new();
    let mut rewrite = Vec::new();
    for name in names {
        let path = cells.join(&name);
        let file = format!("cells/{name}");
        let bytes = std::fs::read(&path).map_err(io_err(&path))?;
        let record: CellRecord = match serde_json::from_slice(&bytes) {
            Ok(r) => r,
            Err(e) => {
                problems.push(format!(
                    "  {}: not a complete cell record ({e})",
                    path.display()
                ));
                continue;
            }
        };
        if Store::cell_file(&record.cell) != file {
            problems.push(format!(
                "  {}: the record is of cell {}, whose file is {}",
                path.display(),
                record.cell.key(),
                Store::cell_file(&record.cell)
            ));
            continue;
        }
        match record.format {
            FORMAT if record.digest_matches() => done.current += 1,
            FORMAT => problems.push(format!(
                "  {}: its digest does not match its content (edited or damaged)",
                path.display()
            )),
            FORMAT_WITHOUT_DIGEST
                if record.config_hash != experiment.config_hash
                    || record.experiment != experiment.experiment =>
            {
                done.foreign.push(file)
            }
            FORMAT_WITHOUT_DIGEST => rewrite.push((path, file, record)),
            other => problems.push(format!(
                "  {}: record format {other}; this runner reads {FORMAT_WITHOUT_DIGEST} and \
                 {FORMAT}",
                path.display()
            )),
        }
    }
    if !problems.is_empty() {
        return Err(StoreError::Upgrade {
            message: format!(
                "{} holds records runner upgrade cannot vouch for; nothing was rewritten. \
                 Restore them, or delete them and re-run the experiment on the folder to \
                 recompute them, then upgrade again:\n{}",
                dir.display(),
                problems.join("\n")
            ),
        });
    }
    for (path, file, mut record) in rewrite {
        let log = super::log_path(&dir.join("logs"), &record.cell.key());
        if record.log.is_none() && log.is_file() {
            record.log_sha256 = Some(file_sha256(&log).map_err(io_err(&log))?);
            done.logs += 1;
        }
        atomic_write(&path, &record_bytes(&record.sealed()))?;
        done.upgraded.push(file);
    }
    write_meta(&mut done)?;
    drop(lock);
    Ok(done)
}

/// The report's files at the top of a results folder (`--fresh` removes them, and the plots).
const REPORT_FILES: [&str; 3] = ["table2.json", "table2.md", "report.md"];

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
            digest: None,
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
