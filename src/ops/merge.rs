//! `runner merge`: results folders of one experiment (shards run into separate folders) combined
//! into one, with the summaries a single run of the whole grid would have written.
//!
//! Every input must carry the same configuration hash. A cell's record is taken from whichever
//! folder has it, with its log; a final record (ok, diverged) wins over a failed one (which a
//! re-run would redo anyway). Two final records of one cell that differ, or two failed ones, are
//! a conflict: nothing is written and each is named. Records of another configuration are ignored
//! (and listed). A record whose digest does not match its content (edited or damaged), one that
//! does not parse, one of format 1 (no digest: `runner upgrade` adds it), and a log that is
//! missing or differs from the sha256 its record holds are refused: nothing is written and each
//! file is named with what to do. The output folder may be one of the inputs.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::experiment::config::GridAxes;
use crate::experiment::log_path;
use crate::experiment::plan::{CellId, grid_cells};
use crate::experiment::results::{
    self as store, CellRecord, ExperimentRecord, ResultsFolder, Status, StoreError, Stored,
    SummaryFile,
};
use crate::paper::made_by_paper_cells;
use crate::paper::summaries::learning_summaries;

#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    ResultsFolder(#[from] StoreError),
}

/// What a merge did.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    pub out: PathBuf,
    pub experiment: String,
    pub config_hash: String,
    /// Cells of the grid.
    pub total: usize,
    /// Cell records written into `out` (the rest were there already or are missing).
    pub copied: usize,
    pub ok: usize,
    pub failed: usize,
    pub diverged: usize,
    /// Cells no folder has a record of, in grid order.
    pub missing: Vec<CellId>,
    /// Files that are not complete records of this configuration, and why they were skipped.
    pub ignored: Vec<(PathBuf, String)>,
}

/// One folder's record of a cell.
struct Candidate {
    dir: PathBuf,
    bytes: Vec<u8>,
    is_final: bool,
    /// The sha256 of the log the record says its cell wrote.
    log_sha256: Option<String>,
}

/// What to do for one cell.
struct Step {
    cell: CellId,
    /// The folder whose record (and log) goes into `out`; `None`: `out` has it already.
    from: Option<PathBuf>,
}

/// A folder's experiment.json, its digest checked ([`ExperimentRecord::read`]).
fn read_meta(dir: &Path) -> Result<ExperimentRecord, MergeError> {
    ExperimentRecord::read(dir).map_err(|(path, why)| {
        MergeError::Input(format!(
            "{}: not a results folder of this runner ({}: {why})",
            dir.display(),
            path.display()
        ))
    })
}

fn same_file_content(a: &Path, b: &Path) -> Result<bool, MergeError> {
    let read =
        |p: &Path| std::fs::read(p).map_err(|e| MergeError::Input(format!("{}: {e}", p.display())));
    let (ma, mb) = (std::fs::metadata(a), std::fs::metadata(b));
    if let (Ok(ma), Ok(mb)) = (&ma, &mb)
        && ma.len() != mb.len()
    {
        return Ok(false);
    }
    Ok(read(a)? == read(b)?)
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}

/// Merges `inputs` into `out` (created if needed; it may hold results of the same configuration
/// already, and may be one of the inputs) and writes the summaries for the whole grid.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeReport, MergeError> {
    let record = agreed_record(inputs)?;
    let cells = grid_of(&record, &inputs[0])?;
    check_out_config(out, &record)?;
    let out_canonical = canonical(out);
    let sources = sources(inputs, &out_canonical);
    // Decide everything before writing anything, so a conflict leaves `out` as it was.
    let plan = decide(&cells, out, &out_canonical, &sources, &record)?;
    plan.refuse_if_unsafe()?;
    let store = ResultsFolder::open(out, &record, false)?;
    let copied = copy_steps(&store, &plan.steps)?;
    let records: Vec<_> = cells.iter().map(|c| store.load(c)).collect();
    store.write_summary(
        &cells,
        &records,
        &paper_summaries(&record, &cells, &records),
    )?;
    Ok(report(out, &record, &cells, &records, copied, plan.ignored))
}

/// The paper's learning summaries for a folder of the paper's cells; none for another
/// computer's (the tests' fake), as its runs write none.
fn paper_summaries(
    record: &ExperimentRecord,
    cells: &[CellId],
    records: &[Option<CellRecord>],
) -> Vec<SummaryFile> {
    if made_by_paper_cells(&record.computer) {
        learning_summaries(cells, records)
    } else {
        Vec::new()
    }
}

