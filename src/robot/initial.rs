//! Canonical initial positions: for each (head, ground) and each fallen class, the first
//! knockdown trial (in trial order from a fixed seed) that came to rest in that class. Its
//! settled state, with the gait targets the motors hold, is where every stand-up search starts.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::gait::GaitParams;
use super::knockdown::{KnockdownOutcome, KnockdownParams, RunUp, knock_down_seeded, trial_seed};
use super::model::RobotModel;
use super::servo::ServoParams;
use super::sim::RobotSnapshot;
use super::{Posture, Robot};
use crate::mujoco;

/// One canonical initial state.
#[derive(Debug, Clone)]
pub struct InitialState {
    /// Index of the knockdown trial that produced it (seed = `trial_seed(seed, trial)`).
    pub trial: u64,
    pub outcome: KnockdownOutcome,
    pub state: RobotSnapshot,
}

/// The initial states found for the fallen classes within `max_trials` trials. A class missing
/// from the map was not reached: the head cannot (or practically does not) come to rest there.
/// Only trials that came to rest count; a trial whose simulation diverges (seen on 30° slopes,
/// where a toppled round-headed robot can roll downhill until the contacts blow up) did not
/// come to rest and gives no state. If every trial diverges the model is broken rather than
/// the trials unlucky, and the first divergence is the error.
pub fn canonical_initial_states(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
    max_trials: u64,
) -> mujoco::Result<BTreeMap<Posture, InitialState>> {
    canonical_from(
        &mut Knockdowns::new(model, servo, gait, params, seed),
        max_trials,
    )
}

/// [`canonical_initial_states`] drawing on `trials` (which keeps every trial it ran).
pub fn canonical_from(
    trials: &mut Knockdowns<'_>,
    max_trials: u64,
) -> mujoco::Result<BTreeMap<Posture, InitialState>> {
    let mut found = BTreeMap::new();
    let mut divergences = Divergences::default();
    for trial in 0..max_trials {
        let Some(end) = divergences.note(trials.trial(trial)?.map_err(Clone::clone))? else {
            continue;
        };
        let outcome = end.outcome;
        if outcome.settled
            && outcome.posture != Posture::Upright
            && !found.contains_key(&outcome.posture)
        {
            found.insert(
                outcome.posture,
                InitialState {
                    trial,
                    outcome,
                    state: end.state.clone(),
                },
            );
            if found.len() == Posture::FALLEN.len() {
                break;
            }
        }
    }
    divergences.unless_all()?;
    Ok(found)
}

/// Where one knockdown trial came to rest.
#[derive(Debug, Clone)]
pub struct TrialEnd {
    pub outcome: KnockdownOutcome,
    pub state: RobotSnapshot,
}

/// The knockdown trials `0, 1, …` of one model and seed (trial i pushes with
/// `trial_seed(seed, i)`), each simulated at most once and from the shared [`RunUp`]: the
/// canonical initial states and the learner's start bank draw on the same trials.
pub struct Knockdowns<'a> {
    model: &'a Arc<RobotModel>,
    servo: ServoParams,
    gait: &'a GaitParams,
    params: &'a KnockdownParams,
    seed: u64,
    /// Recorded on first use; `Some(None)` if the undisturbed gait itself diverged.
    run_up: Option<Option<RunUp>>,
    /// Per trial index: its end, or its divergence.
    ends: Vec<Option<Result<TrialEnd, mujoco::Error>>>,
}

impl<'a> Knockdowns<'a> {
    pub fn new(
        model: &'a Arc<RobotModel>,
        servo: ServoParams,
        gait: &'a GaitParams,
        params: &'a KnockdownParams,
        seed: u64,
    ) -> Knockdowns<'a> {
        Knockdowns {
            model,
            servo,
            gait,
            params,
            seed,
            run_up: None,
            ends: Vec::new(),
        }
    }

    /// Trial `i`'s end, simulating it if it has not run yet; a divergence is the inner error
    /// (the trial never came to rest), other failures the outer one.
    pub fn trial(&mut self, i: u64) -> mujoco::Result<Result<&TrialEnd, &mujoco::Error>> {
        let index = usize::try_from(i).expect("trial index fits in memory");
        if self.ends.len() <= index {
            self.ends.resize_with(index + 1, || None);
        }
        if self.ends[index].is_none() {
            if self.run_up.is_none() {
                let mut robot = Robot::new(self.model.clone(), self.servo)?;
                self.run_up = Some(match RunUp::record(&mut robot, self.gait, self.params) {
                    Ok(run_up) => Some(run_up),
                    Err(mujoco::Error::Diverged { .. }) => None,
                    Err(e) => return Err(e),
                });
            }
            let run_up = self.run_up.as_ref().and_then(Option::as_ref);
            let mut robot = Robot::new(self.model.clone(), self.servo)?;
            let seed = trial_seed(self.seed, i);
            let end = match knock_down_seeded(&mut robot, run_up, self.gait, self.params, seed) {
                Ok(outcome) => Ok(TrialEnd {
                    outcome,
                    state: robot.snapshot(),
                }),
                Err(e @ mujoco::Error::Diverged { .. }) => Err(e),
                Err(e) => return Err(e),
            };
            self.ends[index] = Some(end);
        }
        Ok(self.ends[index].as_ref().expect("just run").as_ref())
    }
}

/// Knockdown trials that diverged, among those run: one is a trial that never came to rest;
/// all of them is an error (the first one).
#[derive(Debug, Default)]
pub struct Divergences {
    completed: u64,
    first: Option<mujoco::Error>,
}

impl Divergences {
    /// The trial's outcome, `None` for a divergence; other errors pass through.
    pub fn note<T>(&mut self, result: mujoco::Result<T>) -> mujoco::Result<Option<T>> {
        match result {
            Ok(outcome) => {
                self.completed += 1;
                Ok(Some(outcome))
            }
            Err(e @ mujoco::Error::Diverged { .. }) => {
                self.first.get_or_insert(e);
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// Err with the first divergence if no trial completed.
    pub fn unless_all(self) -> mujoco::Result<()> {
        match self.first {
            Some(e) if self.completed == 0 => Err(e),
            _ => Ok(()),
        }
    }
}
