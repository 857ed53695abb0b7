//! The running gait: one sinusoid per motor, no stance/flight distinction (as in the paper).
//! target_i(t) = offset_i + amplitude_i · sin(2π f_i t + phase_i), clamped to the motor's range.

use serde::{Deserialize, Serialize};

use super::{MOTORS, MotorTargets};

/// One motor's sinusoid. Angles in degrees, as people write them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    pub amplitude_deg: f64,
    pub frequency_hz: f64,
    pub offset_deg: f64,
    pub phase_deg: f64,
}

impl Sinusoid {
    pub fn at(&self, t: f64) -> f64 {
        let phase = std::f64::consts::TAU * self.frequency_hz * t + self.phase_deg.to_radians();
        (self.offset_deg + self.amplitude_deg * phase.sin()).to_radians()
    }
}

/// The six sinusoids, named by motor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitParams {
    pub front_left: Sinusoid,
    pub front_right: Sinusoid,
    pub hind_left: Sinusoid,
    pub hind_right: Sinusoid,
    pub bend: Sinusoid,
    pub twist: Sinusoid,
}

impl GaitParams {
    /// The gait of `experiments/gait.yaml`, compiled in.
    pub fn builtin() -> GaitParams {
        serde_saphyr::from_str(include_str!("../../experiments/gait.yaml"))
            .expect("experiments/gait.yaml is valid")
    }

    pub fn sinusoids(&self) -> [&Sinusoid; 6] {
        [
            &self.front_left,
            &self.front_right,
            &self.hind_left,
            &self.hind_right,
            &self.bend,
            &self.twist,
        ]
    }

    /// Motor targets at gait time `t` (s).
    pub fn targets(&self, t: f64) -> MotorTargets {
        let s = self.sinusoids();
        MOTORS.map(|m| s[m.index()].at(t))
    }
}

/// What a gait run measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GaitReport {
    /// Forward distance of the centre of mass along the robot's initial heading, m.
    pub distance_m: f64,
    pub speed_mps: f64,
    pub body_lengths_per_s: f64,
    /// The robot left the Upright posture at some control tick.
    pub fell: bool,
    /// Time of the first fall, s.
    pub fell_at_s: Option<f64>,
}

/// Runs the gait on a robot standing at its spawn pose for `seconds`.
///
/// The robot first settles for [`SETTLE_S`] with motors at mid; then the gait starts at its own
/// time zero. Distance is measured along the ground's projection of the initial heading.
pub fn run_gait(
    robot: &mut super::Robot,
    gait: &GaitParams,
    seconds: f64,
) -> crate::mujoco::Result<GaitReport> {
    robot.advance(SETTLE_S)?;
    let heading = robot.torso_frame().column(0).into_owned();
    let normal = robot.model().ground.normal();
    let forward = (heading - normal * heading.dot(&normal)).normalize();
    let start = robot.com();
    let t0 = robot.time();
    let mut fell_at_s = None;
    for _ in 0..robot.ticks_for(seconds) {
        robot.set_targets(gait.targets(robot.time() - t0));
        robot.tick()?;
        if fell_at_s.is_none() && robot.posture() != super::Posture::Upright {
            fell_at_s = Some(robot.time() - t0);
        }
    }
    let elapsed = robot.time() - t0;
    let distance_m = (robot.com() - start).dot(&forward);
    let speed_mps = distance_m / elapsed;
    Ok(GaitReport {
        distance_m,
        speed_mps,
        body_lengths_per_s: speed_mps / robot.model().body_length,
        fell: fell_at_s.is_some(),
        fell_at_s,
    })
}

/// Settling time at the spawn pose before a gait starts, s.
pub const SETTLE_S: f64 = 0.5;