/// The inputs' common experiment.json: every folder must have one, all of one configuration.
fn agreed_record(inputs: &[PathBuf]) -> Result<ExperimentRecord, MergeError> {
    if inputs.is_empty() {
        return Err(MergeError::Input(
            "no folders to merge; give at least one results folder".into(),
        ));
    }
    let metas: Vec<ExperimentRecord> = inputs
        .iter()
        .map(|d| read_meta(d))
        .collect::<Result<_, _>>()?;
    let record = metas[0].clone();
    if metas.iter().any(|m| m.config_hash != record.config_hash) {
        let list: Vec<String> = inputs
            .iter()
            .zip(&metas)
            .map(|(d, m)| {
                format!(
                    "  {}: experiment {}, config hash {}",
                    d.display(),
                    m.experiment,
                    short(&m.config_hash)
                )
            })
            .collect();
        return Err(MergeError::Input(format!(
            "the folders hold results of different configurations, which cannot be merged:\n{}",
            list.join("\n")
        )));
    }
    Ok(record)
}

/// The grid's cells, from the configuration `record` holds (read from folder `first`).
fn grid_of(record: &ExperimentRecord, first: &Path) -> Result<Vec<CellId>, MergeError> {
    let axes: GridAxes = serde_json::from_value(record.config["grid"].clone()).map_err(|e| {
        MergeError::Input(format!(
            "{}: the configuration has no readable grid: {e}",
            first.join("experiment.json").display()
        ))
    })?;
    Ok(grid_cells(&axes))
}

/// Refuses an `out` that already holds results of another configuration.
fn check_out_config(out: &Path, record: &ExperimentRecord) -> Result<(), MergeError> {
    if out.join("experiment.json").exists() {
        let there = read_meta(out)?;
        if there.config_hash != record.config_hash {
            return Err(StoreError::OtherConfig {
                path: out.to_owned(),
                stored: there.config_hash,
                current: record.config_hash.clone(),
            }
            .into());
        }
    }
    Ok(())
}

/// A path as the file system resolves it (as given when it cannot), to tell folders apart.
fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_owned())
}

/// The sources: the inputs other than `out`, each once.
fn sources<'a>(inputs: &'a [PathBuf], out_canonical: &Path) -> Vec<&'a PathBuf> {
    let mut seen = BTreeSet::from([out_canonical.to_owned()]);
    inputs
        .iter()
        .filter(|d| seen.insert(canonical(d)))
        .collect()
}

/// Everything a merge decides before it writes anything.
#[derive(Default)]
struct Decisions {
    ignored: Vec<(PathBuf, String)>,
    conflicts: Vec<String>,
    damaged: Vec<String>,
    steps: Vec<Step>,
}

impl Decisions {
    /// Refuses the merge when a record or log cannot be vouched for, then on any conflict.
    fn refuse_if_unsafe(&self) -> Result<(), MergeError> {
        if !self.damaged.is_empty() {
            return Err(MergeError::Input(format!(
                "records or logs that cannot be vouched for; nothing was merged:\n{}",
                self.damaged.join("\n")
            )));
        }
        if !self.conflicts.is_empty() {
            return Err(MergeError::Input(format!(
                "conflicting results (the same cell with different contents); nothing was \
                 merged. Keep one of each pair (delete the other file) and merge again:\n{}",
                self.conflicts.join("\n")
            )));
        }
        Ok(())
    }
}

/// Per cell, in grid order: which folder's record to take, and what stands in the way.
fn decide(
    cells: &[CellId],
    out: &Path,
    out_canonical: &Path,
    sources: &[&PathBuf],
    record: &ExperimentRecord,
) -> Result<Decisions, MergeError> {
    let mut plan = Decisions::default();
    for cell in cells {
        let pool = candidates(cell, out, sources, record, &mut plan);
        if let Some(step) = choose(cell, &pool, out_canonical, &mut plan)? {
            plan.steps.push(step);
        }
    }
    Ok(plan)
}

/// The folders' records of `cell` that may be merged: the final ones if any is final, else
/// the failed ones. Damaged records and those of another configuration go into `plan`.
fn candidates(
    cell: &CellId,
    out: &Path,
    sources: &[&PathBuf],
    record: &ExperimentRecord,
    plan: &mut Decisions,
) -> Vec<Candidate> {
    let file = ResultsFolder::cell_file(cell);
    let mut pool: Vec<Candidate> = Vec::new();
    for dir in std::iter::once(&out.to_path_buf()).chain(sources.iter().copied()) {
        let path = dir.join(&file);
        // Absent: nothing to merge; anything else that is not a readable regular file (a
        // directory where the record belongs) is refused, not skipped.
        let bytes = match crate::files::read_bytes(&path, crate::files::TEXT_LIMIT) {
            Ok(b) => b,
            Err(crate::files::ReadError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
                continue;
            }
            Err(e) => {
                plan.damaged.push(format!("  {}: {e}", path.display()));
                continue;
            }
        };
        let stored = Stored::judge(&bytes, &record.config_hash, cell);
        if let Some(why) = stored.refusal(dir) {
            plan.damaged.push(format!("  {}: {why}", path.display()));
            continue;
        }
        match stored {
            Stored::Valid(r) if r.experiment == record.experiment => pool.push(Candidate {
                dir: dir.clone(),
                bytes,
                is_final: r.is_final(),
                log_sha256: r.log_sha256,
            }),
            _ => plan
                .ignored
                .push((path, "a record of another configuration".to_owned())),
        }
    }
    let any_final = pool.iter().any(|c| c.is_final);
    pool.retain(|c| c.is_final == any_final);
    pool
}

