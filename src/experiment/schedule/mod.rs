//! The grid and its scheduler.
//!
//! Cells are vocabulary × head × ground in file order. A cell may name a prerequisite (slope
//! cells need their flat cell): it becomes ready once the prerequisite's record is stored, and
//! receives that record as read back from disk. Ready cells go out costliest critical path first
//! (own estimate plus the costliest chain waiting on it), ties in grid order, to a rayon pool of
//! `jobs` workers; with [`RunOptions::blocks`] (`--in-blocks N`), cells of earlier blocks of N
//! vocabularies first. Since a cell's inputs never depend on what ran when, results are identical
//! for any worker count and completion order.

use std::cmp::Ordering as CmpOrdering;
use std::collections::{BTreeMap, BinaryHeap, HashMap, HashSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

pub mod fake;
pub mod once;

use super::computer::{
    CellComputer, CellContext, CellError, CellOutput, CellStatus, LogSlot, ModelCache, config_hash,
};
use super::config::Experiment;
use super::plan::shard::{self, ClusterEstimate, Shard, Stage};
use super::plan::{
    self, CellEstimate, CellId, Plan, PlanError, PlanInputs, PlannedCell, cell_seed,
};
use super::progress::{Progress, WorkerHandle};
use super::results::compact::{self, OpaqueLine};
use super::results::{
    self as store, CellRecord, EXPERIMENT_FORMAT, ExperimentRecord, FORMAT, Status, Store,
    StoreError, Stored,
};
use crate::robot::Robot;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{}: {message}", file.display())]
    Plan { file: PathBuf, message: String },
    #[error("{0}")]
    Store(#[from] StoreError),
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

/// Estimated wall time above which a run is refused unless asked for (`allow_long_run`).
pub const LONG_RUN_S: f64 = 48.0 * 3600.0;

/// `3 s`, `12 min`, `5 h 02 min`, `3.5 days`.
pub fn human_duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "forever".into();
    }
    let s = seconds.round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min", (s + 30) / 60),
        3600..172_800 => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
        _ if seconds < 1e3 * 365.25 * 86400.0 => format!("{:.1} days", seconds / 86400.0),
        _ => format!("{:.1e} years", seconds / (365.25 * 86400.0)),
    }
}

