//! An opened results folder: the config-hash guard, resume (which cells are done, judged by
//! [`Stored`]), cell records and timings written atomically, and the locks that let shards
//! share a folder.
//!
//! Every file is written to a temporary name in the same folder, synced, renamed and the folder
//! synced ([`super::atomic`]), so a kill at any moment leaves either the old file or the new
//! one. A cell counts as done only if its record parses, is for this cell and carries this
//! configuration's hash and a digest that matches its content, and the log it says it wrote is
//! there with the digest it recorded; or, with no record, if a compact line of its
//! vocabulary's file carries this hash and a final status ([`ResultsFolder::load_compact`]; a run never
//! writes compact files, `runner ensemble compact` does).
//!
//! A cell record (format 2) carries `digest`, the sha256 of its canonical content
//! ([`CellRecord::content_digest`]), and `log_sha256`, the sha256 of `logs/<key>.mcap` when the
//! cell wrote one. A flipped digit or an edited seed no longer passes as computed: a run
//! recomputes such a cell, `runner report`, `runner merge` and `runner compare` refuse it.
//! Format-1 records (no digest) get one from `runner upgrade DIR`, which trusts their content
//! as format 1 did.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use super::atomic::{TEMP_MARK, atomic_write};
use super::compact::{self, OpaqueLine};
use super::error::{StoreError, io_err};
use super::record::{self, CellRecord, ExperimentRecord, Stored, file_sha256, record_bytes};
use super::summary::SUMMARY_FILES;
use crate::experiment::plan::CellId;
use crate::experiment::plan::shard::Shard;

/// A complete record of `cell` for config `hash` under `out` whose digest matches, if there is
/// one.
fn read_record(out: &Path, hash: &str, cell: &CellId) -> Option<CellRecord> {
    match Stored::read(&out.join(ResultsFolder::cell_file(cell)), hash, cell) {
        Stored::Valid(r) => Some(r),
        _ => None,
    }
}

/// The report's files at the top of a results folder (`--fresh` removes them, and the plots).
const REPORT_FILES: [&str; 3] = ["table2.json", "table2.md", "report.md"];

/// Where a cell's finished log goes: `<dir>/<key>.mcap`.
pub fn log_path(dir: &Path, key: &str) -> PathBuf {
    dir.join(format!("{key}.mcap"))
}

/// An opened results folder, locked for this process.
pub struct ResultsFolder {
    pub(super) out: PathBuf,
    pub(super) experiment: String,
    pub(super) hash: String,
    /// The shard this process runs; `None`: the whole folder is ours.
    pub(super) shard: Option<Shard>,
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
pub(crate) fn lock_folder(dir: &Path) -> Result<File, StoreError> {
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

impl ResultsFolder {
    /// Opens (creating if needed) `out` for an experiment with config hash `record.config_hash`:
    /// refuses another configuration's results unless `fresh`, which discards them. Removes
    /// temporary files and unfinished logs an interrupted run left behind. Holds the folder
    /// exclusively: no other run or shard may use it meanwhile.
    pub fn open(
        out: &Path,
        record: &ExperimentRecord,
        fresh: bool,
    ) -> Result<ResultsFolder, StoreError> {
        // Refuse before creating anything (not even the folder or its lock file); checked
        // again under the lock below.
        if out.is_dir() {
            check_folder(out, record, fresh)?;
        }
        create_results_dir(out)?;
        let lock = lock_folder(out)?;
        let store = ResultsFolder {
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
    ) -> Result<ResultsFolder, StoreError> {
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
        let store = ResultsFolder {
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

    pub(super) fn clean_root_temps(&self) -> Result<(), StoreError> {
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
        record::cell_file(cell)
    }

    pub fn cell_path(&self, cell: &CellId) -> PathBuf {
        self.out.join(ResultsFolder::cell_file(cell))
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
    ) -> Result<BTreeMap<String, OpaqueLine>, StoreError> {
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

    /// A record as a later run reads it back from the file [`ResultsFolder::write_cell`] writes.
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
        let path = log_path(&self.logs_dir(), &record.cell.key());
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
}

/// The compact lines under `out/compact` of `vocabularies` that stand for a cell of config
/// `hash`: of that hash, status final (ok or diverged), by cell key. A line counts for a cell
/// as a record does, but holds no full record, which a dependent cell needs (the runner
/// recomputes such a prerequisite, docs/ensemble-results.md).
pub fn read_compact(
    out: &Path,
    hash: &str,
    vocabularies: &[String],
) -> Result<BTreeMap<String, OpaqueLine>, StoreError> {
    let mut cells = compact::read_vocabularies(out, vocabularies).map_err(StoreError::Compact)?;
    cells.retain(|_, c| c.is_final_for(hash));
    Ok(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::results::FORMAT;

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
        let first = ResultsFolder::open(dir.path(), &record, false).unwrap();
        let err = ResultsFolder::open(dir.path(), &record, false)
            .err()
            .unwrap();
        assert!(
            err.to_string().contains("in use by another runner"),
            "{err}"
        );
        drop(first);
        ResultsFolder::open(dir.path(), &record, false).unwrap();
    }
}
