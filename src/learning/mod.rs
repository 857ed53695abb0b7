//! Learning progress (paper, Section 4): Watkins Q(λ) over a normalized RBF network learns which
//! primitive to execute next, from knocked-over starts; a greedy evaluation over the canonical
//! initial positions says when a run reached 100% success. docs/learning.md has the protocol.
//!
//! Generic over the action type and its execution like [`crate::search`]: the vocabulary code
//! passes its primitives and its one execution path.

pub mod env;
pub mod qlambda;
pub mod rbf;

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::mujoco;
use crate::primitives::task::StandUpTask;
pub use crate::primitives::transitions::TransitionStore;
use crate::robot::initial::InitialState;
use crate::robot::knockdown::trial_seed;
use crate::robot::model::RobotModel;
use crate::robot::servo::ServoParams;
use crate::robot::{Head, Posture, Robot};
pub use env::{
    Ending, Rewards, StandUpEnv, StartBank, StartSampling, StartState, StateDim, StateVar,
    TaskSpec, default_state, observing_store,
};
pub use qlambda::{Environment, EpisodeStats, Mode, QLambda, QLambdaParams, Transition};
pub use rbf::{Dimension, RbfError, RbfNetwork, SparseFeatures};

/// The experiment's settings; defaults are the paper's where it gives them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearningParams {
    /// Independent learning runs.
    pub seeds: usize,
    /// Training episodes per run.
    pub episodes: usize,
    /// A greedy evaluation after every this many episodes (and before the first, and after the
    /// last); 0 = none.
    pub eval_every: usize,
    /// Actions per episode before it fails.
    pub max_steps: usize,
    /// Base seed; run r uses `trial_seed(seed, r)`.
    pub seed: u64,
    pub qlambda: QLambdaParams,
    pub state: Vec<StateDim>,
    pub rewards: Rewards,
    pub sampling: StartSampling,
    /// Run the seeds on rayon's pool. Results do not depend on it.
    pub parallel: bool,
}

impl Default for LearningParams {
    fn default() -> Self {
        LearningParams {
            seeds: 10,
            episodes: 150,
            eval_every: 5,
            max_steps: 10,
            seed: 1,
            qlambda: QLambdaParams::default(),
            state: default_state(),
            rewards: Rewards::default(),
            sampling: StartSampling::default(),
            parallel: true,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum LearningError {
    #[error(transparent)]
    Mujoco(#[from] mujoco::Error),
    #[error("state features: {0}")]
    Rbf(#[from] RbfError),
    #[error("learning needs {0}")]
    Empty(&'static str),
}

/// One (action set, head, ground) to learn on. The bank and the evaluation states are built
/// once per (head, ground) and shared by every action set.
pub struct LearningTask<'a, A, E> {
    pub model: &'a Arc<RobotModel>,
    pub servo: ServoParams,
    /// The actions and how they run; its `commands` key the transition cache, so actions that
    /// command the same targets share their steps (as the search mirrors them).
    pub task: StandUpTask<'a, A, E>,
    /// Where training episodes start.
    pub bank: &'a StartBank,
    /// The reachable initial positions: the greedy evaluation's starts.
    pub evaluation: &'a BTreeMap<Posture, InitialState>,
}

impl<'a, A, E> LearningTask<'a, A, E> {
    /// What the environment needs of this task: `params`' state features and rewards, and
    /// episodes that fail after `max_steps` actions.
    pub(crate) fn spec<'s>(
        &'s self,
        params: &'s LearningParams,
        max_steps: usize,
    ) -> TaskSpec<'s, A, &'s E> {
        TaskSpec {
            task: self.task.by_ref(),
            state: &params.state,
            rewards: params.rewards,
            max_steps,
        }
    }
}

/// The greedy policy from one initial position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GreedyRun {
    pub posture: Posture,
    pub actions: Vec<usize>,
    pub ending: Ending,
}

/// One greedy evaluation over all initial positions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Training episodes done before it.
    pub after_episodes: usize,
    /// Share of initial positions from which the greedy policy runs.
    pub success: f64,
    pub runs: Vec<GreedyRun>,
}

/// One seed's learning run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedRun {
    pub seed_index: usize,
    /// Per training episode.
    pub success: Vec<bool>,
    pub start: Vec<Posture>,
    pub ending: Vec<Ending>,
    pub actions: Vec<usize>,
    pub evaluations: Vec<Evaluation>,
    /// Training episodes before the first evaluation with 100% success.
    pub episodes_to_full_success: Option<usize>,
    pub mj_steps: u64,
}

/// mj_step calls of learning runs, as defined (every decision step simulated) and as simulated
/// (cache hits cost nothing), split into training and greedy evaluation episodes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct LearnSteps {
    pub training_as_defined: u64,
    pub training_simulated: u64,
    pub evaluation_as_defined: u64,
    pub evaluation_simulated: u64,
}

