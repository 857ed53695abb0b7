//! Benchmarks that print ratios measured in one run, each against its own baseline, so the
//! figures mean something on a shared, noisy machine. Blocks of the two contenders alternate and
//! each side keeps its best block.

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
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();

    // Both sides simulate the same trajectory: a recording pass captures the ctrl our servo
    // model writes each tick, and the raw loop replays it with bare mj_step calls.
    let mut wrapper = Robot::new(model.clone(), servo)?;
    wrapper.advance(0.5)?;
    let start_state = wrapper.snapshot();
    let start_time = wrapper.time();
    let mut recorded = Vec::with_capacity(ticks as usize);
    for _ in 0..ticks {
        wrapper.set_targets(gait.targets(wrapper.time() - start_time));
        wrapper.tick()?;
        recorded.push(wrapper.data().ctrl().to_vec());
    }
    let reference_end = wrapper.data().qpos().to_vec();
    let mut raw_data = mujoco::Data::new(model.model.clone())?;
    let steps_per_tick = (servo.control_period_s / model.model.timestep()).round() as usize;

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
    let steps = ticks * steps_per_tick as u64;
    let raw_steps_per_s = steps as f64 / best_raw;
    let wrapper_steps_per_s = steps as f64 / best_wrapper;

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
        identical_trajectories: identical,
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
    /// With `vocabulary` "all": each vocabulary's own figures (the totals above sum them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub per_vocabulary: Vec<SearchBench>,
}

/// [`search`] for every built-in vocabulary, with the totals over all of them.
pub fn search_all(head: Head, depth: usize) -> Result<SearchBench, Box<dyn std::error::Error>> {
    let vocabularies = crate::primitives::Vocabularies::builtin();
    let per_vocabulary = vocabularies
        .all()
        .iter()
        .map(|v| search(v.name(), head, depth))
        .collect::<Result<Vec<_>, _>>()?;
    let sum = |f: fn(&SearchBench) -> u64| per_vocabulary.iter().map(f).sum::<u64>();
    let sum_s = |f: fn(&SearchBench) -> f64| per_vocabulary.iter().map(f).sum::<f64>();
    let (tree_steps, naive_steps, pruned) = (
        sum(|b| b.tree_steps),
        sum(|b| b.naive_steps),
        sum(|b| b.pruned_naive_steps),
    );
    let (tree_wall_s, naive_wall_s) = (sum_s(|b| b.tree_wall_s), sum_s(|b| b.naive_wall_s));
    Ok(SearchBench {
        vocabulary: "all".into(),
        head,
        depth,
        tree_steps,
        naive_steps,
        step_ratio: tree_steps as f64 / naive_steps.max(1) as f64,
        wall_ratio: tree_wall_s / naive_wall_s.max(f64::MIN_POSITIVE),
        tree_wall_s,
        naive_wall_s,
        pruned_naive_steps: pruned,
        pruned_step_ratio: tree_steps as f64 / pruned.max(1) as f64,
        identical: per_vocabulary.iter().all(|b| b.identical),
        per_vocabulary,
    })
}

/// Runs both searches from every reachable initial position of (vocabulary, head, flat).
pub fn search(
    vocabulary: &str,
    head: Head,
    depth: usize,
) -> Result<SearchBench, Box<dyn std::error::Error>> {
    use crate::cell::{self, CellSettings};
    use crate::primitives::{NamedPrimitive, Vocabularies, commanded_targets, execute};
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
    let initial = cell::initial_states(&model, &gait, &settings, 1)?;
    let hold = settings.hold_s;
    let exec = |r: &mut Robot, p: &NamedPrimitive| execute(r, &p.motors, hold);
    let spec = SearchSpec {
        actions: vocab.primitives(),
        execute: exec,
        commands: |r: &Robot, p: &NamedPrimitive| commanded_targets(r, &p.motors),
        depth,
        criteria: settings.criteria,
        gait: &gait,
        record_end_states: false,
    };
    let (mut tree_steps, mut naive_steps, mut tree_s, mut naive_s, mut identical) =
        (0, 0, 0.0, 0.0, true);
    let mut pruned_steps = 0;
    for state in initial.values() {
        let mut robot = Robot::new(model.clone(), settings.servo)?;
        robot.restore(&state.state)?;
        let start = Instant::now();
        let tree = tree_search(&mut robot, &spec)?;
        tree_s += start.elapsed().as_secs_f64();
        robot.restore(&state.state)?;
        let start = Instant::now();
        let naive = naive_search(&mut robot, &spec, Naive::Every)?;
        naive_s += start.elapsed().as_secs_f64();
        robot.restore(&state.state)?;
        let pruned = naive_search(&mut robot, &spec, Naive::SkipSolved)?;
        tree_steps += tree.steps;
        naive_steps += naive.steps;
        pruned_steps += pruned.steps;
        identical &= tree.solutions == naive.solutions && tree.solutions == pruned.solutions;
    }
    Ok(SearchBench {
        vocabulary: vocabulary.to_owned(),
        head,
        depth,
        tree_steps,
        naive_steps,
        step_ratio: tree_steps as f64 / naive_steps.max(1) as f64,
        wall_ratio: tree_s / naive_s.max(f64::MIN_POSITIVE),
        tree_wall_s: tree_s,
        naive_wall_s: naive_s,
        pruned_naive_steps: pruned_steps,
        pruned_step_ratio: tree_steps as f64 / pruned_steps.max(1) as f64,
        identical,
        per_vocabulary: Vec::new(),
    })
}

