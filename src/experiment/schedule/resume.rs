//! What a run finds done in its results folder: kept records (digest and log intact), compact
//! lines standing for cells, the cells left to compute, and the prerequisites outside the run
//! read from the folder.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use super::{Run, RunError, RunOptions, Selection};
use crate::experiment::config::Experiment;
use crate::experiment::plan::{CellId, Plan};
use crate::experiment::results::compact::{self, OpaqueLine};
use crate::experiment::results::{self as store, CellRecord, ResultsFolder, Stored};

/// What a run found done, and what is left to compute.
pub(super) struct Resumed {
    /// By plan index: the kept records of this run's cells, and the prerequisites outside the
    /// run read from the folder.
    pub(super) records: Vec<Option<Arc<CellRecord>>>,
    /// Compact lines of this configuration with a final status, by cell key.
    pub(super) compact: BTreeMap<String, OpaqueLine>,
    /// By plan index: this run's cells known only by a compact line (not recomputed).
    pub(super) compact_only: Vec<bool>,
    /// The cells to compute, in grid order.
    pub(super) todo: Vec<usize>,
    /// Complete cells kept: records and compact lines.
    pub(super) reused: usize,
    /// Of `reused`, those known only by a compact line.
    pub(super) from_compact: usize,
}

impl Resumed {
    /// The compact line cell `i` is known by, if it is known only by one.
    pub(super) fn line(&self, plan: &Plan, i: usize) -> Option<&OpaqueLine> {
        self.compact_only[i]
            .then(|| self.compact.get(&plan.cells[i].id.key()))
            .flatten()
    }
}

/// Finds what is done: records, then compact lines (a cell known only by its line is
/// recomputed when a cell needing its full record is still to compute), then the
/// prerequisites outside the run. A missing or failed one of those stops the run before
/// anything is computed.
pub(super) fn gather(run: &Run<'_>, selection: &Selection) -> Result<Resumed, RunError> {
    let mut records = kept_records(run, selection);
    let compact = compact_lines(run)?;
    let (compact_only, todo) = cells_to_compute(run, selection, &records, &compact);
    let from_compact = compact_only.iter().filter(|c| **c).count();
    let reused = records.iter().filter(|r| r.is_some()).count() + from_compact;
    prerequisites_from_folder(run, selection, &todo, &compact, &mut records)?;
    Ok(Resumed {
        records,
        compact,
        compact_only,
        todo,
        reused,
        from_compact,
    })
}

/// By plan index: this run's cells' records that count as done and are final.
fn kept_records(run: &Run<'_>, selection: &Selection) -> Vec<Option<Arc<CellRecord>>> {
    let mut without_digest = Vec::new();
    let records = run
        .plan
        .cells
        .iter()
        .zip(&selection.mine)
        .map(|(c, &mine)| {
            mine.then(|| kept_record(run.store, &c.id, &mut without_digest))
                .flatten()
                .filter(CellRecord::is_final)
                .map(Arc::new)
        })
        .collect();
    warn_without_digest(run.store, &without_digest);
    records
}

/// A cell with no record but a compact line of this configuration with a final status counts
/// as done (docs/ensemble-results.md); --fresh discards them as it does records.
fn compact_lines(run: &Run<'_>) -> Result<BTreeMap<String, OpaqueLine>, RunError> {
    if run.opts.fresh {
        return Ok(BTreeMap::new());
    }
    let plan = run.plan;
    let index: HashMap<String, usize> = plan
        .cells
        .iter()
        .enumerate()
        .map(|(i, c)| (c.id.key(), i))
        .collect();
    Ok(run
        .store
        .load_compact(&run.exp.grid.vocabularies)?
        .into_iter()
        .filter(|(key, line)| {
            index
                .get(key)
                .is_some_and(|&i| plan.cells[i].id == line.cell && plan.cells[i].seed == line.seed)
        })
        .collect())
}

/// By plan index, the cells known only by a compact line, and the cells to compute (in grid
/// order). A compact line holds no full record, and a dependent cell needs its prerequisite's:
/// a cell known only by its line is recomputed when a cell needing it is still to compute, here
/// or (stage 1) in a later run of the folder.
fn cells_to_compute(
    run: &Run<'_>,
    selection: &Selection,
    records: &[Option<Arc<CellRecord>>],
    compact: &BTreeMap<String, OpaqueLine>,
) -> (Vec<bool>, Vec<usize>) {
    let plan = run.plan;
    let n = plan.cells.len();
    let in_shard = &selection.mine;
    let has_line = |i: usize| compact.contains_key(&plan.cells[i].id.key());
    let mut compact_only: Vec<bool> = (0..n)
        .map(|i| in_shard[i] && records[i].is_none() && has_line(i))
        .collect();
    let mut todo: Vec<usize> = selection
        .cells
        .iter()
        .copied()
        .filter(|&i| records[i].is_none() && !compact_only[i])
        .collect();
    let mut needing: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, c) in plan.cells.iter().enumerate() {
        if let Some(p) = c.prerequisite {
            needing[p].push(i);
        }
    }
    let pending_elsewhere = |j: usize| {
        !in_shard[j]
            && !has_line(j)
            && run
                .store
                .load(&plan.cells[j].id)
                .is_none_or(|r| !r.is_final())
    };
    let mut stack = todo.clone();
    for i in 0..n {
        if compact_only[i] && needing[i].iter().any(|&j| pending_elsewhere(j)) {
            compact_only[i] = false;
            todo.push(i);
            stack.push(i);
        }
    }
    while let Some(i) = stack.pop() {
        if let Some(p) = plan.cells[i].prerequisite
            && compact_only[p]
        {
            compact_only[p] = false;
            todo.push(p);
            stack.push(p);
        }
    }
    todo.sort_unstable();
    (compact_only, todo)
}

