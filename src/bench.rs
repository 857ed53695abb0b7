//! Benchmarks that print ratios measured in one run, each against its own baseline, so the
//! figures mean something on a shared, noisy machine. Blocks of the two contenders alternate and
//! each side keeps its best block.

mod ensemble;
mod learn;
pub use ensemble::{EnsembleBench, VocabularyCost, ensemble};
pub use learn::{CacheBench, LearnBench, LearnReport, learn, learning_cache, learning_speed};

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::mujoco;
use crate::robot::gait::GaitParams;
use crate::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use crate::robot::servo::ServoParams;
use crate::robot::{Ground, Head, Robot};

/// `runner bench step`: our stepping path against a raw `mj_step` loop.
#[derive(Debug, Clone, Serialize)]
pub struct StepBench {
    pub raw_steps_per_s: f64,
    pub wrapper_steps_per_s: f64,
    /// wrapper / raw (target ≥ 0.97).
    pub ratio: f64,
    /// Cost of one snapshot + restore, in units of one step (target: a few percent).
    pub snapshot_restore_over_step: f64,
    pub steps_per_block: u64,
    pub blocks: u32,
    /// Both sides ended every round in the bitwise-same state (the comparison is fair).
    pub identical_trajectories: bool,
}

/// The benchmarks' model: the original head on flat ground, default physics.
fn original_on_flat() -> Result<Arc<RobotModel>, crate::robot::model::ModelError> {
    Ok(Arc::new(RobotModel::load(
        &MjcfSource::builtin(),
        Head::Original,
        Ground::FLAT,
        PhysicsOverrides::default(),
    )?))
}

/// Measures on the original head, flat ground, running the gait: `blocks` alternating rounds of
/// `ticks` control ticks each.
pub fn step(blocks: u32, ticks: u64) -> Result<StepBench, Box<dyn std::error::Error>> {
    let model = original_on_flat()?;
    let race = raw_against_robot(
        &model,
        ServoParams::default(),
        &GaitParams::builtin(),
        ticks as usize,
        blocks,
    )?;
    let mut raw_data = race.raw;
    let steps = race.steps;
    let raw_steps_per_s = steps as f64 / race.raw_s;
    let wrapper_steps_per_s = steps as f64 / race.robot_s;

    // mj_getState + mj_setState against plain steps, on the same data, interleaved.
    let mut snap = raw_data.snapshot();
    let n = 2000;
    let (mut best_snap, mut best_step) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..blocks {
        let start = Instant::now();
        for _ in 0..n {
            raw_data.snapshot_into(&mut snap);
            raw_data.restore(&snap)?;
        }
        best_snap = best_snap.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        raw_data.step_raw_loop(n)?;
        best_step = best_step.min(start.elapsed().as_secs_f64());
    }
    Ok(StepBench {
        raw_steps_per_s,
        wrapper_steps_per_s,
        ratio: wrapper_steps_per_s / raw_steps_per_s,
        snapshot_restore_over_step: best_snap / best_step,
        steps_per_block: steps,
        blocks,
        identical_trajectories: race.identical,
    })
}

/// [`raw_against_robot`]'s measurement.
struct SteppingRace {
    /// The best block of the bare `mj_step` loop, and of `Robot::tick`, s.
    raw_s: f64,
    robot_s: f64,
    /// mj_step calls per block.
    steps: u64,
    /// Both sides ended every block in the bitwise-same state (the comparison is fair).
    identical: bool,
    /// The bare loop's data, as its last block left it.
    raw: mujoco::Data,
}

