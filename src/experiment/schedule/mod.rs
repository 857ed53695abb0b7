//! The grid and its scheduler.
//!
//! Cells are vocabulary × head × ground in file order. A cell may name a prerequisite (slope
//! cells need their flat cell): it becomes ready once the prerequisite's record is stored, and
//! receives that record as read back from disk. Ready cells go out costliest critical path first
//! (own estimate plus the costliest chain waiting on it), ties in grid order, to a rayon pool of
//! `jobs` workers; with [`RunOptions::blocks`] (`--in-blocks N`), cells of earlier blocks of N
//! vocabularies first. Since a cell's inputs never depend on what ran when, results are identical
//! for any worker count and completion order.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

mod check;
pub mod fake;
pub mod once;
mod resume;
mod workers;

pub use check::{
    CheckReport, LONG_RUN_S, check, guard_command, human_duration, raw_step_rate, validate_models,
    value_text,
};
use check::{calibrate, guard_long_run};
use workers::{failed_prerequisite, normalise_reason, output_parts, panic_reason};

use super::computer::{
    CellComputer, CellContext, CellError, CellOutput, LogSlot, ModelCache, config_hash,
};
use super::config::Experiment;
use super::plan::shard::{self, Shard, Stage};
use super::plan::{
    self, CellEstimate, CellId, Plan, PlanError, PlanInputs, PlannedCell, cell_seed,
};
use super::progress::{Progress, WorkerHandle};
use super::results::compact::{self, OpaqueLine};
use super::results::{
    CellRecord, EXPERIMENT_FORMAT, ExperimentRecord, ResultsFolder, Status, StoreError,
};

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{}: {message}", file.display())]
    Plan { file: PathBuf, message: String },
    #[error("{0}")]
    ResultsFolder(#[from] StoreError),
    #[error("{0}")]
    Setup(String),
    #[error("{}: mjcf: {message}", file.display())]
    Model { file: PathBuf, message: String },
    #[error(
        "{}: this run would take about {} with {jobs} jobs ({detail}); that is more than the {} a \
         run may take unasked. {advice}, or start it anyway with --allow-long-run",
        file.display(), human_duration(*wall_seconds), human_duration(LONG_RUN_S)
    )]
    TooLong {
        file: PathBuf,
        wall_seconds: f64,
        jobs: usize,
        /// What the estimate counts and the rate it divides by.
        detail: String,
        /// Which settings make it long and what to lower ([`long_run_advice`]).
        advice: String,
    },
}

impl From<PlanError> for RunError {
    fn from(e: PlanError) -> RunError {
        RunError::Plan {
            file: e.file,
            message: e.message,
        }
    }
}

/// A cell computer's answers to what a plan asks.
struct Answers<'a>(&'a dyn CellComputer);

impl PlanInputs for Answers<'_> {
    fn prerequisite(&self, cell: &CellId) -> Option<CellId> {
        self.0.prerequisite(cell)
    }
    fn estimate(&self, cell: &CellId, experiment: &Experiment) -> CellEstimate {
        self.0.estimate(cell, experiment)
    }
    fn shared_work(&self, cell: &CellId) -> Option<String> {
        self.0.shared_work(cell)
    }
}