/// Compiles each head of the grid from the experiment's MJCF (without physics overrides),
/// checks its `<option>`s, `<size memory>` and motor ranges ([`crate::mujoco::Model::check_options`],
/// in [`crate::robot::model::RobotModel::load`]) and resolves every name MiniDog6M needs, so a
/// missing, malformed, incomplete or unsimulatable model (a zero timestep that would loop
/// forever, a NaN gravity that would diverge) is a bad input reported before anything is
/// written, not a failure (or a hang) of every cell.
pub fn validate_models(exp: &Experiment) -> Result<(), RunError> {
    let ground = exp.grid.grounds[0];
    for &head in &exp.grid.heads {
        crate::robot::model::RobotModel::load(
            &exp.mjcf,
            head,
            ground,
            crate::robot::model::PhysicsOverrides::default(),
        )
        .map_err(|e| RunError::Model {
            file: exp.file.clone(),
            message: e.to_string(),
        })?;
    }
    Ok(())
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

/// This thread's CPU time (user + system) so far, where /proc has it. /proc reports it in
/// clock ticks of 1/100 s (USER_HZ, fixed for this interface).
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // Fields after the command name, which is in parentheses and may contain spaces.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<u64>().ok();
    Some((ticks(11)? + ticks(12)?) as f64 / 100.0)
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

/// Priority-queue entry: lower block first (see [`RunOptions::blocks`]; 0 without blocks),
/// then higher priority, then lower grid index.
#[derive(PartialEq)]
struct Ready(usize, f64, usize);
impl Eq for Ready {}
impl PartialOrd for Ready {
    fn partial_cmp(&self, other: &Self) -> Option<CmpOrdering> {
        Some(self.cmp(other))
    }
}
impl Ord for Ready {
    fn cmp(&self, other: &Self) -> CmpOrdering {
        other
            .0
            .cmp(&self.0)
            .then(self.1.total_cmp(&other.1))
            .then(other.2.cmp(&self.2))
    }
}

struct Sched {
    ready: BinaryHeap<Ready>,
    records: Vec<Option<Arc<CellRecord>>>,
    running: usize,
    /// Per shared-work key ([`CellComputer::shared_work`]): its cells running while none of
    /// them has finished, i.e. while its shared work is (probably) being computed.
    warming: HashMap<String, usize>,
    /// Keys one of whose cells has finished: their shared work is done.
    warm: HashSet<String>,
}

impl Sched {
    /// The best ready cell, passing over those that would wait for a running cell's shared
    /// work while another is ready.
    fn next(&mut self, keys: &[Option<String>]) -> Option<usize> {
        let waits = |s: &Sched, i: usize| {
            keys[i]
                .as_ref()
                .is_some_and(|k| !s.warm.contains(k) && s.warming.contains_key(k))
        };
        let mut passed = Vec::new();
        let mut chosen = None;
        while let Some(entry) = self.ready.pop() {
            if waits(self, entry.2) {
                passed.push(entry);
            } else {
                chosen = Some(entry.2);
                break;
            }
        }
        // Popped in priority order: the first passed over is the best of them.
        let mut passed = passed.into_iter();
        let chosen = chosen.or_else(|| passed.next().map(|e| e.2));
        self.ready.extend(passed);
        if let Some(k) = chosen.and_then(|i| keys[i].as_ref())
            && !self.warm.contains(k)
        {
            *self.warming.entry(k.clone()).or_default() += 1;
        }
        chosen
    }

    fn finished(&mut self, i: usize, keys: &[Option<String>]) {
        if let Some(k) = &keys[i] {
            self.warming.remove(k);
            self.warm.insert(k.clone());
        }
    }
}

enum Outcome {
    Stored(Box<CellRecord>),
    /// Could not be stored (I/O): reported, not counted as done.
    Unstored,
    Cancelled,
}

/// Runs the grid; returns when every cell has a result or after a cancellation.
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
    let n = plan.cells.len();
    let selected =
        shard::select_stage(&plan, opts.shard, opts.stage).map_err(|message| RunError::Plan {
            file: exp.file.clone(),
            message,
        })?;
    let mut in_shard = vec![false; n];
    for &i in &selected {
        in_shard[i] = true;
    }
    if !opts.allow_long_run {
        let jobs = opts.jobs.clamp(1, 512).min(selected.len().max(1));
        let cells: Vec<&PlannedCell> = selected.iter().map(|&i| &plan.cells[i]).collect();
        guard_long_run(exp, &models, &cells, jobs)?;
    }
    if opts.fresh && opts.stage == Some(Stage::Two) {
        return Err(RunError::Setup(format!(
            "--fresh cannot be combined with --stage 2: it would discard the flat cells stage 1 \
             stored in {} for stage 2 to replay",
            opts.out.display()
        )));
    }
    let record = experiment_record(exp, &hash, computer);
    let store = if opts.shard.is_whole() {
        Store::open(&opts.out, &record, opts.fresh)?
    } else {
        if opts.fresh {
            return Err(RunError::Setup(format!(
                "--fresh cannot be combined with a shard ({}): it would discard the other \
                 shards' results too; empty {} before the job instead",
                opts.shard,
                opts.out.display()
            )));
        }
        let own: Vec<CellId> = selected.iter().map(|&i| plan.cells[i].id.clone()).collect();
        Store::open_shard(&opts.out, &record, opts.shard, &own)?
    };

    let mut without_digest = Vec::new();
    let mut records: Vec<Option<Arc<CellRecord>>> = plan
        .cells
        .iter()
        .zip(&in_shard)
        .map(|(c, &mine)| {
            mine.then(|| kept_record(&store, &c.id, &mut without_digest))
                .flatten()
                .filter(CellRecord::is_final)
                .map(Arc::new)
        })
        .collect();
    warn_without_digest(&store, &without_digest);
    // A cell with no record but a compact line of this configuration with a final status
    // counts as done (docs/ensemble-results.md); --fresh discards them as it does records.
    let compact: BTreeMap<String, OpaqueLine> = if opts.fresh {
        BTreeMap::new()
    } else {
        let index: HashMap<String, usize> = plan
            .cells
            .iter()
            .enumerate()
            .map(|(i, c)| (c.id.key(), i))
            .collect();
        store
            .load_compact(&exp.grid.vocabularies)?
            .into_iter()
            .filter(|(key, line)| {
                index.get(key).is_some_and(|&i| {
                    plan.cells[i].id == line.cell && plan.cells[i].seed == line.seed
                })
            })
            .collect()
    };
    let has_line = |i: usize| compact.contains_key(&plan.cells[i].id.key());
    let mut compact_only: Vec<bool> = (0..n)
        .map(|i| in_shard[i] && records[i].is_none() && has_line(i))
        .collect();
    let mut todo: Vec<usize> = selected
        .iter()
        .copied()
        .filter(|&i| records[i].is_none() && !compact_only[i])
        .collect();
    // A compact line holds no full record, and a dependent cell needs its prerequisite's: a
    // cell known only by its line is recomputed when a cell needing it is still to compute,
    // here or (stage 1) in a later run of the folder.
    let mut needing: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, c) in plan.cells.iter().enumerate() {
        if let Some(p) = c.prerequisite {
            needing[p].push(i);
        }
    }
    let pending_elsewhere = |j: usize| {
        !in_shard[j] && !has_line(j) && store.load(&plan.cells[j].id).is_none_or(|r| !r.is_final())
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
    let from_compact = compact_only.iter().filter(|c| **c).count();
    let reused = records.iter().filter(|r| r.is_some()).count() + from_compact;
    // Prerequisites outside the run's cells (stage 2: the flat cells, stored by stage 1) come
    // from the folder. A cell never waits for one that no run of its own computes: a missing
    // or failed one stops the run before anything is computed.
    let mut absent: Vec<(usize, Option<CellRecord>)> = Vec::new();
    for &i in &todo {
        if let Some(p) = plan.cells[i].prerequisite
            && !in_shard[p]
            && records[p].is_none()
            && !absent.iter().any(|(q, _)| *q == p)
        {
            match store.load(&plan.cells[p].id) {
                Some(r) if r.is_final() => records[p] = Some(Arc::new(r)),
                other => absent.push((p, other)),
            }
        }
    }
    if !absent.is_empty() {
        return Err(RunError::Setup(missing_prerequisites(
            exp, opts, &plan, &absent, &store, &compact,
        )));
    }
    let cost = |i: usize| plan.cells[i].estimate.sim_seconds.max(1e-9);
    let todo_cost: f64 = todo.iter().map(|&i| cost(i)).sum();
    let priority = |i: usize| match opts.shuffle {
        Some(seed) => crate::robot::knockdown::trial_seed(seed, i as u64) as f64,
        None => plan.cells[i].priority,
    };
    let vocabulary_index: HashMap<&str, usize> = exp
        .grid
        .vocabularies
        .iter()
        .enumerate()
        .map(|(k, v)| (v.as_str(), k))
        .collect();
    let block = |i: usize| {
        opts.blocks.map_or(0, |size| {
            vocabulary_index[plan.cells[i].id.vocabulary.as_str()] / size.max(1)
        })
    };
    let mut dependents = vec![Vec::new(); n];
    let mut ready = BinaryHeap::new();
    for &i in &todo {
        match plan.cells[i].prerequisite {
            Some(p) if records[p].is_none() => dependents[p].push(i),
            _ => ready.push(Ready(block(i), priority(i), i)),
        }
    }
    let shared_work: Vec<Option<String>> = plan
        .cells
        .iter()
        .map(|c| computer.shared_work(&c.id))
        .collect();
    let jobs = opts.jobs.clamp(1, 512).min(todo.len().max(1));
    let raw_steps_per_s = if todo.is_empty() {
        0.0
    } else {
        calibrate(exp, &models, jobs)?
    };
    // The run's wall time and steps start after the calibration.
    let started = Instant::now();
    let steps_before = crate::mujoco::steps_simulated();
    let progress = Progress::new(opts.quiet, jobs, selected.len(), reused, todo_cost);
    let shared = (
        Mutex::new(Sched {
            ready,
            records: std::mem::take(&mut records),
            running: 0,
            warming: HashMap::new(),
            warm: HashSet::new(),
        }),
        Condvar::new(),
    );
    let problems_io: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    let metadata_base: BTreeMap<String, String> = [
        ("experiment", exp.name.clone()),
        ("config_hash", hash.clone()),
        ("config", exp.canonical_json()),
        ("logging", exp.logging.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();

    let experiment_json = Arc::new(record.file_bytes());
    let run_cell = |i: usize, worker: usize, prerequisite: Option<Arc<CellRecord>>| -> Outcome {
        let cell = &plan.cells[i];
        let key = cell.id.key();
        progress.start_cell(worker, &key);
        let record =
            |status: Status, reason: Option<String>, result: serde_json::Value| CellRecord {
                format: FORMAT,
                experiment: exp.name.clone(),
                config_hash: hash.clone(),
                cell: cell.id.clone(),
                seed: cell.seed,
                status,
                reason,
                result,
                log: None,
                log_sha256: None,
                digest: None,
            };
        let mut rec = if let Some(reason) = failed_prerequisite(prerequisite.as_deref()) {
            record(Status::Failed, Some(reason), serde_json::Value::Null)
        } else {
            let mut metadata = metadata_base.clone();
            for (k, v) in [
                ("cell", key.clone()),
                ("vocabulary", cell.id.vocabulary.clone()),
                ("head", cell.id.head.name().to_owned()),
                ("ground", cell.id.ground.name()),
                ("seed", cell.seed.to_string()),
            ] {
                metadata.insert(k.to_owned(), v);
            }
            let mut ctx = CellContext {
                cell: &cell.id,
                experiment: exp,
                seed: cell.seed,
                models: &models,
                prerequisite: prerequisite.as_deref(),
                progress: WorkerHandle {
                    progress: &progress,
                    worker,
                },
                cancel: &opts.cancel,
                log: LogSlot {
                    level: exp.logging,
                    dir: store.logs_dir(),
                    key: key.clone(),
                    metadata,
                    experiment_json: experiment_json.clone(),
                    why_none: Default::default(),
                    log: Default::default(),
                },
            };
            let result = catch_unwind(AssertUnwindSafe(|| computer.compute(&cell.id, &mut ctx)));
            let log = ctx.log.log.take();
            let why_no_log = ctx.log.why_none.take();
            let mut rec = match result {
                Ok(Ok(out)) => {
                    if let Some(t) = &out.timings {
                        // Timings are informative: failing to write them loses no result.
                        let _ = store.write_timings(&key, t);
                    }
                    let (status, reason, result) = output_parts(out);
                    record(status, reason, result)
                }
                Ok(Err(CellError::Cancelled)) => {
                    if let Some(log) = log {
                        log.abandon();
                    }
                    progress.abandon_cell(worker);
                    return Outcome::Cancelled;
                }
                Ok(Err(CellError::Failed(r))) => {
                    record(Status::Failed, Some(r), serde_json::Value::Null)
                }
                Ok(Err(CellError::Diverged(r))) => {
                    record(Status::Diverged, Some(r), serde_json::Value::Null)
                }
                Err(panic) => {
                    if let Some(log) = log {
                        log.abandon();
                    }
                    let r = record(
                        Status::Failed,
                        Some(panic_reason(panic.as_ref())),
                        serde_json::Value::Null,
                    );
                    return finish(&store, &progress, worker, i, r, cost(i), &problems_io);
                }
            };
            // The log is complete before the record exists: a stored record never points at an
            // unfinished log.
            match log {
                // Its sha256 goes into the record: a resume regenerates a log that differs.
                Some(log) => match log
                    .finish()
                    .map_err(|e| e.to_string())
                    .and_then(|(path, _)| {
                        store::file_sha256(&path).map_err(|e| format!("{}: {e}", path.display()))
                    }) {
                    Ok(sha256) => rec.log_sha256 = Some(sha256),
                    Err(e) => {
                        rec = record(
                            Status::Failed,
                            Some(format!("MCAP log could not be finished: {e}")),
                            serde_json::Value::Null,
                        );
                    }
                },
                None if exp.logging != crate::experiment::LogLevel::None
                    && rec.status == Status::Ok =>
                {
                    rec.log = Some(why_no_log.unwrap_or_else(|| {
                        "no log: the cell produced nothing to log at this logging level".into()
                    }));
                }
                None => {}
            }
            rec
        };
        normalise_reason(&mut rec);
        finish(&store, &progress, worker, i, rec, cost(i), &problems_io)
    };

    // Set when a result cannot be stored: computing more cells would only lose them too.
    let halted = AtomicBool::new(false);
    // Cells whose shared work a worker has prepared ahead (or is preparing): once each.
    let prepared: Mutex<HashSet<String>> = Mutex::new(HashSet::new());
    // A cell waiting for its prerequisite whose shared work nobody has prepared yet.
    let to_prepare = |s: &Sched| -> Option<usize> {
        let done = prepared.lock().unwrap();
        todo.iter().copied().find(|&i| {
            s.records[i].is_none()
                && plan.cells[i]
                    .prerequisite
                    .is_some_and(|p| s.records[p].is_none())
                && shared_work[i].as_ref().is_some_and(|k| !done.contains(k))
        })
    };
    // Per worker thread: its CPU time over the run, for the busy share.
    let busy: Mutex<Vec<Option<f64>>> = Mutex::new(Vec::new());
    let worker_loop = |worker: usize| {
        let cpu0 = thread_cpu_seconds();
        let _record = RecordBusy { busy: &busy, cpu0 };
        loop {
            let mut s = shared.0.lock().unwrap();
            if opts.cancel.load(Ordering::Relaxed) || halted.load(Ordering::Relaxed) {
                return;
            }
            if let Some(i) = s.next(&shared_work) {
                s.running += 1;
                let prerequisite = plan.cells[i]
                    .prerequisite
                    .and_then(|p| s.records[p].clone());
                drop(s);
                let outcome = run_cell(i, worker, prerequisite);
                let mut s = shared.0.lock().unwrap();
                s.running -= 1;
                s.finished(i, &shared_work);
                match outcome {
                    Outcome::Stored(rec) => {
                        s.records[i] = Some(Arc::new(*rec));
                        for &j in &dependents[i] {
                            s.ready.push(Ready(block(j), priority(j), j));
                        }
                    }
                    Outcome::Unstored => halted.store(true, Ordering::Relaxed),
                    Outcome::Cancelled => {}
                }
                drop(s);
                shared.1.notify_all();
                continue;
            }
            if s.running == 0 {
                return;
            }
            // Nothing ready: help a running cell with its parallel pieces, else prepare the
            // shared work of a cell that waits for its prerequisite, else wait a moment
            // (timed, so that new pieces and a Ctrl-C, which cannot notify, are noticed).
            let preparable = to_prepare(&s);
            drop(s);
            if matches!(rayon::yield_now(), Some(rayon::Yield::Executed)) {
                continue;
            }
            if let Some(i) = preparable {
                let fresh = prepared
                    .lock()
                    .unwrap()
                    .insert(shared_work[i].clone().expect("has a key"));
                if fresh {
                    progress.start_cell(worker, &format!("{} (preparing)", plan.cells[i].id));
                    progress.phase(worker, "initial states (knockdown)".into());
                    let _ = catch_unwind(AssertUnwindSafe(|| {
                        computer.prepare(&plan.cells[i].id, exp, &models)
                    }));
                    progress.idle(worker);
                    continue;
                }
            }
            let s = shared.0.lock().unwrap();
            let _ = shared.1.wait_timeout(s, Duration::from_millis(2)).unwrap();
        }
    };

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("cell-worker-{}", i + 1))
        .build()
        .map_err(|e| RunError::Setup(format!("cannot start {jobs} worker threads: {e}")))?;
    let finished = AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            while !finished.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(200));
                progress.tick();
            }
        });
        // One worker loop on every thread of the pool; cells' parallel pieces (knockdown
        // trials, search subtrees, learning seeds) are tasks of the same pool.
        pool.broadcast(|ctx| worker_loop(ctx.index()));
        finished.store(true, Ordering::Relaxed);
    });
    progress.close();

    // This run's cells only (not the prerequisites read from the folder).
    let records: Vec<Option<CellRecord>> = shared
        .0
        .into_inner()
        .unwrap()
        .records
        .into_iter()
        .zip(&in_shard)
        .map(|(r, &mine)| r.filter(|_| mine).map(|r| (*r).clone()))
        .collect();
    // The summaries cover the whole grid: the other shards' cells as stored so far. Under the
    // lock, the last shard to finish writes them with every shard's cells. A full disk must
    // not hide the cells' outcomes: its error is reported with them.
    let summary_error = match store.lock_meta() {
        Ok(_meta) => {
            let all: Vec<Option<CellRecord>> = records
                .iter()
                .zip(&plan.cells)
                .zip(&in_shard)
                .map(|((r, c), &mine)| if mine { r.clone() } else { store.load(&c.id) })
                .collect();
            store
                .write_summary_with(
                    &plan.ids(),
                    &all,
                    &compact,
                    &computer.summaries(&plan.ids(), &all),
                )
                .err()
                .map(|e| e.to_string())
        }
        Err(e) => Some(e.to_string()),
    };
    let unstored = problems_io.into_inner().unwrap();
    let mut problems = Vec::new();
    let line = |i: usize| {
        compact_only[i]
            .then(|| compact.get(&plan.cells[i].id.key()))
            .flatten()
    };
    for (i, r) in records.iter().enumerate() {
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
    let store_failure = unstored.first().map(|(_, reason)| reason.clone());
    problems.extend(
        unstored
            .iter()
            .map(|(i, r)| (*i, Status::Failed, r.clone())),
    );
    problems.sort_by_key(|p| p.0);
    let problems: Vec<Problem> = problems
        .into_iter()
        .map(|(i, status, reason)| Problem {
            cell: plan.cells[i].id.clone(),
            status,
            reason,
            file: if line(i).is_some() {
                compact::vocabulary_file(store.out(), &plan.cells[i].id.vocabulary)
            } else {
                store.cell_path(&plan.cells[i].id)
            },
        })
        .collect();
    let wall_s = started.elapsed().as_secs_f64();
    let simulated_steps = crate::mujoco::steps_simulated() - steps_before;
    let accounting = RunAccounting {
        jobs,
        simulated_steps,
        wall_s,
        raw_steps_per_s,
        efficiency: if raw_steps_per_s > 0.0 && wall_s > 0.0 {
            simulated_steps as f64 / raw_steps_per_s / wall_s
        } else {
            0.0
        },
        busy_share: busy
            .into_inner()
            .unwrap_or_default()
            .into_iter()
            .sum::<Option<f64>>()
            .filter(|_| wall_s > 0.0)
            .map(|cpu| cpu / (jobs as f64 * wall_s)),
    };
    if simulated_steps > 0 {
        // Shards sharing a folder each keep their own.
        let mut name = "run".to_owned();
        if let Some(stage) = opts.stage {
            name += &format!("_stage_{stage}");
        }
        if !opts.shard.is_whole() {
            name += &format!("_shard_{}", opts.shard.to_string().replace('/', "_of_"));
        }
        let mut timings = serde_json::to_value(accounting).expect("plain");
        if let Some(sharing) = computer.sharing() {
            timings["sharing"] = sharing;
        }
        let _ = store.write_timings(&name, &timings);
    }
    let done = records.iter().filter(|r| r.is_some()).count() + from_compact;
    // Cells of this shard never finished (interrupted, or not started after a store failure);
    // a cell whose result could not be stored counts as failed, not here.
    let missing = selected.len() - done - unstored.len();
    Ok(RunReport {
        out: opts.out.clone(),
        config_hash: hash,
        shard: opts.shard,
        stage: opts.stage,
        total: selected.len(),
        reused,
        from_compact,
        computed: done - reused,
        ok: records
            .iter()
            .filter(|r| r.as_ref().is_some_and(|r| r.status == Status::Ok))
            .count()
            + (0..n)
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

/// The stored record of `cell` if it counts as done: digest intact, and the log it names there
/// as written. A record that was edited or damaged, or whose log went missing or changed, is
/// recomputed, and a line on stderr says so (so the log comes back too: results are
/// deterministic). Format-1 records do not count ([`warn_without_digest`] says what to do).
fn kept_record(
    store: &Store,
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
fn warn_without_digest(store: &Store, old: &[CellId]) {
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

/// The reason of a cell whose prerequisite failed: it is not computed, and fails with this.
fn failed_prerequisite(prerequisite: Option<&CellRecord>) -> Option<String> {
    prerequisite
        .filter(|p| p.status == Status::Failed)
        .map(|p| {
            format!(
                "prerequisite {} failed: {}",
                p.cell,
                p.reason.as_deref().unwrap_or("no reason given")
            )
        })
}

/// A computed cell's status, reason and result as its record holds them.
fn output_parts(out: CellOutput) -> (Status, Option<String>, serde_json::Value) {
    match out.status {
        CellStatus::Ok => (Status::Ok, None, out.result),
        CellStatus::Failed { reason } => (Status::Failed, Some(reason), out.result),
        CellStatus::Diverged { reason } => (Status::Diverged, Some(reason), out.result),
    }
}

/// The reason a record gives for a cell whose computation panicked.
fn panic_reason(panic: &(dyn std::any::Any + Send)) -> String {
    let msg = panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into());
    format!("panicked: {msg}")
}

/// A record never has an empty reason.
fn normalise_reason(rec: &mut CellRecord) {
    if rec.reason.as_deref() == Some("") {
        rec.reason = Some("no reason given".into());
    }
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
    let mut rec = CellRecord {
        format: FORMAT,
        experiment: exp.name.clone(),
        config_hash: hash.to_owned(),
        cell: cell.clone(),
        seed: cell_seed(exp.seed, cell),
        status,
        reason,
        result,
        log: None,
        log_sha256: None,
        digest: None,
    };
    normalise_reason(&mut rec);
    Store::as_stored(&rec)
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
    store: &Store,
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

fn finish(
    store: &Store,
    progress: &Progress,
    worker: usize,
    i: usize,
    rec: CellRecord,
    cost: f64,
    unstored: &Mutex<Vec<(usize, String)>>,
) -> Outcome {
    match store.write_cell(&rec) {
        Ok(stored) => {
            progress.finish_cell(
                worker,
                &rec.cell.key(),
                rec.status.name(),
                rec.reason.as_deref(),
                cost,
            );
            Outcome::Stored(Box::new(stored))
        }
        Err(e) => {
            let reason = format!("result could not be stored: {e}");
            progress.finish_cell(worker, &rec.cell.key(), "failed", Some(&reason), cost);
            unstored.lock().unwrap().push((i, reason.clone()));
            Outcome::Unstored
        }
    }
}

/// What `runner check` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    pub cells: usize,
    pub models: usize,
    pub config_hash: String,
    pub simulations: u64,
    pub sim_seconds: f64,
    /// Simulated seconds per wall-clock second on one thread, measured here.
    pub speed: f64,
    /// Estimated wall time with `jobs` workers, s (0 if the computer gives no estimate).
    pub wall_seconds: f64,
    pub jobs: usize,
    /// Cells already complete in `out` for this configuration.
    pub done: usize,
    /// The cells counted (the shard's, or the whole grid), in grid order.
    pub selected: Vec<CellId>,
    /// mj_step calls the cells are expected to simulate, per phase (the computer's step
    /// model), and in all.
    pub phases: BTreeMap<&'static str, u64>,
    pub steps: u64,
    /// mj_step calls per second of `jobs` threads each running a knockdown trial, measured
    /// here: the rate the wall estimate divides by.
    pub steps_per_s: f64,
    /// For each core count asked for (`--cores`): a cluster of that many one-core shards, its
    /// steps per stage and in whole groups ([`ClusterEstimate`]), and the estimated wall time
    /// of the two-stage run, s (the costliest shard of stage 1, then of stage 2, at the rate
    /// of one of the `jobs` measured threads: `steps_per_s / jobs`).
    pub cluster: Vec<(ClusterEstimate, f64)>,
    /// The one-core rate `cluster` divides by (0 without `--cores` or a step model).
    pub core_steps_per_s: f64,
}

/// Simulated seconds the speed measurement runs at most.
const SPEED_PROBE_S: f64 = 1.0;
/// mj_step calls any speed or rate measurement makes at most per thread (under half a second
/// here, a little over the 0.4 s a trial measurement takes at the defaults): whatever the
/// timestep and control period, a measurement ends.
const PROBE_STEPS: u64 = 50_000;
/// Bare mj_step calls per thread of the rate probes that need no robot: where one control
/// tick is more than [`PROBE_STEPS`], and the single-run commands' guard.
const RAW_PROBE_STEPS: usize = 20_000;

/// Simulated seconds per wall-clock second on one thread, measured on the grid's first model
/// (the gait's spawn pose settling, at most [`SPEED_PROBE_S`] and [`PROBE_STEPS`]).
fn measure_speed(exp: &Experiment, models: &ModelCache) -> Result<f64, RunError> {
    let setup = |e: &dyn std::fmt::Display| RunError::Setup(e.to_string());
    let model = models
        .get(exp.grid.heads[0], exp.grid.grounds[0])
        .map_err(|e| setup(&e))?;
    let mut robot = Robot::new(model.clone(), exp.servo).map_err(|e| setup(&e))?;
    robot.limit_steps(PROBE_STEPS);
    let t0 = Instant::now();
    match robot.advance(SPEED_PROBE_S) {
        Ok(()) | Err(crate::mujoco::Error::StepLimit { .. }) => {}
        Err(e) => return Err(setup(&e)),
    }
    if robot.steps() == 0 {
        // One control tick is more than the probe may simulate: a bare loop instead.
        let rate = raw_step_rate(&model, 1, RAW_PROBE_STEPS).map_err(|e| setup(&e))?;
        return Ok(rate * model.model.timestep());
    }
    Ok(robot.time() / t0.elapsed().as_secs_f64().max(1e-9))
}

/// mj_step calls per second a thread makes on MiniDog6M at the slowest (a tenth of the
/// slowest rate measured here, on a loaded machine): a run whose busiest worker has fewer than
/// [`LONG_RUN_S`] times this to simulate (1.7 G; the full grid has 45 M) cannot be long, so
/// the guard measures nothing and costs nothing for ordinary runs.
const SLOWEST_STEPS_PER_S: f64 = 1e4;

/// The long-run guard: refuses a run estimated above [`LONG_RUN_S`] before anything is
/// written. The estimate is the computer's step model (every phase, with the experiment's
/// settings) for the busiest worker, at a rate measured here with a bounded probe; a computer
/// without a step model is estimated by simulated time instead.
fn guard_long_run(
    exp: &Experiment,
    models: &ModelCache,
    cells: &[&PlannedCell],
    jobs: usize,
) -> Result<(), RunError> {
    let total: f64 = cells.iter().map(|c| c.estimate.steps() as f64).sum();
    let longest = cells
        .iter()
        .map(|c| c.estimate.steps() as f64)
        .fold(0.0, f64::max);
    let worker_steps = (total / jobs.max(1) as f64).max(longest);
    let (wall_seconds, detail) = if total > 0.0 {
        if worker_steps / SLOWEST_STEPS_PER_S <= LONG_RUN_S {
            return Ok(());
        }
        let rate = trial_step_rate(exp, models, jobs)? / jobs.max(1) as f64;
        (
            worker_steps / rate,
            format!(
                "{} mj_step calls in {} cells, at {rate:.0} steps/s per thread measured here",
                count_text(total),
                cells.len()
            ),
        )
    } else {
        // At real time or faster, the estimate stays below the limit: no need to measure.
        if lower_bound_s(cells, jobs) <= LONG_RUN_S {
            return Ok(());
        }
        let speed = measure_speed(exp, models)?;
        let sim_seconds: f64 = cells.iter().map(|c| c.estimate.sim_seconds).sum();
        (
            lower_bound_s(cells, jobs) / speed,
            format!(
                "{sim_seconds:.0} s simulated in {} cells, at {speed:.0}x real time per thread \
                 here",
                cells.len()
            ),
        )
    };
    if wall_seconds <= LONG_RUN_S {
        return Ok(());
    }
    let mut phases: BTreeMap<&'static str, f64> = BTreeMap::new();
    for c in cells {
        for (phase, n) in c.estimate.phases {
            *phases.entry(phase).or_default() += n as f64;
        }
    }
    Err(RunError::TooLong {
        file: exp.file.clone(),
        wall_seconds,
        jobs,
        detail,
        advice: long_run_advice(exp, models, &phases),
    })
}

/// The long-run guard of a single-run command (`runner knockdown`, `gait`, `search`,
/// `learn`): `steps` mj_step calls (the step model's) on `threads` threads of `model`, refused
/// above [`LONG_RUN_S`] with the estimate and `advice` (what to lower). The rate is a bare
/// loop's, measured with a bounded probe only where [`SLOWEST_STEPS_PER_S`] would not do.
pub fn guard_command(
    command: &str,
    steps: f64,
    threads: usize,
    model: &Arc<crate::robot::RobotModel>,
    advice: &str,
) -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = threads.clamp(1, cores);
    if steps / (SLOWEST_STEPS_PER_S * threads as f64) <= LONG_RUN_S {
        return Ok(());
    }
    let rate =
        raw_step_rate(model, 1, RAW_PROBE_STEPS).map_err(|e| e.to_string())? * threads as f64;
    let on = if threads == 1 { "thread" } else { "threads" };
    let wall_seconds = steps / rate;
    if wall_seconds <= LONG_RUN_S {
        return Ok(());
    }
    let (how_long, steps) = if wall_seconds.is_finite() {
        (
            format!("take about {}", human_duration(wall_seconds)),
            count_text(steps),
        )
    } else {
        ("never end".to_owned(), "endless".to_owned())
    };
    Err(format!(
        "runner {command}: this would {how_long} ({steps} mj_step calls, at {rate:.0} steps/s \
         on {threads} {on} measured here); that is more than the {} a run may take unasked. \
         {advice}, or start it anyway with --allow-long-run",
        human_duration(LONG_RUN_S)
    ))
}

/// A count for messages: `123456`, `2.1e9`.
fn count_text(n: f64) -> String {
    if n < 1e6 {
        format!("{n:.0}")
    } else {
        format!("{n:.1e}")
    }
}

/// A setting's value for messages, as one would write it in the file: `0.75`, `1e6`, `1e-12`.
pub fn value_text(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Which settings make a run long, in the experiment file's words: first the clock (a tiny
/// timestep or a long control tick multiplies every phase), then the costliest part's own
/// settings (`phases`: estimated steps per phase).
fn long_run_advice(
    exp: &Experiment,
    models: &ModelCache,
    phases: &BTreeMap<&'static str, f64>,
) -> String {
    let mut said = Vec::new();
    let reference = crate::robot::servo::ServoParams::default().control_period_s;
    let period = exp.servo.control_period_s;
    let mut clock_said = false;
    for &head in &exp.grid.heads {
        let Ok(model) = models.get(head, exp.grid.grounds[0]) else {
            continue;
        };
        let dt = model.model.timestep();
        let steps_per_tick = (period / dt).round().max(1.0);
        if dt < 2e-4 && !clock_said {
            let setting = if exp.physics.overrides(head).timestep.is_some() {
                "raise physics.timestep"
            } else {
                "raise <option timestep> in the mjcf"
            };
            said.push(format!(
                "the timestep {} s makes {} steps per simulated second (MiniDog6M's 0.002 s: \
                 500): {setting}",
                value_text(dt),
                value_text((1.0 / dt).round())
            ));
            clock_said = true;
        }
        if steps_per_tick * dt > 1.0 && !clock_said {
            said.push(format!(
                "servo.control_period_s (now {} s) makes each control tick {} mj_step calls, \
                 and every hold, push and settle lasts whole ticks: lower it (the servos run at \
                 {reference} s)",
                value_text(period),
                value_text(steps_per_tick)
            ));
            clock_said = true;
        }
    }
    let sum = |names: &[&str]| -> f64 { names.iter().filter_map(|n| phases.get(n)).sum() };
    let total: f64 = phases.values().sum();
    let knockdown = sum(&["knockdown", "run_up"]);
    let search = sum(&["search", "half_dt", "slope_replays", "logging"]);
    let learning = sum(&["learning", "evaluation"]);
    let share = |part: f64| 100.0 * part / total.max(1.0);
    let k = &exp.knockdown;
    let part = if learning >= knockdown && learning >= search {
        format!(
            "most of it ({:.0}%) is learning: lower learning.episodes (now {}) or learning.seeds \
             (now {})",
            share(learning),
            value_text(exp.learning.episodes as f64),
            exp.learning.seeds
        )
    } else if knockdown >= search {
        format!(
            "most of it ({:.0}%) is knockdown trials: lower knockdown.run_before_push_s (now \
             [{}, {}]), knockdown.max_pushes (now {}), knockdown.max_run_after_push_s (now {}) or \
             knockdown.max_settle_s (now {})",
            share(knockdown),
            value_text(k.run_before_push_s[0]),
            value_text(k.run_before_push_s[1]),
            k.max_pushes,
            value_text(k.max_run_after_push_s),
            value_text(k.max_settle_s)
        )
    } else {
        format!(
            "most of it ({:.0}%) is the search and its replays: lower search.depth (now {}) or \
             search.hold_s (now {}), or use smaller vocabularies",
            share(search),
            exp.search.depth,
            value_text(exp.search.hold_s)
        )
    };
    said.push(part);
    let mut text = said.join("; ");
    text.push_str(", or shrink the grid");
    // A message starts with a capital, as the runner's others do after the file name.
    text[..1].make_ascii_uppercase();
    text
}

/// Adds a worker thread's CPU time since `cpu0` to `busy` when the worker loop returns.
struct RecordBusy<'a> {
    busy: &'a Mutex<Vec<Option<f64>>>,
    cpu0: Option<f64>,
}

impl Drop for RecordBusy<'_> {
    fn drop(&mut self) {
        let used = self.cpu0.zip(thread_cpu_seconds()).map(|(a, b)| b - a);
        if let Ok(mut busy) = self.busy.lock() {
            busy.push(used);
        }
    }
}

/// Steps per second of `threads` bare mj_step loops running at once, `steps` each, on `model`
/// (the gait's spawn pose: a reference speed, not the speed of any phase).
pub fn raw_step_rate(
    model: &Arc<crate::robot::RobotModel>,
    threads: usize,
    steps: usize,
) -> crate::mujoco::Result<f64> {
    let mut datas = (0..threads)
        .map(|_| crate::mujoco::Data::new(model.model.clone()))
        .collect::<crate::mujoco::Result<Vec<_>>>()?;
    let start = Instant::now();
    std::thread::scope(|s| {
        let handles: Vec<_> = datas
            .iter_mut()
            .map(|d| s.spawn(move || d.step_raw_loop(steps)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("raw loop thread"))
            .collect::<crate::mujoco::Result<Vec<()>>>()
    })?;
    Ok((threads * steps) as f64 / start.elapsed().as_secs_f64())
}

/// Bare mj_step loop steps per thread and round in the start-up calibration (two rounds,
/// about 0.5 s in all): shorter rounds scattered by ±25% from run to run.
const CALIBRATION_STEPS: usize = 25_000;

/// The run's reference speed: `jobs` bare loops at once on the grid's first model, the faster
/// of two rounds.
fn calibrate(exp: &Experiment, models: &ModelCache, jobs: usize) -> Result<f64, RunError> {
    let setup = |e: &dyn std::fmt::Display| RunError::Setup(e.to_string());
    let model = models
        .get(exp.grid.heads[0], exp.grid.grounds[0])
        .map_err(|e| setup(&e))?;
    let round = || raw_step_rate(&model, jobs, CALIBRATION_STEPS).map_err(|e| setup(&e));
    Ok(round()?.max(round()?))
}

/// Simulated seconds of the longest worker with `jobs` workers, at best: cells cannot be split,
/// so the costliest cell bounds the time from below.
fn lower_bound_s(cells: &[&PlannedCell], jobs: usize) -> f64 {
    let longest = cells
        .iter()
        .map(|c| c.estimate.sim_seconds)
        .fold(0.0, f64::max);
    let total: f64 = cells.iter().map(|c| c.estimate.sim_seconds).sum();
    (total / jobs.max(1) as f64).max(longest)
}

/// Validates everything a run needs without running cells: the plan, every model, and the
/// simulation speed (measured on one model) for the time estimate.
pub fn check(
    exp: &Experiment,
    computer: &dyn CellComputer,
    jobs: usize,
    out: &Path,
    shard: Shard,
    stage: Option<Stage>,
    cores: &[usize],
) -> Result<CheckReport, RunError> {
    crate::mujoco::init().map_err(|e| RunError::Setup(e.to_string()))?;
    let models = ModelCache::for_experiment(exp);
    let hash = config_hash(exp, &models, computer);
    let plan = plan(exp, computer)?;
    validate_models(exp)?;
    let mut count = 0;
    for &h in &exp.grid.heads {
        for &g in &exp.grid.grounds {
            models
                .get(h, g)
                .map_err(|e| RunError::Setup(format!("model of head {h}, ground {g}: {e}")))?;
            count += 1;
        }
    }
    let speed = measure_speed(exp, &models)?;
    let plan_error = |message| RunError::Plan {
        file: exp.file.clone(),
        message,
    };
    let cells: Vec<&PlannedCell> = shard::select_stage(&plan, shard, stage)
        .map_err(plan_error)?
        .into_iter()
        .map(|i| &plan.cells[i])
        .collect();
    let jobs = jobs.clamp(1, 512).min(cells.len().max(1));
    let mut phases: BTreeMap<&'static str, u64> = BTreeMap::new();
    for c in &cells {
        for (phase, n) in c.estimate.phases {
            if !phase.is_empty() {
                let sum = phases.entry(phase).or_default();
                *sum = sum.saturating_add(n);
            }
        }
    }
    let steps: u64 = phases.values().fold(0, |a, &b| a.saturating_add(b));
    let (steps_per_s, wall_seconds) = if steps > 0 {
        let rate = trial_step_rate(exp, &models, jobs)?;
        (rate, steps as f64 / rate)
    } else {
        (0.0, lower_bound_s(&cells, jobs) / speed)
    };
    if !cores.is_empty() {
        shard::check_two_stages(&plan).map_err(plan_error)?;
    }
    let has_steps = plan.cells.iter().any(|c| c.estimate.steps() > 0);
    let per_core = if cores.is_empty() || !has_steps {
        0.0
    } else if steps > 0 {
        steps_per_s / jobs as f64
    } else {
        trial_step_rate(exp, &models, 1)?
    };
    let cluster = cores
        .iter()
        .map(|&n| {
            let e = ClusterEstimate::new(&plan, n);
            let wall = if has_steps {
                e.two_stage_steps() as f64 / per_core
            } else {
                e.stage_sim_seconds.iter().sum::<f64>() / speed
            };
            (e, wall)
        })
        .collect();
    let sim_seconds: f64 = cells.iter().map(|c| c.estimate.sim_seconds).sum();
    let selected: Vec<CellId> = cells.iter().map(|c| c.id.clone()).collect();
    let done = Store::count_complete(out, &hash, &selected)?;
    Ok(CheckReport {
        cells: plan.cells.len(),
        models: count,
        config_hash: hash,
        simulations: cells.iter().map(|c| c.estimate.simulations).sum(),
        sim_seconds,
        speed,
        wall_seconds,
        jobs,
        done,
        selected,
        phases,
        steps,
        steps_per_s,
        cluster,
        core_steps_per_s: per_core,
    })
}

/// Wall seconds each thread of [`trial_step_rate`] keeps simulating trials.
const TRIAL_CALIBRATION_S: f64 = 0.4;

/// Steps per second of `jobs` threads at once, each running knockdown trials of the grid's
/// first model from the start (settle, gait, push, fall, rest: the states the cells simulate)
/// for [`TRIAL_CALIBRATION_S`], each thread at most [`PROBE_STEPS`] in all, so that it ends
/// whatever the settings make a trial; where one control tick is already more, a bare loop.
fn trial_step_rate(exp: &Experiment, models: &ModelCache, jobs: usize) -> Result<f64, RunError> {
    let setup = |e: &dyn std::fmt::Display| RunError::Setup(e.to_string());
    let model = models
        .get(exp.grid.heads[0], exp.grid.grounds[0])
        .map_err(|e| setup(&e))?;
    let start = Instant::now();
    let thread = |first: u64| -> crate::mujoco::Result<u64> {
        let mut steps = 0;
        let mut trial = first;
        while start.elapsed().as_secs_f64() < TRIAL_CALIBRATION_S {
            let mut robot = Robot::new(model.clone(), exp.servo)?;
            robot.limit_steps(PROBE_STEPS - steps);
            let seed = crate::robot::knockdown::trial_seed(exp.seed, trial);
            match crate::robot::knockdown::knock_down(&mut robot, &exp.gait, &exp.knockdown, seed) {
                Ok(_) | Err(crate::mujoco::Error::Diverged { .. }) => steps += robot.steps(),
                Err(crate::mujoco::Error::StepLimit { .. }) => return Ok(steps + robot.steps()),
                Err(e) => return Err(e),
            }
            trial += jobs as u64;
        }
        Ok(steps)
    };
    let steps = std::thread::scope(|s| {
        let handles: Vec<_> = (0..jobs as u64)
            .map(|i| {
                let thread = &thread;
                s.spawn(move || thread(i))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("calibration thread"))
            .collect::<crate::mujoco::Result<Vec<u64>>>()
    })
    .map_err(|e| setup(&e))?;
    if steps.iter().all(|&n| n == 0) {
        return raw_step_rate(&model, jobs, RAW_PROBE_STEPS).map_err(|e| setup(&e));
    }
    Ok(steps.iter().sum::<u64>() as f64 / start.elapsed().as_secs_f64().max(1e-9))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn sched(ready: &[(f64, usize)]) -> Sched {
        Sched {
            ready: ready.iter().map(|&(p, i)| Ready(0, p, i)).collect(),
            records: Vec::new(),
            running: 0,
            warming: HashMap::new(),
            warm: HashSet::new(),
        }
    }

    /// Cells 0 and 1 share work (key "a"), cell 2 has its own, cell 3 none; priorities 4 > 3 >
    /// 2 > 1 in index order.
    #[test]
    fn ready_cells_that_would_wait_for_shared_work_go_last() {
        let keys = [
            Some("a".to_owned()),
            Some("a".into()),
            Some("b".into()),
            None,
        ];
        let mut s = sched(&[(4.0, 0), (3.0, 1), (2.0, 2), (1.0, 3)]);
        // The costliest first; its key is now being prepared.
        assert_eq!(s.next(&keys), Some(0));
        // Cell 1 would wait for cell 0's shared work: cells 2 and 3 go first.
        assert_eq!(s.next(&keys), Some(2));
        assert_eq!(s.next(&keys), Some(3));
        // Nothing else is ready: cell 1 after all (it waits rather than nobody working).
        assert_eq!(s.next(&keys), Some(1));
        assert_eq!(s.next(&keys), None);

        // Once a cell of the key has finished, its work is done: back to priority order.
        let mut s = sched(&[(4.0, 0), (3.0, 1), (2.0, 2)]);
        assert_eq!(s.next(&keys), Some(0));
        s.finished(0, &keys);
        assert_eq!(s.next(&keys), Some(1));
        assert_eq!(s.next(&keys), Some(2));
    }
}
