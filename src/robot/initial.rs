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
/// Only trials that came to rest count.
pub fn canonical_initial_states(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
    max_trials: u64,
) -> mujoco::Result<BTreeMap<Posture, InitialState>> {
    let mut found = BTreeMap::new();
    for trial in 0..max_trials {
        let mut robot = Robot::new(model.clone(), servo)?;
        let outcome = knock_down(&mut robot, gait, params, trial_seed(seed, trial))?;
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
    Ok(found)
}