/// The experiment's cells with their seeds, prerequisites, estimates and priorities, as
/// `computer` answers for them ([`plan::build`]).
pub fn plan(exp: &Experiment, computer: &dyn CellComputer) -> Result<Plan, RunError> {
    plan::build(exp, &Answers(computer)).map_err(RunError::from)
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub jobs: usize,
    pub out: PathBuf,
    /// Discard earlier results in `out`.
    pub fresh: bool,
    /// No progress output (the default of [`RunOptions::new`], for tests).
    pub quiet: bool,
    /// Set (by Ctrl-C) to stop handing out cells.
    pub cancel: Arc<AtomicBool>,
    /// The part of the grid to compute ([`Shard::whole`]: all of it); see [`shard`].
    pub shard: Shard,
    /// A stage of a two-stage run (`--stage`): only that stage's cells, partitioned by shared
    /// work ([`shard::partition_stage`]); stage 2 reads its cells' prerequisites from `out`.
    /// `None`: whole groups, as [`shard::partition`] deals them.
    pub stage: Option<Stage>,
    /// Start even if the estimate exceeds [`LONG_RUN_S`].
    pub allow_long_run: bool,
    /// Test hook: hand out ready cells in an order drawn from this seed instead of by
    /// priority, to show that results do not depend on the order.
    pub shuffle: Option<u64>,
    /// Hand out the cells of the vocabularies in blocks of this many, in file order: no cell
    /// of a block before every cell of the blocks before it is ready. A run stopped early then
    /// holds the largest number of complete vocabularies (an ensemble grows by whole blocks,
    /// docs/ensemble.md); without it the costliest cells go first, whatever their vocabulary.
    /// Never changes a result.
    pub blocks: Option<usize>,
}

impl RunOptions {
    pub fn new(out: impl Into<PathBuf>, jobs: usize) -> RunOptions {
        RunOptions {
            jobs,
            out: out.into(),
            fresh: false,
            quiet: true,
            cancel: Arc::new(AtomicBool::new(false)),
            shard: Shard::whole(),
            stage: None,
            allow_long_run: false,
            shuffle: None,
            blocks: None,
        }
    }
}

/// A cell that did not end well, for the final table.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub cell: CellId,
    pub status: Status,
    pub reason: String,
    pub file: PathBuf,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    pub out: PathBuf,
    pub config_hash: String,
    pub shard: Shard,
    pub stage: Option<Stage>,
    /// Cells of the shard (of the grid, when not sharded).
    pub total: usize,
    /// Complete cells found from an earlier run and kept.
    pub reused: usize,
    /// Of `reused`, the cells known only by a compact line (`compact/<vocabulary>.jsonl`,
    /// docs/ensemble-results.md): no full record, not recomputed.
    pub from_compact: usize,
    /// Cells computed (or failed) in this run.
    pub computed: usize,
    pub ok: usize,
    /// Failed and diverged cells, in grid order.
    pub problems: Vec<Problem>,
    /// Cells without a result (interrupted).
    pub missing: usize,
    pub interrupted: bool,
    /// The first result that could not be stored (a full disk, a broken folder): the run
    /// stopped handing out cells after it.
    pub store_failure: Option<String>,
    /// Why `summary.json`/`summary.csv` could not be written (e.g. a full disk), if so.
    pub summary_error: Option<String>,
    /// What this run cost: mj_step calls simulated, wall time, and how that compares with a
    /// bare mj_step loop on as many threads.
    pub accounting: RunAccounting,
}

/// A run's step accounting (written to `timings/run.json` too).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct RunAccounting {
    pub jobs: usize,
    /// mj_step calls the run made (every thread, the calibration not included).
    pub simulated_steps: u64,
    pub wall_s: f64,
    /// Steps per second of `jobs` bare mj_step loops at once, measured at start-up.
    pub raw_steps_per_s: f64,
    /// (simulated_steps / raw_steps_per_s) / wall_s: 1 when every core stepped MuJoCo as fast
    /// as the bare loop for the whole run.
    pub efficiency: f64,
    /// CPU time of the worker threads ÷ (jobs × wall): the share of the time the workers were
    /// busy at all, whatever they simulated (Linux: /proc/thread-self/stat; else absent).
    pub busy_share: Option<f64>,
}

impl RunReport {
    pub fn failed(&self) -> usize {
        self.problems
            .iter()
            .filter(|p| p.status == Status::Failed)
            .count()
    }
}

/// The record written to `experiment.json`.
pub fn experiment_record(
    exp: &Experiment,
    hash: &str,
    computer: &dyn CellComputer,
) -> ExperimentRecord {
    ExperimentRecord {
        format: EXPERIMENT_FORMAT,
        experiment: exp.name.clone(),
        config_hash: hash.to_owned(),
        mujoco: crate::mujoco::version_string(),
        computer: computer.fingerprint(),
        config: serde_json::from_str(&exp.canonical_json()).expect("canonical JSON parses"),
        digest: None,
    }
}