impl LearnSteps {
    fn add(&mut self, o: &LearnSteps) {
        self.training_as_defined += o.training_as_defined;
        self.training_simulated += o.training_simulated;
        self.evaluation_as_defined += o.evaluation_as_defined;
        self.evaluation_simulated += o.evaluation_simulated;
    }
}

/// What `learn` reports for one (vocabulary, head, ground).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearningResult {
    pub vocabulary: String,
    pub head: Head,
    pub ground: String,
    pub seeds: usize,
    pub episodes: usize,
    pub eval_every: usize,
    pub initial_positions: Vec<Posture>,
    /// Training starts in the bank, per posture.
    pub bank: BTreeMap<Posture, usize>,
    pub episodes_to_full_success: Vec<Option<usize>>,
    /// Mean over seeds, a seed that never got there counting `episodes + 1`.
    pub mean_episodes_to_full_success: f64,
    /// Share of seeds whose training episode i succeeded (ε-greedy, learning).
    pub success_curve: Vec<f64>,
    /// Standard deviation over seeds of that success (population, i.e. √(p(1−p))).
    pub success_std: Vec<f64>,
    /// Mean of `success_curve`.
    pub auc: f64,
    /// Training episodes before each greedy evaluation.
    pub eval_episodes: Vec<usize>,
    /// Mean, min and max over seeds of the greedy success share at each evaluation.
    pub eval_curve: Vec<f64>,
    pub eval_min: Vec<f64>,
    pub eval_max: Vec<f64>,
    /// Training episodes that ended in each way, over all seeds.
    pub endings: BTreeMap<String, usize>,
    pub mj_steps: u64,
    pub runs: Vec<SeedRun>,
}

impl LearningResult {
    /// Table 2's Learning Progress orders by this, smaller first: mean episodes to full
    /// success (never = episodes + 1), then the larger success-curve AUC.
    pub fn rank_key(&self) -> (f64, f64) {
        (self.mean_episodes_to_full_success, -self.auc)
    }
}

/// Ranks (1 = best) for Learning Progress; equal keys share a rank ("1224").
pub fn rank_learning_progress(results: &[LearningResult]) -> Vec<usize> {
    let keys: Vec<(f64, f64)> = results.iter().map(LearningResult::rank_key).collect();
    keys.iter()
        .map(|k| 1 + keys.iter().filter(|o| o < &k).count())
        .collect()
}

/// The generators of run `r`: exploration, and the (independent) choice of start states, so
/// that every action set learning with the same seed meets the same sequence of starts.
fn generators(base: u64, r: usize) -> (ChaCha8Rng, ChaCha8Rng) {
    let seed = trial_seed(base, r as u64);
    let explore = ChaCha8Rng::seed_from_u64(seed);
    let mut starts = ChaCha8Rng::seed_from_u64(seed);
    starts.set_stream(1);
    (explore, starts)
}

fn check<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
) -> Result<(), LearningError> {
    if task.task.actions.is_empty() {
        return Err(LearningError::Empty("at least one action"));
    }
    if task.bank.is_empty() {
        return Err(LearningError::Empty("a non-empty start bank"));
    }
    if params.eval_every > 0 && task.evaluation.is_empty() {
        return Err(LearningError::Empty(
            "at least one initial position to evaluate on",
        ));
    }
    if params.max_steps == 0 {
        return Err(LearningError::Empty("max_steps ≥ 1"));
    }
    Ok(())
}

/// Called after each training episode with its wall time and its recorded decision steps (the
/// benchmark's replay, [`crate::bench::learning_speed`]).
pub(crate) type EpisodeHook<'h> =
    &'h mut dyn FnMut(f64, Vec<env::Recorded>) -> Result<(), LearningError>;

