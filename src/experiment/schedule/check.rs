//! Checks before a run: `runner check` (the plan, every model, the speed and the estimate),
//! the long-run guard of runs and single-run commands, and the speed probes and start-up
//! calibration they measure with.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use super::{RunError, plan};
use crate::experiment::computer::{CellComputer, ModelCache, config_hash};
use crate::experiment::config::Experiment;
use crate::experiment::plan::shard::{self, ClusterEstimate, Shard, Stage};
use crate::experiment::plan::{CellId, PlannedCell};
use crate::experiment::results::ResultsFolder;
use crate::robot::Robot;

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
pub(super) fn guard_long_run(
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
pub(super) fn calibrate(
    exp: &Experiment,
    models: &ModelCache,
    jobs: usize,
) -> Result<f64, RunError> {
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
    let done = ResultsFolder::count_complete(out, &hash, &selected)?;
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