/// What every phase of a run reads.
pub(super) struct Run<'a> {
    pub(super) exp: &'a Experiment,
    pub(super) computer: &'a dyn CellComputer,
    pub(super) opts: &'a RunOptions,
    pub(super) plan: &'a Plan,
    pub(super) models: &'a ModelCache,
    pub(super) store: &'a ResultsFolder,
    pub(super) hash: &'a str,
}

/// The cells this run is responsible for: its shard's and stage's.
pub(super) struct Selection {
    /// Indices into [`Plan::cells`], in grid order.
    pub(super) cells: Vec<usize>,
    /// By plan index: whether the cell is this run's.
    pub(super) mine: Vec<bool>,
}

/// Runs the grid; returns when every cell has a result or after a cancellation. The phases:
/// plan and check the inputs, open the folder, find what is done ([`resume::gather`]),
/// compute the rest on the worker pool ([`workers::compute`]), then write the summaries and
/// account for the run.
pub fn run(
    exp: &Experiment,
    computer: &dyn CellComputer,
    opts: &RunOptions,
) -> Result<RunReport, RunError> {
    crate::mujoco::init().map_err(|e| RunError::Setup(e.to_string()))?;
    let models = ModelCache::for_experiment(exp);
    let hash = config_hash(exp, &models, computer);
    let plan = plan(exp, computer)?;
    validate_models(exp)?;
    let selection = select(exp, &plan, &models, opts)?;
    let record = experiment_record(exp, &hash, computer);
    let store = open_store(&plan, &selection, &record, opts)?;
    let run = Run {
        exp,
        computer,
        opts,
        plan: &plan,
        models: &models,
        store: &store,
        hash: &hash,
    };
    let mut resumed = resume::gather(&run, &selection)?;
    let computed = workers::compute(&run, &selection, &mut resumed, record.file_bytes())?;
    let summary_error = write_summaries(&run, &selection, &computed.records, &resumed.compact);
    let (problems, store_failure) = problems(&run, &resumed, &computed);
    let accounting = computed.clock.accounting();
    write_run_timings(&run, &accounting);
    let line = |i: usize| resumed.line(&plan, i);
    let done = computed.records.iter().filter(|r| r.is_some()).count() + resumed.from_compact;
    // Cells of this shard never finished (interrupted, or not started after a store failure);
    // a cell whose result could not be stored counts as failed, not here.
    let missing = selection.cells.len() - done - computed.unstored.len();
    Ok(RunReport {
        out: opts.out.clone(),
        config_hash: hash.clone(),
        shard: opts.shard,
        stage: opts.stage,
        total: selection.cells.len(),
        reused: resumed.reused,
        from_compact: resumed.from_compact,
        computed: done - resumed.reused,
        ok: computed
            .records
            .iter()
            .filter(|r| r.as_ref().is_some_and(|r| r.status == Status::Ok))
            .count()
            + (0..plan.cells.len())
                .filter_map(line)
                .filter(|l| l.status == Status::Ok)
                .count(),
        problems,
        missing,
        interrupted: missing > 0 && opts.cancel.load(Ordering::Relaxed),
        store_failure,
        summary_error,
        accounting,
    })
}

/// This run's cells (shard and stage), with the long-run guard and the option clashes checked
/// before anything is written.
fn select(
    exp: &Experiment,
    plan: &Plan,
    models: &ModelCache,
    opts: &RunOptions,
) -> Result<Selection, RunError> {
    let selected =
        shard::select_stage(plan, opts.shard, opts.stage).map_err(|message| RunError::Plan {
            file: exp.file.clone(),
            message,
        })?;
    let mut mine = vec![false; plan.cells.len()];
    for &i in &selected {
        mine[i] = true;
    }
    if !opts.allow_long_run {
        let jobs = opts.jobs.clamp(1, 512).min(selected.len().max(1));
        let cells: Vec<&PlannedCell> = selected.iter().map(|&i| &plan.cells[i]).collect();
        guard_long_run(exp, models, &cells, jobs)?;
    }
    if opts.fresh && opts.stage == Some(Stage::Two) {
        return Err(RunError::Setup(format!(
            "--fresh cannot be combined with --stage 2: it would discard the flat cells stage 1 \
             stored in {} for stage 2 to replay",
            opts.out.display()
        )));
    }
    Ok(Selection {
        cells: selected,
        mine,
    })
}

