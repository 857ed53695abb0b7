//! Canonical initial positions: for each (head, ground) and each fallen class, the first
//! knockdown trial (in trial order from a fixed seed) that came to rest in that class. Its
//! settled state, with the gait targets the motors hold, is where every stand-up search starts.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::gait::GaitParams;
use super::knockdown::{KnockdownOutcome, KnockdownParams, knock_down, trial_seed};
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
    let mut found = BTreeMap::new();
    let mut divergences = Divergences::default();
    for trial in 0..max_trials {
        let mut robot = Robot::new(model.clone(), servo)?;
        let Some(outcome) = divergences.note(knock_down(
            &mut robot,
            gait,
            params,
            trial_seed(seed, trial),
        ))?
        else {
            continue;
        };
        if outcome.settled
            && outcome.posture != Posture::Upright
            && !found.contains_key(&outcome.posture)
        {
            found.insert(
                outcome.posture,
                InitialState {
                    trial,
                    outcome,
                    state: robot.snapshot(),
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
