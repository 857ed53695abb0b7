//! `runner bench learn`: learning speed, how much of its time is not physics (the learner
//! against a replay of the same physics without it, and the `Robot` layer against bare
//! `mj_step`), and what the transition store saves.

use std::time::Instant;

use serde::Serialize;

use super::PhaseTotals;
use crate::cell::{self, CellSettings, PhaseSteps};
use crate::learning::env::Recorded;
use crate::learning::{
    Environment, LearningError, LearningParams, LearningTask, SeedRun, StandUpEnv, TransitionStore,
    learn_with, observing_store, run_seed_inner,
};
use crate::mujoco;
use crate::primitives::{Stop, Vocabularies};
use crate::robot::gait::GaitParams;
use crate::robot::model::MjcfSource;
use crate::robot::{Ground, Head, Robot};

/// `runner bench learn`'s two measurements.
#[derive(Debug, Clone, Serialize)]
pub struct LearnReport {
    #[serde(flatten)]
    pub speed: LearnBench,
    pub cache: CacheBench,
    /// The initial states' and start bank's knockdowns, simulated and as defined.
    pub initial_states: PhaseTotals,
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
    let vocabularies = Vocabularies::builtin();
    let vocab = vocabularies
        .get(vocabulary)
        .ok_or_else(|| format!("unknown vocabulary '{vocabulary}'"))?;
    let settings = CellSettings::default();
    let gait = GaitParams::builtin();
    let (model, _) = cell::load_models(&MjcfSource::builtin(), head, Ground::FLAT, false)?;
    let prepared = cell::initial_states_and_bank(&model, &gait, &settings, 1, true)?;
    let bank = prepared.bank.expect("asked for a bank");
    let task = cell::learning_task(
        vocab,
        &model,
        &gait,
        &settings,
        &bank,
        &prepared.states,
        Stop::NEVER,
    );
    let params = LearningParams {
        parallel: false,
        ..LearningParams::default()
    };
    Ok(LearnReport {
        speed: learning_speed(&task, &params, episodes, 3)?,
        cache: learning_cache(&task, &params, cache_seeds, cache_episodes)?,
        initial_states: PhaseTotals {
            simulated: PhaseSteps::knockdowns(prepared.simulated),
            as_defined: PhaseSteps::knockdowns(prepared.as_defined),
        },
    })
}

/// `runner bench learn`: learning speed, and how much of its time is not physics.
#[derive(Debug, Clone, Serialize)]
pub struct LearnBench {
    /// Training episodes per second of wall time (one seed, one thread, no evaluations).
    pub episodes_per_s: f64,
    /// 1 − (1 − share_learner) · robot_step_ratio: all time outside mj_step. Target ≤ 0.05.
    pub share_outside_mj_step: f64,
    /// 1 − robot_replay_s / run_s: features, Q(λ) and the episode logic, against exactly the
    /// same physics driven through `Robot` and the environment without learning.
    pub share_learner: f64,
    /// Raw `mj_step` time / `Robot` time for the same trajectory (the gait, controls recorded
    /// from the servo model and replayed bare), as [`super::step`] measures it.
    pub robot_step_ratio: f64,
    pub episodes: usize,
    pub mj_steps: u64,
    /// The learning run (sum over episodes of the best of `repeats`).
    pub run_s: f64,
    /// The run's decision steps replayed through the environment, without learning.
    pub robot_replay_s: f64,
    pub repeats: u32,
    /// Every repeat learned exactly the same (the comparison is of the same work).
    pub identical_runs: bool,
}