/// Our stepping path against a raw `mj_step` loop on the same trajectory: the gait runs for
/// `ticks` control ticks through `Robot::tick` from 0.5 s after the spawn, recording the ctrl
/// the servo model writes each tick, and a bare `mj_step` loop replays those controls from the
/// same state; `blocks` alternating rounds, each side keeping its best. `runner bench step`
/// and `runner bench learn` (the robot's share of the learner's time) measure it.
fn raw_against_robot(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    gait: &GaitParams,
    ticks: usize,
    blocks: u32,
) -> mujoco::Result<SteppingRace> {
    let mut wrapper = Robot::new(model.clone(), servo)?;
    wrapper.advance(0.5)?;
    let start_state = wrapper.snapshot();
    let start_time = wrapper.time();
    let mut recorded = Vec::with_capacity(ticks);
    for _ in 0..ticks {
        wrapper.set_targets(gait.targets(wrapper.time() - start_time));
        wrapper.tick()?;
        recorded.push(wrapper.data().ctrl().to_vec());
    }
    let reference_end = wrapper.data().qpos().to_vec();
    let mut raw_data = mujoco::Data::new(model.model.clone())?;
    let steps_per_tick = wrapper.steps_per_tick();

    let (mut best_raw, mut best_wrapper) = (f64::INFINITY, f64::INFINITY);
    let mut identical = true;
    for _ in 0..blocks {
        wrapper.restore(&start_state)?;
        raw_data.restore(&wrapper.data().snapshot())?;
        let start = Instant::now();
        for ctrl in &recorded {
            raw_data.ctrl_mut().copy_from_slice(ctrl);
            raw_data.step_raw_loop(steps_per_tick)?;
        }
        best_raw = best_raw.min(start.elapsed().as_secs_f64());
        identical &= raw_data.qpos() == reference_end.as_slice();

        let start = Instant::now();
        for _ in 0..ticks {
            wrapper.set_targets(gait.targets(wrapper.time() - start_time));
            wrapper.tick()?;
        }
        best_wrapper = best_wrapper.min(start.elapsed().as_secs_f64());
        identical &= wrapper.data().qpos() == reference_end.as_slice();
    }
    Ok(SteppingRace {
        raw_s: best_raw,
        robot_s: best_wrapper,
        steps: (ticks * steps_per_tick) as u64,
        identical,
        raw: raw_data,
    })
}

/// `runner bench search`: the prefix-tree search against naive replay of every sequence.
#[derive(Debug, Clone, Serialize)]
pub struct SearchBench {
    pub vocabulary: String,
    pub head: Head,
    pub depth: usize,
    pub tree_steps: u64,
    /// Naive replay of every sequence from the initial state (the search as defined).
    pub naive_steps: u64,
    /// tree / naive mj_step calls (target ≤ 0.4).
    pub step_ratio: f64,
    /// tree / naive wall time.
    pub wall_ratio: f64,
    pub tree_wall_s: f64,
    pub naive_wall_s: f64,
    /// Naive replay that, like the tree, skips extensions of solutions.
    pub pruned_naive_steps: u64,
    /// tree / pruned naive mj_step calls: what the snapshots alone save.
    pub pruned_step_ratio: f64,
    /// Same solutions, in the same order, from every initial position (all three).
    pub identical: bool,
    /// mj_step calls per phase of the tree side (its initial states' knockdowns included),
    /// simulated and as defined.
    pub phases: PhaseTotals,
    /// With `vocabulary` "all": each vocabulary's own figures (the totals above sum them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub per_vocabulary: Vec<SearchBench>,
}

/// What both searches spent and whether they agreed, summed over initial positions or
/// vocabularies.
#[derive(Debug, Clone, Copy, Default)]
struct SearchTotals {
    tree_steps: u64,
    naive_steps: u64,
    pruned_steps: u64,
    tree_s: f64,
    naive_s: f64,
    disagreed: bool,
    phases: PhaseTotals,
}

impl SearchTotals {
    fn of(b: &SearchBench) -> SearchTotals {
        SearchTotals {
            tree_steps: b.tree_steps,
            naive_steps: b.naive_steps,
            pruned_steps: b.pruned_naive_steps,
            tree_s: b.tree_wall_s,
            naive_s: b.naive_wall_s,
            disagreed: !b.identical,
            phases: b.phases,
        }
    }

    fn add(self, o: SearchTotals) -> SearchTotals {
        SearchTotals {
            tree_steps: self.tree_steps + o.tree_steps,
            naive_steps: self.naive_steps + o.naive_steps,
            pruned_steps: self.pruned_steps + o.pruned_steps,
            tree_s: self.tree_s + o.tree_s,
            naive_s: self.naive_s + o.naive_s,
            disagreed: self.disagreed || o.disagreed,
            phases: self.phases.plus(&o.phases),
        }
    }