/// The results folder, opened (and locked) for the whole grid or for this shard's cells.
fn open_store(
    plan: &Plan,
    selection: &Selection,
    record: &ExperimentRecord,
    opts: &RunOptions,
) -> Result<ResultsFolder, RunError> {
    if opts.shard.is_whole() {
        return Ok(ResultsFolder::open(&opts.out, record, opts.fresh)?);
    }
    if opts.fresh {
        return Err(RunError::Setup(format!(
            "--fresh cannot be combined with a shard ({}): it would discard the other shards' \
             results too; empty {} before the job instead",
            opts.shard,
            opts.out.display()
        )));
    }
    let own: Vec<CellId> = selection
        .cells
        .iter()
        .map(|&i| plan.cells[i].id.clone())
        .collect();
    Ok(ResultsFolder::open_shard(
        &opts.out, record, opts.shard, &own,
    )?)
}

/// The summaries cover the whole grid: the other shards' cells as stored so far. Under the
/// lock, the last shard to finish writes them with every shard's cells. A full disk must not
/// hide the cells' outcomes: its error is returned to be reported with them.
fn write_summaries(
    run: &Run<'_>,
    selection: &Selection,
    records: &[Option<CellRecord>],
    compact: &BTreeMap<String, OpaqueLine>,
) -> Option<String> {
    let store = run.store;
    match store.lock_meta() {
        Ok(_meta) => {
            let all: Vec<Option<CellRecord>> = records
                .iter()
                .zip(&run.plan.cells)
                .zip(&selection.mine)
                .map(|((r, c), &mine)| if mine { r.clone() } else { store.load(&c.id) })
                .collect();
            let ids = run.plan.ids();
            store
                .write_summary_with(&ids, &all, compact, &run.computer.summaries(&ids, &all))
                .err()
                .map(|e| e.to_string())
        }
        Err(e) => Some(e.to_string()),
    }
}

/// The cells that did not end well (failed, diverged, or not stored), in grid order, and the
/// first result that could not be stored.
fn problems(
    run: &Run<'_>,
    resumed: &resume::Resumed,
    computed: &workers::Computed,
) -> (Vec<Problem>, Option<String>) {
    let plan = run.plan;
    let line = |i: usize| resumed.line(plan, i);
    let mut problems = Vec::new();
    for (i, r) in computed.records.iter().enumerate() {
        if let Some(r) = r
            && r.status != Status::Ok
        {
            problems.push((i, r.status, r.reason.clone().unwrap_or_default()));
        }
        if let Some(l) = line(i)
            && l.status != Status::Ok
        {
            problems.push((i, l.status, l.reason.clone().unwrap_or_default()));
        }
    }
    let unstored = &computed.unstored;
    let store_failure = unstored.first().map(|(_, reason)| reason.clone());
    problems.extend(
        unstored
            .iter()
            .map(|(i, r)| (*i, Status::Failed, r.clone())),
    );
    problems.sort_by_key(|p| p.0);
    let problems = problems
        .into_iter()
        .map(|(i, status, reason)| Problem {
            cell: plan.cells[i].id.clone(),
            status,
            reason,
            file: if line(i).is_some() {
                compact::vocabulary_file(run.store.out(), &plan.cells[i].id.vocabulary)
            } else {
                run.store.cell_path(&plan.cells[i].id)
            },
        })
        .collect();
    (problems, store_failure)
}

