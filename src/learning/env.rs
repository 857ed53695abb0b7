//! The stand-up task as an episodic environment (docs/learning.md, "Environment"): episodes start
//! from knocked-over states, one decision step executes one action (a primitive) through the
//! caller's `execute`, and the stand/run judgement of [`StandCriteria`] pays the rewards.
//!
//! Generic over the action type and its execution exactly like [`crate::search`], so a sequence
//! the search reports as a solution is a successful episode here and vice versa.

use std::collections::BTreeMap;
use std::sync::Arc;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::qlambda::{Environment, Transition};
use super::rbf::Dimension;
use crate::mujoco;
use crate::primitives::task::StandUpTask;
use crate::primitives::transitions::{Path, TransitionStore};
use crate::robot::gait::GaitParams;
use crate::robot::initial::{Divergences, InitialState, Knockdowns};
use crate::robot::knockdown::KnockdownParams;
use crate::robot::model::RobotModel;
use crate::robot::servo::ServoParams;
use crate::robot::sim::RobotSnapshot;
use crate::robot::stand::Achievement;
use crate::robot::{Motor, Posture, Robot};

/// One state variable the learner sees. Orientation comes from the ground normal in the torso
/// frame n (a unit vector: upright n = +z).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StateVar {
    /// Roll about the torso's long axis, atan2(n_y, n_z): 0 upright, −90° on the left side,
    /// +90° on the right, ±180° on the back. Periodic; centres on those four when the
    /// partition count is a multiple of 4.
    Roll,
    /// asin(n_x): −90° standing on the head, +90° on the tail.
    Pitch,
    NormalX,
    NormalY,
    NormalZ,
    /// The commanded target of a motor; centres on its −, 0, + positions with 3 partitions.
    Target(Motor),
    /// The measured joint angle of a motor, same range as its target.
    Angle(Motor),
}

/// A state variable and its number of RBF partitions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateDim {
    pub var: StateVar,
    pub partitions: usize,
}

/// The default state: orientation as roll (8, periodic) and pitch (5), plus the bend and twist
/// targets (3 each) — what decides how the next primitive acts (docs/learning.md).
pub fn default_state() -> Vec<StateDim> {
    let d = |var, partitions| StateDim { var, partitions };
    vec![
        d(StateVar::Roll, 8),
        d(StateVar::Pitch, 5),
        d(StateVar::Target(Motor::Bend), 3),
        d(StateVar::Target(Motor::Twist), 3),
    ]
}

impl StateDim {
    /// The RBF dimension: levels that mean something (classes, motor positions) sit on centres.
    pub fn dimension(&self, model: &RobotModel) -> Dimension {
        use std::f64::consts::{FRAC_PI_2, PI};
        let p = self.partitions;
        match self.var {
            StateVar::Roll => Dimension::centred_on(-PI, PI, p, true),
            StateVar::Pitch => Dimension::centred_on(-FRAC_PI_2, FRAC_PI_2, p, false),
            StateVar::NormalX | StateVar::NormalY | StateVar::NormalZ => {
                Dimension::centred_on(-1.0, 1.0, p, false)
            }
            StateVar::Target(m) | StateVar::Angle(m) => {
                let [lo, hi] = model.range[m.index()];
                Dimension::centred_on(lo, hi, p, false)
            }
        }
    }

    pub fn read(&self, robot: &Robot) -> f64 {
        let n = || robot.normal_in_torso();
        match self.var {
            StateVar::Roll => {
                let n = n();
                n.y.atan2(n.z)
            }
            StateVar::Pitch => n().x.clamp(-1.0, 1.0).asin(),
            StateVar::NormalX => n().x,
            StateVar::NormalY => n().y,
            StateVar::NormalZ => n().z,
            StateVar::Target(m) => robot.targets()[m.index()],
            StateVar::Angle(m) => robot.motor_angles()[m.index()],
        }
    }
}

/// A knocked-over state an episode can start from.
#[derive(Debug, Clone)]
pub struct StartState {
    /// Knockdown trial index (seed = `trial_seed(bank seed, trial)`).
    pub trial: u64,
    pub posture: Posture,
    pub state: RobotSnapshot,
}

/// How an episode picks its start from the bank.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StartSampling {
    /// Uniform over the bank: the knockdown's own distribution of resting postures.
    #[default]
    Knockdown,
    /// Uniform over the postures in the bank, then uniform within the posture.
    ByPosture,
}

/// Pre-simulated knocked-over states of one (head, ground): the toppled, settled outcomes of
/// knockdown trials `0..trials`, plus the canonical initial states (so every posture the
/// evaluation asks for also occurs in training), without duplicates, in trial order.
#[derive(Debug, Clone)]
pub struct StartBank {
    pub states: Vec<StartState>,
    /// The bank's states grouped by posture (indices into `states`).
    by_posture: BTreeMap<Posture, Vec<usize>>,
}

impl StartBank {
    pub fn build(
        model: &Arc<RobotModel>,
        servo: ServoParams,
        gait: &GaitParams,
        knockdown: &KnockdownParams,
        seed: u64,
        trials: u64,
        canonical: &BTreeMap<Posture, InitialState>,
    ) -> mujoco::Result<StartBank> {
        let mut knockdowns = Knockdowns::new(model, servo, gait, knockdown, seed);
        StartBank::from_knockdowns(&mut knockdowns, trials, canonical)
    }