    fn bench(
        self,
        vocabulary: &str,
        head: Head,
        depth: usize,
        per_vocabulary: Vec<SearchBench>,
    ) -> SearchBench {
        SearchBench {
            vocabulary: vocabulary.to_owned(),
            head,
            depth,
            tree_steps: self.tree_steps,
            naive_steps: self.naive_steps,
            step_ratio: self.tree_steps as f64 / self.naive_steps.max(1) as f64,
            wall_ratio: self.tree_s / self.naive_s.max(f64::MIN_POSITIVE),
            tree_wall_s: self.tree_s,
            naive_wall_s: self.naive_s,
            pruned_naive_steps: self.pruned_steps,
            pruned_step_ratio: self.tree_steps as f64 / self.pruned_steps.max(1) as f64,
            identical: !self.disagreed,
            phases: self.phases,
            per_vocabulary,
        }
    }
}

/// [`search`] for every built-in vocabulary, with the totals over all of them.
pub fn search_all(head: Head, depth: usize) -> Result<SearchBench, Box<dyn std::error::Error>> {
    let vocabularies = crate::primitives::Vocabularies::builtin();
    let per_vocabulary = vocabularies
        .all()
        .iter()
        .map(|v| search(v.name(), head, depth))
        .collect::<Result<Vec<_>, _>>()?;
    let totals = per_vocabulary
        .iter()
        .map(SearchTotals::of)
        .fold(SearchTotals::default(), SearchTotals::add);
    Ok(totals.bench("all", head, depth, per_vocabulary))
}

/// Runs both searches from every reachable initial position of (vocabulary, head, flat).
pub fn search(
    vocabulary: &str,
    head: Head,
    depth: usize,
) -> Result<SearchBench, Box<dyn std::error::Error>> {
    use crate::cell::{self, CellSettings};
    use crate::primitives::{
        NamedPrimitive, StandUpTask, Vocabularies, commanded_targets, execute,
    };
    use crate::search::{Naive, SearchSpec, naive_search, tree_search};

    let vocabularies = Vocabularies::builtin();
    let vocab = vocabularies
        .get(vocabulary)
        .ok_or_else(|| format!("unknown vocabulary '{vocabulary}'"))?;
    let settings = CellSettings {
        depth,
        ..CellSettings::default()
    };
    let gait = GaitParams::builtin();
    let (model, _) = cell::load_models(&MjcfSource::builtin(), head, Ground::FLAT, false)?;
    let prepared = cell::initial_states_and_bank(&model, &gait, &settings, 1, false)?;
    let initial = &prepared.states;
    let hold = settings.hold_s;
    let exec = |r: &mut Robot, p: &NamedPrimitive| execute(r, &p.motors, hold);
    let spec = SearchSpec {
        task: StandUpTask {
            actions: vocab.primitives(),
            execute: exec,
            commands: |r: &Robot, p: &NamedPrimitive| commanded_targets(r, &p.motors),
            criteria: settings.criteria,
            gait: &gait,
        },
        depth,
        record_end_states: false,
        store: None,
    };
    let mut totals = SearchTotals {
        phases: PhaseTotals {
            simulated: crate::cell::PhaseSteps::knockdowns(prepared.simulated),
            as_defined: crate::cell::PhaseSteps::knockdowns(prepared.as_defined),
        },
        ..SearchTotals::default()
    };
    for state in initial.values() {
        let mut robot = Robot::new(model.clone(), settings.servo)?;
        robot.restore(&state.state)?;
        let start = Instant::now();
        let tree = tree_search(&mut robot, &spec)?;
        let tree_s = start.elapsed().as_secs_f64();
        robot.restore(&state.state)?;
        let start = Instant::now();
        let naive = naive_search(&mut robot, &spec, Naive::Every)?;
        let naive_s = start.elapsed().as_secs_f64();
        robot.restore(&state.state)?;
        let pruned = naive_search(&mut robot, &spec, Naive::SkipSolved)?;
        totals = totals.add(SearchTotals {
            tree_steps: tree.steps,
            naive_steps: naive.steps,
            pruned_steps: pruned.steps,
            tree_s,
            naive_s,
            disagreed: tree.solutions != naive.solutions || tree.solutions != pruned.solutions,
            phases: PhaseTotals::search(tree.steps),
        });
    }
    Ok(totals.bench(vocabulary, head, depth, Vec::new()))
}