pub(crate) fn run_seed_inner<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    r: usize,
    mut hook: Option<EpisodeHook<'_>>,
    store: Option<&TransitionStore>,
) -> Result<(SeedRun, LearnSteps), LearningError>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    check(task, params)?;
    let dims = params.state.iter().map(|d| d.dimension(task.model));
    let rbf = RbfNetwork::new(dims.collect())?;
    let spec = task.spec(params, params.max_steps);
    let robot = Robot::new(task.model.clone(), task.servo)?;
    let steps0 = robot.steps();
    let mut env = StandUpEnv::new(robot, &spec);
    if let Some(store) = store {
        env = env.with_store(store);
    }
    if hook.is_some() {
        env.record = Some(Vec::new());
    }
    let mut q = QLambda::new(rbf, task.task.actions.len(), params.qlambda);
    let (mut explore, mut starts) = generators(params.seed, r);
    let n = params.episodes;
    let mut run = SeedRun {
        seed_index: r,
        success: Vec::with_capacity(n),
        start: Vec::with_capacity(n),
        ending: Vec::with_capacity(n),
        actions: Vec::with_capacity(n),
        evaluations: Vec::new(),
        episodes_to_full_success: None,
        mj_steps: 0,
    };
    let evaluate_after = |done: usize| {
        params.eval_every > 0 && (done.is_multiple_of(params.eval_every) || done == n)
    };
    // (as defined, simulated) mj_step calls of the evaluations so far.
    let mut evaluation = (0, 0);
    for done in 0..=n {
        if evaluate_after(done) {
            let before = (env.simulated_steps(), env.robot.steps());
            let mut runs = Vec::with_capacity(task.evaluation.len());
            for (&posture, initial) in task.evaluation.iter() {
                env.reset(&initial.state)?;
                let stats = q.run_episode(&mut env, Mode::Greedy, &mut explore)?;
                runs.push(GreedyRun {
                    posture,
                    actions: stats.actions,
                    ending: env.ending().expect("episode ended"),
                });
            }
            let solved = runs.iter().filter(|g| g.ending == Ending::Running).count();
            if solved == runs.len() && run.episodes_to_full_success.is_none() {
                run.episodes_to_full_success = Some(done);
            }
            run.evaluations.push(Evaluation {
                after_episodes: done,
                success: solved as f64 / runs.len() as f64,
                runs,
            });
            evaluation.0 += env.simulated_steps() - before.0;
            evaluation.1 += env.robot.steps() - before.1;
        }
        if done == n {
            break;
        }
        let clock = Instant::now();
        let index = task.bank.sample_index(params.sampling, &mut starts);
        let start = &task.bank.states[index];
        env.reset(&start.state)?;
        let stats = q.run_episode(&mut env, Mode::Learn, &mut explore)?;
        if let Some(hook) = &mut hook {
            let seconds = clock.elapsed().as_secs_f64();
            hook(seconds, env.record.replace(Vec::new()).unwrap_or_default())?;
        }
        run.success.push(stats.success);
        run.start.push(start.posture);
        run.ending.push(env.ending().expect("episode ended"));
        run.actions.push(stats.steps);
    }
    run.mj_steps = env.simulated_steps() - steps0;
    let steps = LearnSteps {
        training_as_defined: run.mj_steps - evaluation.0,
        training_simulated: env.robot.steps() - steps0 - evaluation.1,
        evaluation_as_defined: evaluation.0,
        evaluation_simulated: evaluation.1,
    };
    Ok((run, steps))
}

/// One seed's run: its generators derive from (params.seed, r) alone.
pub fn run_seed<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    r: usize,
) -> Result<SeedRun, LearningError>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    let store = observing_store(&params.state, TransitionStore::DEFAULT_BUDGET);
    run_seed_inner(task, params, r, None, Some(&store)).map(|(run, _)| run)
}

/// `params.seeds` independent runs and their summary. The runs share one
/// [`TransitionStore`], which changes how much is simulated, never what comes out.
pub fn learn<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    vocabulary: &str,
) -> Result<LearningResult, LearningError>
where
    A: Sync,
    E: Fn(&mut Robot, &A) -> mujoco::Result<()> + Sync,
{
    let store = observing_store(&params.state, TransitionStore::DEFAULT_BUDGET);
    learn_with(task, params, vocabulary, Some(&store))
}