    /// [`StartBank::build`] from trials `0..trials` of `knockdowns` (the same trials the
    /// canonical states came from, when they share a seed: those already run are not run again).
    pub fn from_knockdowns(
        knockdowns: &mut Knockdowns<'_>,
        trials: u64,
        canonical: &BTreeMap<Posture, InitialState>,
    ) -> mujoco::Result<StartBank> {
        let mut states = Vec::new();
        let mut divergences = Divergences::default();
        for trial in 0..trials {
            // A diverged knockdown did not come to rest (as in `canonical_initial_states`).
            let Some(end) = divergences.note(knockdowns.trial(trial)?.map_err(Clone::clone))?
            else {
                continue;
            };
            if end.outcome.settled && end.outcome.posture != Posture::Upright {
                states.push(StartState {
                    trial,
                    posture: end.outcome.posture,
                    state: end.state.clone(),
                });
            }
        }
        divergences.unless_all()?;
        for (&posture, initial) in canonical {
            if initial.trial >= trials {
                states.push(StartState {
                    trial: initial.trial,
                    posture,
                    state: initial.state.clone(),
                });
            }
        }
        Ok(StartBank::from_states(states))
    }

    /// A bank of given states, sorted by trial.
    pub fn from_states(mut states: Vec<StartState>) -> StartBank {
        states.sort_by_key(|s| s.trial);
        let mut by_posture: BTreeMap<Posture, Vec<usize>> = BTreeMap::new();
        for (i, s) in states.iter().enumerate() {
            by_posture.entry(s.posture).or_default().push(i);
        }
        StartBank { states, by_posture }
    }

    pub fn len(&self) -> usize {
        self.states.len()
    }
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Number of bank states per posture.
    pub fn counts(&self) -> BTreeMap<Posture, usize> {
        self.by_posture.iter().map(|(&p, v)| (p, v.len())).collect()
    }

    /// Picks a start; panics on an empty bank.
    pub fn sample(&self, sampling: StartSampling, rng: &mut ChaCha8Rng) -> &StartState {
        &self.states[self.sample_index(sampling, rng)]
    }

    /// Picks a start and returns its index in `states`; panics on an empty bank.
    pub fn sample_index(&self, sampling: StartSampling, rng: &mut ChaCha8Rng) -> usize {
        assert!(!self.is_empty(), "empty start bank");
        match sampling {
            StartSampling::Knockdown => rng.random_range(0..self.states.len()),
            StartSampling::ByPosture => {
                let group = self
                    .by_posture
                    .values()
                    .nth(rng.random_range(0..self.by_posture.len()))
                    .expect("non-empty");
                group[rng.random_range(0..group.len())]
            }
        }
    }
}

/// The paper's rewards.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Rewards {
    pub running: f64,
    pub standing: f64,
    pub failure: f64,
    pub otherwise: f64,
}

impl Default for Rewards {
    fn default() -> Self {
        Rewards {
            running: 150.0,
            standing: 100.0,
            failure: -1.0,
            otherwise: 0.0,
        }
    }
}

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ending {
    /// Stood and ran: success.
    Running,
    /// Stood, then fell while running.
    Standing,
    /// `max_steps` actions without standing.
    StepLimit,
    /// MuJoCo diverged or raised an error.
    SimFailure,
}

/// What the environment needs besides the robot: the task (whose `execute` has the search's
/// signature), what the learner observes and is rewarded, and when an episode fails.
pub struct TaskSpec<'a, A, E> {
    pub task: StandUpTask<'a, A, E>,
    pub state: &'a [StateDim],
    pub rewards: Rewards,
    /// Actions per episode before it fails.
    pub max_steps: usize,
}

/// One decision step as the benchmark replays it.
#[derive(Debug, Clone)]
pub(crate) struct Recorded {
    pub start: RobotSnapshot,
    pub action: usize,
}

/// A [`TransitionStore`] whose records carry what a learner with `state` observes, for the
/// learners, searches and replays of one experiment to share. A learner uses only a store made
/// for its own state features (see [`StandUpEnv::with_store`]).
pub fn observing_store(state: &[StateDim], budget: usize) -> TransitionStore {
    let dims = state.to_vec();
    TransitionStore::new(budget).observing(
        observer_name(state),
        Box::new(move |robot: &Robot| dims.iter().map(|d| d.read(robot)).collect()),
    )
}

fn observer_name(state: &[StateDim]) -> String {
    serde_json::to_string(state).expect("state features serialise")
}

/// One robot running stand-up episodes.
pub struct StandUpEnv<'s, 'a, 'c, A, E> {
    pub robot: Robot,
    spec: &'s TaskSpec<'a, A, E>,
    steps: usize,
    ending: Option<Ending>,
    /// With `Some`, each step records what it did (benchmark).
    pub(crate) record: Option<Vec<Recorded>>,
    store: Option<&'c TransitionStore>,
    /// The current episode's steps through the store.
    path: Option<Path<'c>>,
    /// The observation after the last step, when it came from the store.
    observation: Option<Vec<f64>>,
    /// mj_step calls that the store's records stood in for.
    reused_steps: u64,
}