/// `runner bench grid`: the grid's 2-thread speedup against a raw 2-thread mj_step loop's.
#[derive(Debug, Clone, Serialize)]
pub struct GridBench {
    pub experiment: String,
    pub cells: usize,
    /// Raw mj_step loop: steps per second on one thread, and with two threads at once.
    pub raw_1_steps_per_s: f64,
    pub raw_2_steps_per_s: f64,
    /// raw_2 / raw_1: what two threads can give on this machine now.
    pub raw_scaling: f64,
    /// Wall time of the whole grid with `--jobs 1` and `--jobs 2`.
    pub grid_1_s: f64,
    pub grid_2_s: f64,
    /// grid_1 / grid_2.
    pub grid_scaling: f64,
    /// grid_scaling / raw_scaling (target ≥ 0.95).
    pub ratio: f64,
    /// Both runs wrote byte-identical cell files.
    pub identical: bool,
    /// The 2-worker run's mj_step calls per phase, simulated and as defined, and its
    /// efficiency against its own start-up calibration.
    pub phases: PhaseTotals,
    pub efficiency_2: f64,
}

/// mj_step calls per phase of a results folder's cells, from `timings/` (simulated) and the
/// results (as defined).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct PhaseTotals {
    pub simulated: crate::cell::PhaseSteps,
    pub as_defined: crate::cell::PhaseSteps,
}

impl PhaseTotals {
    fn plus(&self, o: &PhaseTotals) -> PhaseTotals {
        let mut sum = *self;
        sum.simulated.add(&o.simulated);
        sum.as_defined.add(&o.as_defined);
        sum
    }

    /// A tree search's steps: simulated as defined.
    fn search(steps: u64) -> PhaseTotals {
        let search = crate::cell::PhaseSteps {
            search: steps,
            ..Default::default()
        };
        PhaseTotals {
            simulated: search,
            as_defined: search,
        }
    }
}

fn phase_totals(dir: &std::path::Path) -> Result<PhaseTotals, Box<dyn std::error::Error>> {
    use crate::cell::PhaseSteps;
    let mut totals = PhaseTotals::default();
    for entry in std::fs::read_dir(dir.join("cells"))? {
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(entry?.path())?)?;
        let steps: PhaseSteps =
            serde_json::from_value(v["result"]["steps"].clone()).unwrap_or_default();
        totals.as_defined.add(&steps);
        let key = v["cell"].clone();
        let key: crate::experiment::CellId = serde_json::from_value(key)?;
        if let Ok(bytes) = std::fs::read(dir.join("timings").join(format!("{}.json", key.key()))) {
            let t: serde_json::Value = serde_json::from_slice(&bytes)?;
            let simulated: PhaseSteps =
                serde_json::from_value(t["simulated"].clone()).unwrap_or_default();
            totals.simulated.add(&simulated);
        }
    }
    Ok(totals)
}

