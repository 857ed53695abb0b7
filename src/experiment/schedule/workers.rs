//! The worker pool: one worker loop on each thread of a rayon pool, pulling the costliest ready
//! cell from a shared queue, computing it through the [`CellComputer`](crate::experiment::CellComputer), storing its record and
//! releasing the cells that wait for it. A worker with no cell to start runs the pool's tasks
//! (a cell's parallel pieces), else prepares a waiting cell's shared work, else waits 2 ms.

use std::cmp::Ordering as CmpOrdering;
use std::collections::{BTreeMap, BinaryHeap, HashMap, HashSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use super::resume::Resumed;
use super::{Run, RunAccounting, RunError, Selection, calibrate};
use crate::experiment::computer::{CellContext, CellError, CellOutput, LogSlot};
use crate::experiment::log::CellLog;
use crate::experiment::progress::{Progress, WorkerHandle};
use crate::experiment::results::{self as store, CellRecord, ResultsFolder, Status};

/// What the workers leave.
pub(super) struct Computed {
    /// By plan index: this run's cells' records (not the prerequisites read from the folder).
    pub(super) records: Vec<Option<CellRecord>>,
    /// Results that could not be stored, by plan index, with why.
    pub(super) unstored: Vec<(usize, String)>,
    pub(super) clock: Clock,
}

/// What the run's accounting needs of the compute phase.
pub(super) struct Clock {
    jobs: usize,
    raw_steps_per_s: f64,
    /// After the calibration.
    started: Instant,
    steps_before: u64,
    /// The worker threads' CPU time in all, where /proc has it.
    busy_cpu_s: Option<f64>,
}

impl Clock {
    /// The run's accounting, up to now.
    pub(super) fn accounting(&self) -> RunAccounting {
        let wall_s = self.started.elapsed().as_secs_f64();
        let simulated_steps = crate::mujoco::steps_simulated() - self.steps_before;
        let (jobs, raw_steps_per_s) = (self.jobs, self.raw_steps_per_s);
        RunAccounting {
            jobs,
            simulated_steps,
            wall_s,
            raw_steps_per_s,
            efficiency: if raw_steps_per_s > 0.0 && wall_s > 0.0 {
                simulated_steps as f64 / raw_steps_per_s / wall_s
            } else {
                0.0
            },
            busy_share: self
                .busy_cpu_s
                .filter(|_| wall_s > 0.0)
                .map(|cpu| cpu / (jobs as f64 * wall_s)),
        }
    }
}

/// Computes `resumed.todo` on a pool of `jobs` workers (after the start-up calibration) and
/// returns the run's records; takes `resumed.records`.
pub(super) fn compute(
    run: &Run<'_>,
    selection: &Selection,
    resumed: &mut Resumed,
    experiment_json: Vec<u8>,
) -> Result<Computed, RunError> {
    let (plan, opts) = (run.plan, run.opts);
    let n = plan.cells.len();
    let todo = &resumed.todo;
    let order = queue_order(run);
    let mut dependents = vec![Vec::new(); n];
    let mut ready = BinaryHeap::new();
    for &i in todo {
        match plan.cells[i].prerequisite {
            Some(p) if resumed.records[p].is_none() => dependents[p].push(i),
            _ => ready.push(Ready(order[i].0, order[i].1, i)),
        }
    }
    let jobs = opts.jobs.clamp(1, 512).min(todo.len().max(1));
    let raw_steps_per_s = if todo.is_empty() {
        0.0
    } else {
        calibrate(run.exp, run.models, jobs)?
    };
    // The run's wall time and steps start after the calibration.
    let started = Instant::now();
    let steps_before = crate::mujoco::steps_simulated();
    let todo_cost: f64 = todo.iter().map(|&i| cost(run, i)).sum();
    let workers = Workers {
        run,
        todo,
        dependents,
        order,
        shared_work: plan
            .cells
            .iter()
            .map(|c| run.computer.shared_work(&c.id))
            .collect(),
        metadata: log_metadata(run),
        experiment_json: Arc::new(experiment_json),
        progress: Progress::new(
            opts.quiet,
            jobs,
            selection.cells.len(),
            resumed.reused,
            todo_cost,
        ),
        sched: Mutex::new(Sched {
            ready,
            records: std::mem::take(&mut resumed.records),
            running: 0,
            warming: HashMap::new(),
            warm: HashSet::new(),
        }),
        wake: Condvar::new(),
        unstored: Mutex::new(Vec::new()),
        halted: AtomicBool::new(false),
        prepared: Mutex::new(HashSet::new()),
        busy: Mutex::new(Vec::new()),
    };
    workers.run_pool(jobs)?;
    let busy_cpu_s = workers
        .busy
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .sum::<Option<f64>>();
    let records = workers
        .sched
        .into_inner()
        .unwrap()
        .records
        .into_iter()
        .zip(&selection.mine)
        .map(|(r, &mine)| r.filter(|_| mine).map(|r| (*r).clone()))
        .collect();
    Ok(Computed {
        records,
        unstored: workers.unstored.into_inner().unwrap(),
        clock: Clock {
            jobs,
            raw_steps_per_s,
            started,
            steps_before,
            busy_cpu_s,
        },
    })
}

/// A cell's expected cost for the progress bar.
fn cost(run: &Run<'_>, i: usize) -> f64 {
    run.plan.cells[i].estimate.sim_seconds.max(1e-9)
}

/// By plan index: the ready queue's keys, (block, priority) — the block of its vocabulary with
/// [`super::RunOptions::blocks`] (else 0), and the plan's priority or, with the test hook
/// `shuffle`, a seeded draw.
fn queue_order(run: &Run<'_>) -> Vec<(usize, f64)> {
    let (plan, opts) = (run.plan, run.opts);
    let vocabulary_index: HashMap<&str, usize> = run
        .exp
        .grid
        .vocabularies
        .iter()
        .enumerate()
        .map(|(k, v)| (v.as_str(), k))
        .collect();
    (0..plan.cells.len())
        .map(|i| {
            let block = opts.blocks.map_or(0, |size| {
                vocabulary_index[plan.cells[i].id.vocabulary.as_str()] / size.max(1)
            });
            let priority = match opts.shuffle {
                Some(seed) => crate::robot::knockdown::trial_seed(seed, i as u64) as f64,
                None => plan.cells[i].priority,
            };
            (block, priority)
        })
        .collect()
}

/// The metadata every cell's log carries.
fn log_metadata(run: &Run<'_>) -> BTreeMap<String, String> {
    let exp = run.exp;
    [
        ("experiment", exp.name.clone()),
        ("config_hash", run.hash.to_owned()),
        ("config", exp.canonical_json()),
        ("logging", exp.logging.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect()
}

/// The pool's shared state and the run's inputs, borrowed by every worker.
struct Workers<'a> {
    run: &'a Run<'a>,
    todo: &'a [usize],
    /// By plan index: the cells waiting for this one's record.
    dependents: Vec<Vec<usize>>,
    /// By plan index: [`queue_order`].
    order: Vec<(usize, f64)>,
    /// By plan index: [`CellComputer::shared_work`](crate::experiment::CellComputer::shared_work).
    shared_work: Vec<Option<String>>,
    metadata: BTreeMap<String, String>,
    experiment_json: Arc<Vec<u8>>,
    progress: Progress,
    sched: Mutex<Sched>,
    /// Notified when a cell finishes.
    wake: Condvar,
    unstored: Mutex<Vec<(usize, String)>>,
    /// Set when a result cannot be stored: computing more cells would only lose them too.
    halted: AtomicBool,
    /// Shared-work keys a worker has prepared ahead (or is preparing): once each.
    prepared: Mutex<HashSet<String>>,
    /// Per worker thread: its CPU time over the run, for the busy share.
    busy: Mutex<Vec<Option<f64>>>,
}

/// What computing one cell came to, before its record is stored.
enum Computation {
    Record(CellRecord),
    /// Stored as it is (a panic's failed record).
    Panicked(CellRecord),
    Cancelled,
}

impl Workers<'_> {
    /// One worker loop on every thread of a pool of `jobs`, and a progress ticker beside them.
    fn run_pool(&self, jobs: usize) -> Result<(), RunError> {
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
                    self.progress.tick();
                }
            });
            // One worker loop on every thread of the pool; cells' parallel pieces (knockdown
            // trials, search subtrees, learning seeds) are tasks of the same pool.
            pool.broadcast(|ctx| self.worker_loop(ctx.index()));
            finished.store(true, Ordering::Relaxed);
        });
        self.progress.close();
        Ok(())
    }

    /// Takes ready cells until none is left, none runs, or the run is cancelled or halted.
    fn worker_loop(&self, worker: usize) {
        let cpu0 = thread_cpu_seconds();
        let _record = RecordBusy {
            busy: &self.busy,
            cpu0,
        };
        let plan = self.run.plan;
        loop {
            let mut s = self.sched.lock().unwrap();
            if self.run.opts.cancel.load(Ordering::Relaxed) || self.halted.load(Ordering::Relaxed) {
                return;
            }
            if let Some(i) = s.next(&self.shared_work) {
                s.running += 1;
                let prerequisite = plan.cells[i]
                    .prerequisite
                    .and_then(|p| s.records[p].clone());
                drop(s);
                let outcome = self.run_cell(i, worker, prerequisite);
                self.cell_done(i, outcome);
                continue;
            }
            if s.running == 0 {
                return;
            }
            // Nothing ready: help a running cell with its parallel pieces, else prepare the
            // shared work of a cell that waits for its prerequisite, else wait a moment
            // (timed, so that new pieces and a Ctrl-C, which cannot notify, are noticed).
            let preparable = self.to_prepare(&s);
            drop(s);
            if matches!(rayon::yield_now(), Some(rayon::Yield::Executed)) {
                continue;
            }
            if let Some(i) = preparable
                && self.prepare(i, worker)
            {
                continue;
            }
            let s = self.sched.lock().unwrap();
            let _ = self.wake.wait_timeout(s, Duration::from_millis(2)).unwrap();
        }
    }

    /// Records cell `i`'s outcome in the queue and releases the cells waiting for it.
    fn cell_done(&self, i: usize, outcome: Outcome) {
        let mut s = self.sched.lock().unwrap();
        s.running -= 1;
        s.finished(i, &self.shared_work);
        match outcome {
            Outcome::Stored(rec) => {
                s.records[i] = Some(Arc::new(*rec));
                for &j in &self.dependents[i] {
                    s.ready.push(Ready(self.order[j].0, self.order[j].1, j));
                }
            }
            Outcome::Unstored => self.halted.store(true, Ordering::Relaxed),
            Outcome::Cancelled => {}
        }
        drop(s);
        self.wake.notify_all();
    }

    /// A cell waiting for its prerequisite whose shared work nobody has prepared yet.
    fn to_prepare(&self, s: &Sched) -> Option<usize> {
        let done = self.prepared.lock().unwrap();
        self.todo.iter().copied().find(|&i| {
            s.records[i].is_none()
                && self.run.plan.cells[i]
                    .prerequisite
                    .is_some_and(|p| s.records[p].is_none())
                && self.shared_work[i]
                    .as_ref()
                    .is_some_and(|k| !done.contains(k))
        })
    }

    /// Prepares cell `i`'s shared work unless another worker did; whether this one did.
    fn prepare(&self, i: usize, worker: usize) -> bool {
        let fresh = self
            .prepared
            .lock()
            .unwrap()
            .insert(self.shared_work[i].clone().expect("has a key"));
        if !fresh {
            return false;
        }
        let run = self.run;
        let id = &run.plan.cells[i].id;
        self.progress
            .start_cell(worker, &format!("{id} (preparing)"));
        self.progress
            .phase(worker, "initial states (knockdown)".into());
        let _ = catch_unwind(AssertUnwindSafe(|| {
            run.computer.prepare(id, run.exp, run.models)
        }));
        self.progress.idle(worker);
        true
    }

    /// Computes and stores cell `i` (a failed prerequisite fails it uncomputed).
    fn run_cell(&self, i: usize, worker: usize, prerequisite: Option<Arc<CellRecord>>) -> Outcome {
        let key = self.run.plan.cells[i].id.key();
        self.progress.start_cell(worker, &key);
        let mut rec = match failed_prerequisite(prerequisite.as_deref()) {
            Some(reason) => self.record(i, Status::Failed, Some(reason), serde_json::Value::Null),
            None => match self.computed(i, worker, prerequisite.as_deref()) {
                Computation::Record(rec) => rec,
                Computation::Panicked(rec) => return self.store(worker, i, rec),
                Computation::Cancelled => {
                    self.progress.abandon_cell(worker);
                    return Outcome::Cancelled;
                }
            },
        };
        normalise_reason(&mut rec);
        self.store(worker, i, rec)
    }

    /// The record of cell `i` with these parts (no log yet).
    fn record(
        &self,
        i: usize,
        status: Status,
        reason: Option<String>,
        result: serde_json::Value,
    ) -> CellRecord {
        let (run, cell) = (self.run, &self.run.plan.cells[i]);
        CellRecord::unsealed(
            &run.exp.name,
            run.hash,
            &cell.id,
            cell.seed,
            status,
            reason,
            result,
        )
    }

    /// What a running cell may use.
    fn context<'s>(
        &'s self,
        i: usize,
        worker: usize,
        prerequisite: Option<&'s CellRecord>,
    ) -> CellContext<'s> {
        let (run, cell) = (self.run, &self.run.plan.cells[i]);
        let key = cell.id.key();
        let mut metadata = self.metadata.clone();
        for (k, v) in [
            ("cell", key.clone()),
            ("vocabulary", cell.id.vocabulary.clone()),
            ("head", cell.id.head.name().to_owned()),
            ("ground", cell.id.ground.name()),
            ("seed", cell.seed.to_string()),
        ] {
            metadata.insert(k.to_owned(), v);
        }
        CellContext {
            cell: &cell.id,
            experiment: run.exp,
            seed: cell.seed,
            models: run.models,
            prerequisite,
            progress: WorkerHandle {
                progress: &self.progress,
                worker,
            },
            cancel: &run.opts.cancel,
            log: LogSlot {
                level: run.exp.logging,
                dir: run.store.logs_dir(),
                key,
                metadata,
                experiment_json: self.experiment_json.clone(),
                why_none: Default::default(),
                log: Default::default(),
            },
        }
    }

    /// Runs the computer on cell `i`: its output, error or panic as a record, its log finished
    /// (or abandoned).
    fn computed(&self, i: usize, worker: usize, prerequisite: Option<&CellRecord>) -> Computation {
        let run = self.run;
        let cell = &run.plan.cells[i];
        let mut ctx = self.context(i, worker, prerequisite);
        let result = catch_unwind(AssertUnwindSafe(|| {
            run.computer.compute(&cell.id, &mut ctx)
        }));
        let log = ctx.log.log.take();
        let why_no_log = ctx.log.why_none.take();
        let null = serde_json::Value::Null;
        let rec = match result {
            Ok(Ok(out)) => {
                if let Some(t) = &out.timings {
                    // Timings are informative: failing to write them loses no result.
                    let _ = run.store.write_timings(&cell.id.key(), t);
                }
                let (status, reason, result) = output_parts(out);
                self.record(i, status, reason, result)
            }
            Ok(Err(CellError::Cancelled)) => {
                if let Some(log) = log {
                    log.abandon();
                }
                return Computation::Cancelled;
            }
            Ok(Err(CellError::Failed(r))) => self.record(i, Status::Failed, Some(r), null),
            Ok(Err(CellError::Diverged(r))) => self.record(i, Status::Diverged, Some(r), null),
            Err(panic) => {
                if let Some(log) = log {
                    log.abandon();
                }
                let reason = Some(panic_reason(panic.as_ref()));
                return Computation::Panicked(self.record(i, Status::Failed, reason, null));
            }
        };
        Computation::Record(self.with_log(i, rec, log, why_no_log))
    }

    /// The record with its log: the log is complete before the record exists (a stored record
    /// never points at an unfinished log), and its sha256 goes into the record (a resume
    /// regenerates a log that differs). A log that cannot be finished fails the cell.
    fn with_log(
        &self,
        i: usize,
        mut rec: CellRecord,
        log: Option<CellLog>,
        why_no_log: Option<String>,
    ) -> CellRecord {
        let logging = self.run.exp.logging;
        match log {
            Some(log) => match log
                .finish()
                .map_err(|e| e.to_string())
                .and_then(|(path, _)| {
                    store::file_sha256(&path).map_err(|e| format!("{}: {e}", path.display()))
                }) {
                Ok(sha256) => rec.log_sha256 = Some(sha256),
                Err(e) => {
                    rec = self.record(
                        i,
                        Status::Failed,
                        Some(format!("MCAP log could not be finished: {e}")),
                        serde_json::Value::Null,
                    );
                }
            },
            None if logging != crate::experiment::LogLevel::None && rec.status == Status::Ok => {
                rec.log = Some(why_no_log.unwrap_or_else(|| {
                    "no log: the cell produced nothing to log at this logging level".into()
                }));
            }
            None => {}
        }
        rec
    }

    /// Stores the record (atomically) and tells the progress display.
    fn store(&self, worker: usize, i: usize, rec: CellRecord) -> Outcome {
        finish(
            self.run.store,
            &self.progress,
            worker,
            i,
            rec,
            cost(self.run, i),
            &self.unstored,
        )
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
    /// Per shared-work key ([`CellComputer::shared_work`](crate::experiment::CellComputer::shared_work)): its cells running while none of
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

/// The reason of a cell whose prerequisite failed: it is not computed, and fails with this.
pub(super) fn failed_prerequisite(prerequisite: Option<&CellRecord>) -> Option<String> {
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
pub(super) fn output_parts(out: CellOutput) -> (Status, Option<String>, serde_json::Value) {
    (out.status, out.reason, out.result)
}

/// The reason a record gives for a cell whose computation panicked.
pub(super) fn panic_reason(panic: &(dyn std::any::Any + Send)) -> String {
    let msg = panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into());
    format!("panicked: {msg}")
}

/// A record never has an empty reason.
pub(super) fn normalise_reason(rec: &mut CellRecord) {
    if rec.reason.as_deref() == Some("") {
        rec.reason = Some("no reason given".into());
    }
}

/// Stores a finished cell's record; a record that cannot be stored is reported and halts
/// the run.
fn finish(
    store: &ResultsFolder,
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

/// This thread's CPU time (user + system) so far, where /proc has it. /proc reports it in
/// clock ticks of 1/100 s (USER_HZ, fixed for this interface).
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // Fields after the command name, which is in parentheses and may contain spaces.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<u64>().ok();
    Some((ticks(11)? + ticks(12)?) as f64 / 100.0)
}

#[cfg(test)]
mod tests {
    use std::collections::{HashMap, HashSet};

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