/// Times `episodes` training episodes of seed 0 against exactly the same physics without the
/// learner: each episode's decision steps are recorded (start state, action) and replayed
/// through the environment right after it ran, so load from other processes hits both alike;
/// per episode the best of `repeats` counts. The `Robot` layer's own cost (servo model, ctrl,
/// divergence checks) is measured apart, against a bare `mj_step` replay of recorded controls.
pub fn learning_speed<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    episodes: usize,
    repeats: u32,
) -> Result<LearnBench, LearningError>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    let params = LearningParams {
        episodes,
        eval_every: 0,
        ..params.clone()
    };
    let spec = task.spec(&params, usize::MAX);
    let mut replay = StandUpEnv::new(Robot::new(task.model.clone(), task.servo)?, &spec);
    // Per episode: best run and replay times.
    let mut best = vec![[f64::INFINITY; 2]; episodes];
    let mut first: Option<SeedRun> = None;
    let mut identical = true;
    let mut mj_steps = 0;
    for _ in 0..repeats.max(1) {
        let mut episode = 0;
        let mut hook = |run_s: f64, record: Vec<Recorded>| -> Result<(), LearningError> {
            let t = Instant::now();
            for step in &record {
                replay.reset(&step.start)?;
                replay.step(step.action)?;
            }
            let replay_s = t.elapsed().as_secs_f64();
            let b = &mut best[episode];
            b[0] = b[0].min(run_s);
            b[1] = b[1].min(replay_s);
            episode += 1;
            Ok(())
        };
        let (run, _) = run_seed_inner(task, &params, 0, Some(&mut hook), None)?;
        mj_steps = run.mj_steps;
        match &first {
            None => first = Some(run),
            Some(f) => identical &= *f == run,
        }
    }
    let run_s: f64 = best.iter().map(|b| b[0]).sum();
    let robot_replay_s: f64 = best.iter().map(|b| b[1]).sum();
    let share_learner = 1.0 - robot_replay_s / run_s;
    let race = super::raw_against_robot(
        task.model,
        task.servo,
        task.task.gait,
        500,
        5 * repeats.max(1),
    )?;
    let robot_step_ratio = race.raw_s / race.robot_s;
    Ok(LearnBench {
        episodes_per_s: episodes as f64 / run_s,
        share_outside_mj_step: 1.0 - (1.0 - share_learner) * robot_step_ratio,
        share_learner,
        robot_step_ratio,
        episodes,
        mj_steps,
        run_s,
        robot_replay_s,
        repeats: repeats.max(1),
        identical_runs: identical,
    })
}

/// `runner bench learn`'s cache part: the same `learn` with and without the
/// [`TransitionStore`], in one run.
#[derive(Debug, Clone, Serialize)]
pub struct CacheBench {
    pub seeds: usize,
    pub episodes: usize,
    /// mj_step calls made with the cache / without it.
    pub step_ratio: f64,
    /// Wall time with the cache / without it.
    pub wall_ratio: f64,
    /// Both learned exactly the same (the whole `LearningResult` compares equal).
    pub identical: bool,
    /// Entries the cache held at the end.
    pub entries: usize,
}

/// Learns `seeds` × `episodes` (evaluations included) once with the cache and once without.
pub fn learning_cache<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    seeds: usize,
    episodes: usize,
) -> Result<CacheBench, LearningError>
where
    A: Sync,
    E: Fn(&mut Robot, &A) -> mujoco::Result<()> + Sync,
{
    let params = LearningParams {
        seeds,
        episodes,
        parallel: false,
        ..params.clone()
    };
    let t = Instant::now();
    let uncached = learn_with(task, &params, "bench", None)?;
    let uncached_s = t.elapsed().as_secs_f64();
    let cache = observing_store(&params.state, TransitionStore::DEFAULT_BUDGET);
    let t = Instant::now();
    let cached = learn_with(task, &params, "bench", Some(&cache))?;
    let cached_s = t.elapsed().as_secs_f64();
    let made = cached.mj_steps - cache.saved_steps();
    Ok(CacheBench {
        seeds,
        episodes,
        step_ratio: made as f64 / uncached.mj_steps.max(1) as f64,
        wall_ratio: cached_s / uncached_s,
        identical: cached == uncached,
        entries: cache.len(),
    })
}