/// Prerequisites outside the run's cells (stage 2: the flat cells, stored by stage 1) come
/// from the folder, into `records`. A cell never waits for one that no run of its own
/// computes: a missing or failed one is an error naming them.
fn prerequisites_from_folder(
    run: &Run<'_>,
    selection: &Selection,
    todo: &[usize],
    compact: &BTreeMap<String, OpaqueLine>,
    records: &mut [Option<Arc<CellRecord>>],
) -> Result<(), RunError> {
    let plan = run.plan;
    let mut absent: Vec<(usize, Option<CellRecord>)> = Vec::new();
    for &i in todo {
        if let Some(p) = plan.cells[i].prerequisite
            && !selection.mine[p]
            && records[p].is_none()
            && !absent.iter().any(|(q, _)| *q == p)
        {
            match run.store.load(&plan.cells[p].id) {
                Some(r) if r.is_final() => records[p] = Some(Arc::new(r)),
                other => absent.push((p, other)),
            }
        }
    }
    if absent.is_empty() {
        return Ok(());
    }
    Err(RunError::Setup(missing_prerequisites(
        run.exp, run.opts, plan, &absent, run.store, compact,
    )))
}

/// The stored record of `cell` if it counts as done: digest intact, and the log it names there
/// as written. A record that was edited or damaged, or whose log went missing or changed, is
/// recomputed, and a line on stderr says so (so the log comes back too: results are
/// deterministic). Format-1 records do not count ([`warn_without_digest`] says what to do).
fn kept_record(
    store: &ResultsFolder,
    cell: &CellId,
    without_digest: &mut Vec<CellId>,
) -> Option<CellRecord> {
    let path = store.cell_path(cell);
    let recompute = |why: &str| {
        eprintln!("warning: {why}; cell {} will be recomputed", cell.key());
        None
    };
    match store.examine(cell) {
        Stored::Valid(r) => match store.log_problem(&r) {
            None => Some(r),
            Some(why) => recompute(&why),
        },
        Stored::Corrupt => recompute(&format!(
            "{}: its digest does not match its content (edited or damaged)",
            path.display()
        )),
        Stored::Unreadable(why) => recompute(&format!("{}: {why}", path.display())),
        Stored::Misplaced(r) => recompute(&format!(
            "{}: it holds the record of cell {}, not of this cell (copied, renamed or swapped)",
            path.display(),
            r.cell.key()
        )),
        Stored::WithoutDigest(_) => {
            without_digest.push(cell.clone());
            None
        }
        Stored::Absent | Stored::Other(_) => None,
    }
}

/// One line for the run's format-1 records (no digest), which it recomputes: how to keep them.
fn warn_without_digest(store: &ResultsFolder, old: &[CellId]) {
    if let Some(first) = old.first() {
        eprintln!(
            "warning: {} of the records in {} ({} among them) are of format {}, written before \
             records carried a digest; this run recomputes them. To keep them instead, stop it \
             and run `runner upgrade {}` first (it adds the digests, trusting the records' \
             content as format {} did)",
            old.len(),
            store.cells_dir().display(),
            store.cell_path(first).display(),
            store::FORMAT_WITHOUT_DIGEST,
            store.out().display(),
            store::FORMAT_WITHOUT_DIGEST,
        );
    }
}

/// Prerequisites named in a message before the rest are counted.
const NAMED_PREREQUISITES: usize = 20;

/// Why a run (stage 2) cannot start: its cells' prerequisites, outside the run, that `store`
/// holds no complete record of (`None`) or a failed one, and what to do.
fn missing_prerequisites(
    exp: &Experiment,
    opts: &RunOptions,
    plan: &Plan,
    absent: &[(usize, Option<CellRecord>)],
    store: &ResultsFolder,
    compact: &BTreeMap<String, OpaqueLine>,
) -> String {
    let mut lines: Vec<String> = absent
        .iter()
        .take(NAMED_PREREQUISITES)
        .map(|(p, rec)| {
            let id = &plan.cells[*p].id;
            match rec {
                None if compact.contains_key(&id.key()) => format!(
                    "  {id}: only a compact line ({}); the cells replaying it need its full \
                     record at {}",
                    compact::vocabulary_file(store.out(), &id.vocabulary).display(),
                    store.cell_path(id).display()
                ),
                None => format!(
                    "  {id}: missing (no complete record of this configuration at {})",
                    store.cell_path(id).display()
                ),
                Some(r) => format!(
                    "  {id}: failed ({})",
                    r.reason.as_deref().unwrap_or("no reason given")
                ),
            }
        })
        .collect();
    if absent.len() > NAMED_PREREQUISITES {
        lines.push(format!("  and {} more", absent.len() - NAMED_PREREQUISITES));
    }
    let mut what = match opts.stage {
        Some(stage) => format!("stage {stage}"),
        None => "this run".to_owned(),
    };
    if !opts.shard.is_whole() {
        what += &format!(", shard {},", opts.shard);
    }
    let out = opts.out.display();
    format!(
        "{what} replays the records of {} prerequisite cells that {out} does not hold \
         complete:\n{}\nrun stage 1 first (runner {} --stage 1 --out {out}, on one machine or \
         as shards --shard I/N of any N; it recomputes failed cells), then this run again",
        absent.len(),
        lines.join("\n"),
        exp.file.display(),
    )
}