/// Runs `experiment` (a YAML file) once with one worker and once with two into temporary
/// folders, between two rounds of the raw loop on one and two threads (best of each kept).
pub fn grid(experiment: &std::path::Path) -> Result<GridBench, Box<dyn std::error::Error>> {
    use crate::experiment::Experiment;
    use crate::experiment::schedule::{self as grid_run, RunOptions};
    use crate::paper::PaperCells;

    let exp = Experiment::load(experiment)?;
    let model = original_on_flat()?;
    let steps = 150_000;
    let base = std::env::temp_dir().join(format!("minidog-bench-grid-{}", std::process::id()));
    let dirs = [base.join("jobs1"), base.join("jobs2")];
    let mut raw = [0.0f64; 2];
    let mut wall = [0.0f64; 2];
    let mut cells = 0;
    let mut efficiency_2 = 0.0;
    for round in 0..2 {
        for (k, threads) in [1, 2].into_iter().enumerate() {
            raw[k] = raw[k].max(grid_run::raw_step_rate(&model, threads, steps)?);
        }
        if round == 0 {
            for (k, jobs) in [1, 2].into_iter().enumerate() {
                let mut opts = RunOptions::new(&dirs[k], jobs);
                opts.fresh = true;
                // A fresh computer per run: it caches initial states and start banks.
                let computer = PaperCells::new(&exp)?;
                let start = Instant::now();
                let report = grid_run::run(&exp, &computer, &opts)?;
                wall[k] = start.elapsed().as_secs_f64();
                cells = report.total;
                efficiency_2 = report.accounting.efficiency;
            }
        }
    }
    let identical = same_files(&dirs[0].join("cells"), &dirs[1].join("cells"))?;
    let phases = phase_totals(&dirs[1])?;
    let _ = std::fs::remove_dir_all(&base);
    let raw_scaling = raw[1] / raw[0];
    let grid_scaling = wall[0] / wall[1];
    Ok(GridBench {
        experiment: exp.name.clone(),
        cells,
        raw_1_steps_per_s: raw[0],
        raw_2_steps_per_s: raw[1],
        raw_scaling,
        grid_1_s: wall[0],
        grid_2_s: wall[1],
        grid_scaling,
        ratio: grid_scaling / raw_scaling,
        identical,
        phases,
        efficiency_2,
    })
}