/// [`learn`] with a given store (made by [`observing_store`] for `params.state`), or none
/// (every step simulated).
pub fn learn_with<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    vocabulary: &str,
    cache: Option<&TransitionStore>,
) -> Result<LearningResult, LearningError>
where
    A: Sync,
    E: Fn(&mut Robot, &A) -> mujoco::Result<()> + Sync,
{
    learn_counted(task, params, vocabulary, cache).map(|(result, _)| result)
}

/// [`learn_with`], also returning the mj_step calls per kind of episode. With
/// `params.parallel` the seeds are tasks on the current rayon pool (idle threads take them).
pub fn learn_counted<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    vocabulary: &str,
    cache: Option<&TransitionStore>,
) -> Result<(LearningResult, LearnSteps), LearningError>
where
    A: Sync,
    E: Fn(&mut Robot, &A) -> mujoco::Result<()> + Sync,
{
    check(task, params)?;
    if params.seeds == 0 {
        return Err(LearningError::Empty("at least one seed"));
    }
    // Collected in seed order, the first error in seed order reported: the same as a
    // sequential run whatever the threads did.
    let results: Vec<Result<(SeedRun, LearnSteps), LearningError>> = if params.parallel {
        (0..params.seeds)
            .into_par_iter()
            .with_max_len(1)
            .map(|r| run_seed_inner(task, params, r, None, cache))
            .collect()
    } else {
        (0..params.seeds)
            .map(|r| run_seed_inner(task, params, r, None, cache))
            .collect()
    };
    let mut runs = Vec::with_capacity(results.len());
    let mut steps = LearnSteps::default();
    for result in results {
        let (run, s) = result?;
        steps.add(&s);
        runs.push(run);
    }
    Ok((summarise(task, params, vocabulary, runs), steps))
}

fn summarise<A, E>(
    task: &LearningTask<'_, A, E>,
    params: &LearningParams,
    vocabulary: &str,
    runs: Vec<SeedRun>,
) -> LearningResult {
    let seeds = runs.len() as f64;
    let n = params.episodes;
    let mut success_curve = Vec::with_capacity(n);
    let mut success_std = Vec::with_capacity(n);
    for i in 0..n {
        let p = runs.iter().filter(|r| r.success[i]).count() as f64 / seeds;
        success_curve.push(p);
        success_std.push((p * (1.0 - p)).sqrt());
    }
    let auc = if n == 0 {
        0.0
    } else {
        success_curve.iter().sum::<f64>() / n as f64
    };
    let evals = runs[0].evaluations.len();
    let eval_episodes = runs[0]
        .evaluations
        .iter()
        .map(|e| e.after_episodes)
        .collect();
    let at = |k: usize| runs.iter().map(move |r| r.evaluations[k].success);
    let eval_curve = (0..evals).map(|k| at(k).sum::<f64>() / seeds).collect();
    let eval_min = (0..evals).map(|k| at(k).fold(1.0, f64::min)).collect();
    let eval_max = (0..evals).map(|k| at(k).fold(0.0, f64::max)).collect();
    let episodes_to_full_success: Vec<Option<usize>> =
        runs.iter().map(|r| r.episodes_to_full_success).collect();
    let mean_episodes_to_full_success = episodes_to_full_success
        .iter()
        .map(|e| e.unwrap_or(n + 1) as f64)
        .sum::<f64>()
        / seeds;
    let mut endings = BTreeMap::new();
    for e in runs.iter().flat_map(|r| &r.ending) {
        let name = serde_json::to_value(e)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        *endings.entry(name).or_insert(0) += 1;
    }
    LearningResult {
        vocabulary: vocabulary.to_owned(),
        head: task.model.head,
        ground: task.model.ground.name(),
        seeds: runs.len(),
        episodes: n,
        eval_every: params.eval_every,
        initial_positions: task.evaluation.keys().copied().collect(),
        bank: task.bank.counts(),
        episodes_to_full_success,
        mean_episodes_to_full_success,
        success_curve,
        success_std,
        auc,
        eval_episodes,
        eval_curve,
        eval_min,
        eval_max,
        endings,
        mj_steps: runs.iter().map(|r| r.mj_steps).sum(),
        runs,
    }
}

#[cfg(test)]
mod tests;