/// `runner bench learn`'s two measurements.
#[derive(Debug, Clone, Serialize)]
pub struct LearnReport {
    #[serde(flatten)]
    pub speed: crate::learning::LearnBench,
    pub cache: crate::learning::CacheBench,
}

/// `runner bench learn`: episodes per second, the share of time outside mj_step, and what the
/// transition cache saves on `cache_seeds` × `cache_episodes` of learning with evaluations.
pub fn learn(
    vocabulary: &str,
    head: Head,
    episodes: usize,
    cache_seeds: usize,
    cache_episodes: usize,
) -> Result<LearnReport, Box<dyn std::error::Error>> {
    use crate::cell::{self, CellSettings};
    use crate::learning::{self, LearningParams};
    use crate::primitives::Vocabularies;

    let vocabularies = Vocabularies::builtin();
    let vocab = vocabularies
        .get(vocabulary)
        .ok_or_else(|| format!("unknown vocabulary '{vocabulary}'"))?;
    let settings = CellSettings::default();
    let gait = GaitParams::builtin();
    let (model, _) = cell::load_models(&MjcfSource::builtin(), head, Ground::FLAT, false)?;
    let initial = cell::initial_states(&model, &gait, &settings, 1)?;
    let bank = cell::start_bank(&model, &gait, &settings, 1, &initial)?;
    let task = cell::learning_task(vocab, &model, &gait, &settings, &bank, &initial);
    let params = LearningParams {
        parallel: false,
        ..LearningParams::default()
    };
    Ok(LearnReport {
        speed: learning::bench(&task, &params, episodes, 3)?,
        cache: learning::bench_cache(&task, &params, cache_seeds, cache_episodes)?,
    })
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
}

/// Steps per second of `threads` raw mj_step loops running at once, `steps` each.
fn raw_loop_rate(model: &Arc<RobotModel>, threads: usize, steps: usize) -> mujoco::Result<f64> {
    let mut datas = (0..threads)
        .map(|_| mujoco::Data::new(model.model.clone()))
        .collect::<mujoco::Result<Vec<_>>>()?;
    let start = Instant::now();
    std::thread::scope(|s| {
        let handles: Vec<_> = datas
            .iter_mut()
            .map(|d| s.spawn(move || d.step_raw_loop(steps)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("raw loop thread"))
            .collect::<mujoco::Result<Vec<()>>>()
    })?;
    Ok((threads * steps) as f64 / start.elapsed().as_secs_f64())
}

/// Runs `experiment` (a YAML file) once with one worker and once with two into temporary
/// folders, between two rounds of the raw loop on one and two threads (best of each kept).
pub fn grid(experiment: &std::path::Path) -> Result<GridBench, Box<dyn std::error::Error>> {
    use crate::experiment::Experiment;
    use crate::experiment::grid::{self as grid_run, RunOptions};
    use crate::experiment::paper::PaperCells;

    let exp = Experiment::load(experiment)?;
    let model = original_on_flat()?;
    let steps = 150_000;
    let base = std::env::temp_dir().join(format!("minidog-bench-grid-{}", std::process::id()));
    let dirs = [base.join("jobs1"), base.join("jobs2")];
    let mut raw = [0.0f64; 2];
    let mut wall = [0.0f64; 2];
    let mut cells = 0;
    for round in 0..2 {
        for (k, threads) in [1, 2].into_iter().enumerate() {
            raw[k] = raw[k].max(raw_loop_rate(&model, threads, steps)?);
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
            }
        }
    }
    let identical = same_files(&dirs[0].join("cells"), &dirs[1].join("cells"))?;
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
    })
}

/// The two folders hold the same file names with the same bytes.
fn same_files(a: &std::path::Path, b: &std::path::Path) -> std::io::Result<bool> {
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
        if std::fs::read(a.join(name))? != std::fs::read(b.join(name))? {
            return Ok(false);
        }
    }
    Ok(true)
}