/// The two folders hold the same file names with the same bytes.
/// Both folders hold the same file names, and `same` holds for each pair of contents.
fn same_cells(
    a: &std::path::Path,
    b: &std::path::Path,
    same: impl Fn(&[u8], &[u8]) -> Result<bool, Box<dyn std::error::Error>>,
) -> Result<bool, Box<dyn std::error::Error>> {
    let list = |d: &std::path::Path| -> std::io::Result<Vec<std::path::PathBuf>> {
        let mut v: Vec<_> = std::fs::read_dir(d)?
            .map(|e| e.map(|e| e.file_name().into()))
            .collect::<Result<_, _>>()?;
        v.sort();
        Ok(v)
    };
    let (la, lb) = (list(a)?, list(b)?);
    if la != lb || la.is_empty() {
        return Ok(false);
    }
    for name in &la {
        if !same(&std::fs::read(a.join(name))?, &std::fs::read(b.join(name))?)? {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Byte-identical cell files.
fn same_files(
    a: &std::path::Path,
    b: &std::path::Path,
) -> Result<bool, Box<dyn std::error::Error>> {
    same_cells(a, b, |x, y| Ok(x == y))
}

/// The `result` of every cell file in `a` equals that in `b` (the files' configuration hashes
/// differ when the configurations do).
fn same_results(
    a: &std::path::Path,
    b: &std::path::Path,
) -> Result<bool, Box<dyn std::error::Error>> {
    same_cells(a, b, |x, y| {
        let (x, y): (serde_json::Value, serde_json::Value) =
            (serde_json::from_slice(x)?, serde_json::from_slice(y)?);
        Ok(x["result"] == y["result"])
    })
}

/// `runner bench logging`: a grid with MCAP logging at the default level against none.
#[derive(Debug, Clone, Serialize)]
pub struct LoggingBench {
    pub experiment: String,
    pub cells: usize,
    /// Alternating rounds (none, logged, none, logged, …); each side keeps its fastest.
    pub rounds: usize,
    pub none_s: f64,
    pub logged_s: f64,
    /// The level measured: the default, `solutions`.
    pub level: String,
    /// logged / none − 1 (target ≤ 0.10).
    pub extra: f64,
    pub log_bytes: u64,
    /// Both wrote byte-identical cell files: logging observes, it does not change results.
    pub identical: bool,
}

pub fn logging(
    experiment: &std::path::Path,
    rounds: usize,
) -> Result<LoggingBench, Box<dyn std::error::Error>> {
    use crate::experiment::schedule::{self as grid_run, RunOptions};
    use crate::experiment::{Experiment, LogLevel};
    use crate::paper::PaperCells;

    let mut plain = Experiment::load(experiment)?;
    plain.logging = LogLevel::None;
    let mut logged = plain.clone();
    logged.logging = LogLevel::default();
    if logged.logging == LogLevel::None {
        return Err("the default logging level is none: nothing to measure".into());
    }
    let base = std::env::temp_dir().join(format!("minidog-bench-log-{}", std::process::id()));
    let dirs = [base.join("none"), base.join("logged")];
    let mut best = [f64::INFINITY; 2];
    let mut cells = 0;
    for _ in 0..rounds.max(1) {
        for (k, exp) in [&plain, &logged].into_iter().enumerate() {
            let mut opts = RunOptions::new(&dirs[k], exp.jobs);
            opts.fresh = true;
            let computer = PaperCells::new(exp)?;
            let start = Instant::now();
            let report = grid_run::run(exp, &computer, &opts)?;
            best[k] = best[k].min(start.elapsed().as_secs_f64());
            cells = report.total;
        }
    }
    let log_bytes = folder_bytes(&dirs[1].join("logs"))?;
    let identical = same_results(&dirs[0].join("cells"), &dirs[1].join("cells"))?;
    let _ = std::fs::remove_dir_all(&base);
    Ok(LoggingBench {
        experiment: plain.name.clone(),
        cells,
        rounds: rounds.max(1),
        none_s: best[0],
        logged_s: best[1],
        level: logged.logging.to_string(),
        extra: best[1] / best[0] - 1.0,
        log_bytes,
        identical,
    })
}

fn folder_bytes(dir: &std::path::Path) -> std::io::Result<u64> {
    let mut total = 0;
    if dir.is_dir() {
        for entry in std::fs::read_dir(dir)? {
            let entry = entry?;
            total += if entry.file_type()?.is_dir() {
                folder_bytes(&entry.path())?
            } else {
                entry.metadata()?.len()
            };
        }
    }
    Ok(total)
}

/// The full grid as a benchmark: wall time, mj_step calls, steps per second per core, memory.
#[derive(Debug, Clone, Serialize)]
pub struct FullGridBench {
    pub experiment: String,
    pub cells: usize,
    pub jobs: usize,
    pub wall_s: f64,
    /// mj_step calls the cells report (learning's count includes the steps its transition
    /// cache stood in for, so this is the work as defined, not all of it simulated).
    pub mj_steps: u64,
    /// mj_steps / wall_s / jobs.
    pub steps_per_s_per_core: f64,
    /// mj_step calls actually made during the run (knockdowns included; caches and shared
    /// prefixes not simulated again).
    pub simulated_mj_steps: u64,
    /// simulated_mj_steps / wall_s / jobs: how busy each core kept MuJoCo.
    pub simulated_steps_per_s_per_core: f64,
    /// The process's peak resident memory (VmHWM; the benchmarks before it included), bytes.
    pub peak_rss_bytes: Option<u64>,
    /// The run's accounting: simulated steps ÷ a bare loop's speed on as many threads
    /// (measured at the run's start) ÷ wall.
    pub raw_steps_per_s: f64,
    pub efficiency: f64,
    /// Worker threads' CPU time ÷ (jobs × wall), where /proc has it.
    pub busy_share: Option<f64>,
    pub phases: PhaseTotals,
}

pub fn full_grid(
    experiment: &std::path::Path,
) -> Result<FullGridBench, Box<dyn std::error::Error>> {
    use crate::experiment::Experiment;
    use crate::experiment::schedule::{self as grid_run, RunOptions};
    use crate::paper::PaperCells;

    let exp = Experiment::load(experiment)?;
    let out = std::env::temp_dir().join(format!("minidog-bench-full-{}", std::process::id()));
    let mut opts = RunOptions::new(&out, exp.jobs);
    opts.fresh = true;
    opts.quiet = true;
    let computer = PaperCells::new(&exp)?;
    let simulated_before = crate::mujoco::steps_simulated();
    let start = Instant::now();
    let report = grid_run::run(&exp, &computer, &opts)?;
    let wall_s = start.elapsed().as_secs_f64();
    let simulated_mj_steps = crate::mujoco::steps_simulated() - simulated_before;
    let phases = phase_totals(&out)?;
    let mj_steps = phases.as_defined.total();
    let _ = std::fs::remove_dir_all(&out);
    Ok(FullGridBench {
        experiment: exp.name.clone(),
        cells: report.total,
        jobs: exp.jobs,
        wall_s,
        mj_steps,
        steps_per_s_per_core: mj_steps as f64 / wall_s / exp.jobs.max(1) as f64,
        simulated_mj_steps,
        simulated_steps_per_s_per_core: simulated_mj_steps as f64 / wall_s / exp.jobs.max(1) as f64,
        peak_rss_bytes: peak_rss_bytes(),
        raw_steps_per_s: report.accounting.raw_steps_per_s,
        efficiency: report.accounting.efficiency,
        busy_share: report.accounting.busy_share,
        phases,
    })
}

use crate::paper::peak_rss_bytes;

/// One target of the suite and whether this run met it.
#[derive(Debug, Clone, Serialize)]
pub struct TargetCheck {
    pub benchmark: String,
    pub figure: String,
    pub value: f64,
    pub target: String,
    pub met: bool,
}

/// `runner bench all`: every benchmark, each against its own baseline in the same run.
#[derive(Debug, Clone, Serialize)]
pub struct AllBench {
    pub step: StepBench,
    pub search: SearchBench,
    pub learn: LearnReport,
    pub grid: GridBench,
    pub logging: LoggingBench,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub full_grid: Option<FullGridBench>,
    pub targets: Vec<TargetCheck>,
}

/// Runs the suite with each benchmark's default settings; `full_grid` adds the whole grid
/// (about 20 minutes on 2 cores).
pub fn all(
    full_grid_experiment: Option<&std::path::Path>,
) -> Result<AllBench, Box<dyn std::error::Error>> {
    let step = step(7, 4000)?;
    let search = search_all(Head::Original, 3)?;
    let learn = learn("V5", Head::Original, 30, 3, 100)?;
    let grid = grid(std::path::Path::new("experiments/bench_grid.yaml"))?;
    let logging = logging(std::path::Path::new("experiments/bench_grid.yaml"), 2)?;
    let full_grid = full_grid_experiment.map(full_grid).transpose()?;
    let check = |benchmark: &str, figure: &str, value: f64, target: &str, met: bool| TargetCheck {
        benchmark: benchmark.into(),
        figure: figure.into(),
        value,
        target: target.into(),
        met,
    };
    let mut targets = vec![
        check(
            "step",
            "wrapper / raw steps per second",
            step.ratio,
            ">= 0.97",
            step.ratio >= 0.97 && step.identical_trajectories,
        ),
        check(
            "search",
            "tree / naive mj_step calls, all vocabularies",
            search.step_ratio,
            "<= 0.4",
            search.step_ratio <= 0.4 && search.identical,
        ),
        check(
            "grid",
            "2-worker scaling / raw 2-thread scaling",
            grid.ratio,
            ">= 0.95",
            grid.ratio >= 0.95 && grid.identical,
        ),
        check(
            "logging",
            "extra time with logging at its default level",
            logging.extra,
            "<= 0.10",
            logging.extra <= 0.10 && logging.identical,
        ),
        check(
            "learn",
            "transition cache mj_step calls / uncached",
            learn.cache.step_ratio,
            "< 1, identical",
            learn.cache.step_ratio < 1.0 && learn.cache.identical,
        ),
    ];
    for v in &search.per_vocabulary {
        targets.push(check(
            "search",
            &format!("tree / naive mj_step calls, {}", v.vocabulary),
            v.step_ratio,
            "<= 0.4",
            v.step_ratio <= 0.4 && v.identical,
        ));
    }
    if let Some(f) = &full_grid {
        targets.push(check(
            "full grid",
            "efficiency: (simulated steps / bare-loop speed) / wall",
            f.efficiency,
            ">= 0.95",
            f.efficiency >= 0.95,
        ));
        if let Some(rss) = f.peak_rss_bytes {
            targets.push(check(
                "full grid",
                "peak RSS, bytes",
                rss as f64,
                "<= 1 GiB",
                rss <= 1 << 30,
            ));
        }
    }
    Ok(AllBench {
        step,
        search,
        learn,
        grid,
        logging,
        full_grid,
        targets,
    })
}