/// The candidate whose record (and log) `cell` gets, or `None` when no folder has one.
/// Records or logs that differ between folders are conflicts, a log that is not the one its
/// record names is damage: both go into `plan`.
fn choose(
    cell: &CellId,
    pool: &[Candidate],
    out_canonical: &Path,
    plan: &mut Decisions,
) -> Result<Option<Step>, MergeError> {
    let file = ResultsFolder::cell_file(cell);
    let Some(first) = pool.first() else {
        return Ok(None);
    };
    for other in &pool[1..] {
        if other.bytes != first.bytes {
            plan.conflicts.push(format!(
                "  {}: {} and {} differ",
                cell.key(),
                first.dir.join(&file).display(),
                other.dir.join(&file).display()
            ));
        }
    }
    // The log goes with the record: every folder with this record must have the same log.
    let with_log: Vec<(&Candidate, PathBuf)> = pool
        .iter()
        .map(|c| (c, log_path(&c.dir.join("logs"), &cell.key())))
        .filter(|(_, p)| p.exists())
        .collect();
    for (_, other) in with_log.iter().skip(1) {
        if !same_file_content(&with_log[0].1, other)? {
            plan.conflicts.push(format!(
                "  {}: {} and {} differ",
                cell.key(),
                with_log[0].1.display(),
                other.display()
            ));
        }
    }
    let chosen = with_log.first().map_or(first, |(c, _)| *c);
    // The log goes with its record: it must be the one the record names (unless the
    // folder carries no logs at all, as a clone of committed results does not).
    if let Some(want) = &chosen.log_sha256
        && chosen.dir.join("logs").is_dir()
    {
        let log = log_path(&chosen.dir.join("logs"), &cell.key());
        if store::file_sha256(&log).ok().as_ref() != Some(want) {
            plan.damaged.push(format!(
                "  {}: missing or not the log its record {} names (sha256); re-run the \
                 experiment on {} to regenerate it, or restore the file",
                log.display(),
                chosen.dir.join(&file).display(),
                chosen.dir.display()
            ));
        }
    }
    let from_out = canonical(&chosen.dir) == out_canonical;
    Ok(Some(Step {
        cell: cell.clone(),
        from: (!from_out).then(|| chosen.dir.clone()),
    }))
}

/// Copies each step's record and log into `store`; returns how many records were copied.
fn copy_steps(store: &ResultsFolder, steps: &[Step]) -> Result<usize, MergeError> {
    let mut copied = 0;
    for step in steps {
        let Some(from) = &step.from else {
            continue;
        };
        let key = step.cell.key();
        let io = |p: &Path, e: std::io::Error| MergeError::Input(format!("{}: {e}", p.display()));
        // The log first: a stored record never points at a missing log.
        let src_log = log_path(&from.join("logs"), &key);
        let dst_log = log_path(&store.logs_dir(), &key);
        if src_log.exists() {
            let bytes = std::fs::read(&src_log).map_err(|e| io(&src_log, e))?;
            std::fs::create_dir_all(store.logs_dir()).map_err(|e| io(&store.logs_dir(), e))?;
            store::atomic_write(&dst_log, &bytes)?;
        } else if dst_log.exists() {
            // The log of a record being replaced (a failed attempt's).
            std::fs::remove_file(&dst_log).map_err(|e| io(&dst_log, e))?;
        }
        let src = from.join(ResultsFolder::cell_file(&step.cell));
        let bytes = std::fs::read(&src).map_err(|e| io(&src, e))?;
        store::atomic_write(&store.cell_path(&step.cell), &bytes)?;
        copied += 1;
    }
    Ok(copied)
}

/// The merge's counts from the records `out` holds now.
fn report(
    out: &Path,
    record: &ExperimentRecord,
    cells: &[CellId],
    records: &[Option<store::CellRecord>],
    copied: usize,
    ignored: Vec<(PathBuf, String)>,
) -> MergeReport {
    let count = |s: Status| {
        records
            .iter()
            .filter(|r| r.as_ref().is_some_and(|r| r.status == s))
            .count()
    };
    MergeReport {
        out: out.to_owned(),
        experiment: record.experiment.clone(),
        config_hash: record.config_hash.clone(),
        total: cells.len(),
        copied,
        ok: count(Status::Ok),
        failed: count(Status::Failed),
        diverged: count(Status::Diverged),
        missing: cells
            .iter()
            .zip(records)
            .filter(|(_, r)| r.is_none())
            .map(|(c, _)| c.clone())
            .collect(),
        ignored,
    }
}
