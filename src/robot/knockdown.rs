//! Knockdown: a running robot is toppled by a random push on its head; once it has settled,
//! the resting posture is classified. This produces the paper's initial positions.
//!
//! One trial (docs/knockdown.md): the robot settles at its spawn pose, runs the gait for a random
//! time, receives a push of random direction and magnitude at the head's centre of mass, and keeps
//! running until its torso tilts past `fall_tilt_deg`; from then on the motors hold the targets
//! the gait had at that moment (a stand-up sequence starts from them). It then settles with
//! those targets until it is still, and the posture is classified.

use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::gait::{GaitParams, SETTLE_S};
use super::model::RobotModel;
use super::servo::ServoParams;
use super::{MotorTargets, Posture, Robot};
use crate::mujoco;

/// The push distribution and the settling rules.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnockdownParams {
    /// Running time before the push, s: uniform in [lo, hi].
    pub run_before_push_s: [f64; 2],
    /// Push magnitude, N: uniform in [lo, hi].
    pub force_n: [f64; 2],
    /// Push duration, s.
    pub push_duration_s: f64,
    /// Push elevation above the ground plane, degrees: uniform in [lo, hi]. The azimuth is
    /// uniform over the full circle in the robot's heading frame.
    pub elevation_deg: [f64; 2],
    /// Torso tilt from the ground normal at which the motors stop following the gait, degrees.
    pub fall_tilt_deg: f64,
    /// Longest time the motors keep following the gait after the push, s.
    pub max_run_after_push_s: f64,
    /// Longest settling time, s.
    pub max_settle_s: f64,
    /// Still means root speed below these for `still_for_s`: m/s and rad/s.
    pub still_speed: [f64; 2],
    pub still_for_s: f64,
}

impl Default for KnockdownParams {
    fn default() -> Self {
        KnockdownParams {
            run_before_push_s: [1.0, 2.0],
            force_n: [20.0, 80.0],
            push_duration_s: 0.1,
            elevation_deg: [-30.0, 30.0],
            fall_tilt_deg: 45.0,
            max_run_after_push_s: 1.0,
            max_settle_s: 4.0,
            still_speed: [0.01, 0.05],
            still_for_s: 0.3,
        }
    }
}

/// The push one trial applied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Push {
    /// Gait time at which the push began, s.
    pub at_s: f64,
    pub magnitude_n: f64,
    /// Direction in the robot's heading frame: 0° = forward, 90° = left.
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    /// The force in world coordinates, N.
    pub force: [f64; 3],
}

/// What one knockdown trial produced. The robot is left at rest in that posture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KnockdownOutcome {
    pub posture: Posture,
    pub push: Push,
    /// The targets the motors hold from the fall on (the gait's at that moment).
    pub held_targets: MotorTargets,
    /// The robot came to rest within `max_settle_s`.
    pub settled: bool,
}

/// A per-trial seed from the base seed, so trials are independent of order and thread.
pub fn trial_seed(seed: u64, trial: u64) -> u64 {
    // SplitMix64 finaliser over the pair.
    let mut z = seed
        ^ trial
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn uniform(rng: &mut impl Rng, [lo, hi]: [f64; 2]) -> f64 {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

/// Runs one knockdown trial on a freshly spawned robot.
pub fn knock_down(
    robot: &mut Robot,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
) -> mujoco::Result<KnockdownOutcome> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let run_s = uniform(&mut rng, params.run_before_push_s);
    let magnitude_n = uniform(&mut rng, params.force_n);
    let azimuth_deg: f64 = rng.random_range(0.0..360.0);
    let elevation_deg = uniform(&mut rng, params.elevation_deg);

    robot.advance(SETTLE_S)?;
    let t0 = robot.time();
    let gait_time = |r: &Robot| r.time() - t0;
    for _ in 0..robot.ticks_for(run_s) {
        robot.set_targets(gait.targets(gait_time(robot)));
        robot.tick()?;
    }

    // The push direction lives in the heading frame (forward, left, ground normal).
    let normal = robot.model().ground.normal();
    let heading = robot.torso_frame().column(0).into_owned();
    let forward = (heading - normal * heading.dot(&normal)).normalize();
    let left = normal.cross(&forward);
    let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
    let direction: Vector3<f64> =
        (forward * az.cos() + left * az.sin()) * el.cos() + normal * el.sin();
    let force = direction * magnitude_n;
    let push = Push {
        at_s: gait_time(robot),
        magnitude_n,
        azimuth_deg,
        elevation_deg,
        force: [force.x, force.y, force.z],
    };

    let push_ticks = robot.ticks_for(params.push_duration_s);
    let cos_fall = params.fall_tilt_deg.to_radians().cos();
    let mut fallen = false;
    for tick in 0..robot.ticks_for(params.max_run_after_push_s).max(push_ticks) {
        if tick < push_ticks {
            robot.push_head(force);
        } else {
            robot.clear_push();
        }
        if robot.normal_in_torso().z < cos_fall {
            fallen = true;
        }
        if !fallen {
            robot.set_targets(gait.targets(gait_time(robot)));
        }
        robot.tick()?;
        if fallen && tick >= push_ticks {
            break;
        }
    }
    robot.clear_push();
    let held_targets = robot.targets();

    let still_ticks = robot.ticks_for(params.still_for_s);
    let mut still = 0;
    let mut settled = false;
    for _ in 0..robot.ticks_for(params.max_settle_s) {
        robot.tick()?;
        let (v, w) = robot.root_speed();
        still = if v < params.still_speed[0] && w < params.still_speed[1] {
            still + 1
        } else {
            0
        };
        if still >= still_ticks {
            settled = true;
            break;
        }
    }
    Ok(KnockdownOutcome {
        posture: robot.posture(),
        push,
        held_targets,
        settled,
    })
}

/// Counts of resting postures over many trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    pub trials: u64,
    pub counts: BTreeMap<Posture, u64>,
    /// Trials that had not come to rest within the settling time (still classified).
    pub unsettled: u64,
}

impl Histogram {
    pub fn count(&self, posture: Posture) -> u64 {
        self.counts.get(&posture).copied().unwrap_or(0)
    }
    /// Trials that ended in one of the fallen postures.
    pub fn toppled(&self) -> u64 {
        Posture::FALLEN.iter().map(|&p| self.count(p)).sum()
    }
}

/// Runs `trials` seeded trials, trial `i` with [`trial_seed`]`(seed, i)`.
pub fn histogram(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    gait: &GaitParams,
    params: &KnockdownParams,
    trials: u64,
    seed: u64,
) -> mujoco::Result<Histogram> {
    let mut counts: BTreeMap<Posture, u64> = Posture::ALL.iter().map(|&p| (p, 0)).collect();
    let mut unsettled = 0;
    for trial in 0..trials {
        let mut robot = Robot::new(model.clone(), servo)?;
        let outcome = knock_down(&mut robot, gait, params, trial_seed(seed, trial))?;
        *counts.entry(outcome.posture).or_default() += 1;
        unsettled += u64::from(!outcome.settled);
    }
    Ok(Histogram {
        trials,
        counts,
        unsettled,
    })
}