impl<'s, 'a, 'c, A, E> StandUpEnv<'s, 'a, 'c, A, E>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    pub fn new(robot: Robot, spec: &'s TaskSpec<'a, A, E>) -> StandUpEnv<'s, 'a, 'c, A, E> {
        StandUpEnv {
            robot,
            spec,
            steps: 0,
            ending: None,
            record: None,
            store: None,
            path: None,
            observation: None,
            reused_steps: 0,
        }
    }

    /// Takes every decision step through `store` (see [`TransitionStore`]): steps already
    /// simulated from the same start with the same commanded targets, by this learner or
    /// any other user of the store, are restored instead of simulated. The store must be made
    /// by [`observing_store`] for this task's state features.
    pub fn with_store(mut self, store: &'c TransitionStore) -> Self {
        assert_eq!(
            store.observer_name(),
            Some(observer_name(self.spec.state).as_str()),
            "a learner's store must observe its state features (learning::observing_store)"
        );
        self.store = Some(store);
        self
    }

    /// Starts an episode at `start`.
    pub fn reset(&mut self, start: &RobotSnapshot) -> mujoco::Result<()> {
        self.steps = 0;
        self.ending = None;
        self.observation = None;
        self.robot.restore(start)?;
        if let Some(store) = self.store {
            self.path = Some(Path::new(store, &self.robot));
        }
        Ok(())
    }

    /// mj_step calls spent on this environment's episodes, counting those the store's records
    /// stood in for: what simulating every step would have cost, whatever the store held.
    pub fn simulated_steps(&self) -> u64 {
        self.robot.steps() + self.reused_steps
    }

    /// How the last episode ended (None while it runs).
    pub fn ending(&self) -> Option<Ending> {
        self.ending
    }

    fn end(&mut self, ending: Ending, reward: f64) -> Transition {
        self.ending = Some(ending);
        Transition {
            reward,
            terminal: true,
            success: ending == Ending::Running,
        }
    }

    /// One decision step ([`crate::primitives::decision_step`]), through the store when there is one: `None`
    /// achievement is a MuJoCo failure (divergence or error), which ends the episode.
    fn act_stored(&mut self, action: usize) -> mujoco::Result<Option<Achievement>> {
        self.observation = None;
        let path = match &mut self.path {
            Some(path) if self.record.is_none() => path,
            _ => {
                // Unstored (benchmark recording, or no store): the same decision step.
                let record = self.spec.task.step_unstored(&mut self.robot, action)?;
                return Ok(record.outcome.ok());
            }
        };
        let task = &self.spec.task;
        path.sync(&mut self.robot)?;
        let targets = task.targets(&self.robot, action);
        let reused = path.reused;
        let record = task.step_along(path, &mut self.robot, action, targets)?;
        self.reused_steps += path.reused - reused;
        match record.outcome {
            Ok(Achievement::Fallen) => {
                // The next step starts from here, and the learner observes it now.
                path.sync(&mut self.robot)?;
                self.observation = record.observation.clone();
                Ok(Some(Achievement::Fallen))
            }
            Ok(achieved) => Ok(Some(achieved)),
            Err(_) => Ok(None),
        }
    }

    fn observe_robot(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.spec.state.iter().map(|d| d.read(&self.robot)));
    }
}

impl<'s, 'a, 'c, A, E> Environment for StandUpEnv<'s, 'a, 'c, A, E>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    type Error = mujoco::Error;

    fn num_actions(&self) -> usize {
        self.spec.task.actions.len()
    }

    fn observe(&self, out: &mut Vec<f64>) {
        match &self.observation {
            Some(cached) => {
                out.clear();
                out.extend_from_slice(cached);
            }
            None => self.observe_robot(out),
        }
    }

    /// Rewards and endings (docs/learning.md): Running → `running`, ends (success); Standing
    /// but not running → `standing`, ends; a MuJoCo failure → `failure`, ends; otherwise the
    /// `max_steps`-th action → `failure`, ends; else `otherwise`, and the next action starts
    /// from the state right after this one (before the judge's settling).
    fn step(&mut self, action: usize) -> mujoco::Result<Transition> {
        let r = self.spec.rewards;
        let start = self.record.is_some().then(|| self.robot.snapshot());
        let result = self.act_stored(action);
        if let (Some(record), Some(start)) = (&mut self.record, start) {
            record.push(Recorded { start, action });
        }
        self.steps += 1;
        let Some(achieved) = result? else {
            return Ok(self.end(Ending::SimFailure, r.failure));
        };
        Ok(match achieved {
            Achievement::Running => self.end(Ending::Running, r.running),
            Achievement::Standing => self.end(Ending::Standing, r.standing),
            Achievement::Fallen if self.steps >= self.spec.max_steps => {
                self.end(Ending::StepLimit, r.failure)
            }
            Achievement::Fallen => Transition {
                reward: r.otherwise,
                terminal: false,
                success: false,
            },
        })
    }
}