/// `timings/run.json` (or the stage's and shard's own), when the run simulated anything.
fn write_run_timings(run: &Run<'_>, accounting: &RunAccounting) {
    if accounting.simulated_steps == 0 {
        return;
    }
    let opts = run.opts;
    // Shards sharing a folder each keep their own.
    let mut name = "run".to_owned();
    if let Some(stage) = opts.stage {
        name += &format!("_stage_{stage}");
    }
    if !opts.shard.is_whole() {
        name += &format!("_shard_{}", opts.shard.to_string().replace('/', "_of_"));
    }
    let mut timings = serde_json::to_value(accounting).expect("plain");
    if let Some(sharing) = run.computer.sharing() {
        timings["sharing"] = sharing;
    }
    let _ = run.store.write_timings(&name, &timings);
}

/// The record a run of the grid would store for `cell` (config hash `hash`) given
/// `prerequisite` (as stored), computed here outside the scheduler with [`compute_cell`] (no
/// log, no timings) and returned as it reads back from its file: what `runner ensemble verify`
/// compares with a committed cell. The mapping is the run's own (a failed prerequisite fails
/// the cell uncomputed; errors and panics become failed or diverged records).
pub fn compute_record(
    exp: &Experiment,
    computer: &dyn CellComputer,
    hash: &str,
    cell: &CellId,
    prerequisite: Option<&CellRecord>,
) -> CellRecord {
    let (status, reason, result) = match failed_prerequisite(prerequisite) {
        Some(reason) => (Status::Failed, Some(reason), serde_json::Value::Null),
        None => match catch_unwind(AssertUnwindSafe(|| {
            compute_cell(exp, computer, cell, prerequisite, None)
        })) {
            Ok(Ok(out)) => output_parts(out),
            Ok(Err(CellError::Diverged(r))) => (Status::Diverged, Some(r), serde_json::Value::Null),
            // Never cancelled here: a cancellation would be a failure of the check.
            Ok(Err(e)) => (Status::Failed, Some(e.to_string()), serde_json::Value::Null),
            Err(panic) => (
                Status::Failed,
                Some(panic_reason(panic.as_ref())),
                serde_json::Value::Null,
            ),
        },
    };
    let seed = cell_seed(exp.seed, cell);
    let mut rec = CellRecord::unsealed(&exp.name, hash, cell, seed, status, reason, result);
    normalise_reason(&mut rec);
    ResultsFolder::as_stored(&rec)
}

/// Computes one cell outside the scheduler (for a computer's own tests and for debugging):
/// quiet, never cancelled, logging into `log_dir` if given (else not at all). `prerequisite` is
/// what the cell would receive as its prerequisite's record.
pub fn compute_cell(
    exp: &Experiment,
    computer: &dyn CellComputer,
    cell: &CellId,
    prerequisite: Option<&CellRecord>,
    log_dir: Option<&Path>,
) -> Result<CellOutput, CellError> {
    crate::mujoco::init()?;
    let models = ModelCache::for_experiment(exp);
    let progress = Progress::new(true, 1, 1, 0, 0.0);
    let cancel = AtomicBool::new(false);
    let mut ctx = CellContext {
        cell,
        experiment: exp,
        seed: cell_seed(exp.seed, cell),
        models: &models,
        prerequisite,
        progress: WorkerHandle {
            progress: &progress,
            worker: 0,
        },
        cancel: &cancel,
        log: LogSlot {
            level: if log_dir.is_some() {
                exp.logging
            } else {
                crate::experiment::LogLevel::None
            },
            dir: log_dir.map(Path::to_path_buf).unwrap_or_default(),
            key: cell.key(),
            metadata: [
                ("cell", cell.key()),
                ("vocabulary", cell.vocabulary.clone()),
                ("head", cell.head.name().to_owned()),
                ("ground", cell.ground.name()),
            ]
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v))
            .collect(),
            experiment_json: Arc::new(
                experiment_record(exp, &config_hash(exp, &models, computer), computer).file_bytes(),
            ),
            why_none: Default::default(),
            log: Default::default(),
        },
    };
    progress.start_cell(0, &cell.key());
    let out = computer.compute(cell, &mut ctx);
    if let Some(log) = ctx.log.log.take() {
        if out.is_ok() {
            log.finish()?;
        } else {
            log.abandon();
        }
    }
    out
}
