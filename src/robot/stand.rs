//! The "standing" and "running" events: what makes a stand-up sequence a solution, and what the
//! learner's rewards of 100 (standing) and 150 (running) are paid for (docs/standing.md).

use serde::{Deserialize, Serialize};

use super::gait::GaitParams;
use super::{Posture, Robot};
use crate::mujoco;

/// Thresholds of the two events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StandCriteria {
    /// Longest extra time the last posture is held before "standing" is judged, s (landing
    /// bounces). The settling ends earlier once the robot is still (`still_for_s`).
    pub settle_s: f64,
    /// Still for this long (counting the end of the hold) ends the settling, s; at most 32
    /// control ticks (the robot remembers that much of its motion).
    pub still_for_s: f64,
    /// Still means the root body's speed below these (m/s, rad/s) and the servos at their
    /// targets; `[0, 0]` never counts as still, so the settling always lasts `settle_s`.
    pub still_speed: [f64; 2],
    /// Largest tilt of the torso's up axis from the ground normal, degrees.
    pub max_tilt_deg: f64,
    /// Lowest torso-centre height above the ground, m (standing with legs at mid: 0.108 m).
    pub min_height_m: f64,
    /// Running time with the gait switched on, s.
    pub run_s: f64,
    /// While running, the torso must stay within this tilt, degrees (legs and even the head may
    /// touch the ground while bounding; a fall is judged by the tilt alone).
    pub run_max_tilt_deg: f64,
}

impl Default for StandCriteria {
    fn default() -> Self {
        StandCriteria {
            settle_s: 1.0,
            still_for_s: 0.1,
            still_speed: [0.01, 0.05],
            max_tilt_deg: 30.0,
            min_height_m: 0.07,
            run_s: 2.0,
            run_max_tilt_deg: 45.0,
        }
    }
}

/// How far a stand-up attempt got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Achievement {
    Fallen,
    /// On its feet and nothing else touching the ground.
    Standing,
    /// Standing, and then the gait ran for `run_s` without a fall.
    Running,
}

impl StandCriteria {
    /// Standing now: upright within `max_tilt_deg`, torso at least `min_height_m` high, and
    /// only feet touching the ground.
    pub fn is_standing(&self, robot: &Robot) -> bool {
        let n = robot.normal_in_torso();
        robot.posture() == Posture::Upright
            && n.z >= self.max_tilt_deg.to_radians().cos()
            && robot.torso_height() >= self.min_height_m
            && !robot.body_touches_ground()
    }

    /// Holds the current targets until the robot is still or `settle_s` has passed, judges
    /// standing, and if standing runs the gait for `run_s`. Changes the robot's state: callers
    /// that continue from the earlier state restore a snapshot.
    pub fn judge(&self, robot: &mut Robot, gait: &GaitParams) -> mujoco::Result<Achievement> {
        // Cheap rejection first: a robot not even roughly upright will not be standing in 1 s.
        if robot.posture() != Posture::Upright {
            return Ok(Achievement::Fallen);
        }
        let still_ticks = robot.ticks_for(self.still_for_s) as usize;
        for _ in 0..robot.ticks_for(self.settle_s) {
            if robot.is_still(still_ticks, self.still_speed) {
                break;
            }
            robot.tick()?;
            // Tipping over while settling is a fall, as it is while running.
            if robot.posture() != Posture::Upright {
                return Ok(Achievement::Fallen);
            }
        }
        if !self.is_standing(robot) {
            return Ok(Achievement::Fallen);
        }
        let cos_run = self.run_max_tilt_deg.to_radians().cos();
        let t0 = robot.time();
        for _ in 0..robot.ticks_for(self.run_s) {
            robot.set_targets(gait.targets(robot.time() - t0));
            robot.tick()?;
            if robot.posture() != Posture::Upright || robot.normal_in_torso().z < cos_run {
                return Ok(Achievement::Standing);
            }
        }
        Ok(Achievement::Running)
    }
}
