//! One simulated MiniDog6M: MuJoCo data, the servo state, and the control clock.
//!
//! Everything advances in whole control ticks (10 ms by default): the servo setpoints move,
//! `ctrl` is written, and the physics takes `steps_per_tick` steps, each checked for divergence.
//! A [`RobotSnapshot`] holds the physics state *and* the servo state, so restoring one and
//! replaying gives a bitwise-identical trajectory.

use std::sync::Arc;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::model::RobotModel;
use super::posture::{Posture, torso_frame};
use super::rest::RecentMotion;
use super::servo::{ServoParams, Servos};
use super::{MOTORS, Motor, MotorTargets};
use crate::mujoco::{self, Data, Snapshot};

pub struct Robot {
    model: Arc<RobotModel>,
    data: Data,
    servos: Servos,
    params: ServoParams,
    steps_per_tick: usize,
    ticks: u64,
    motion: RecentMotion,
    /// mj_step calls made by this robot, for benchmarks and cost estimates.
    steps: u64,
    /// Most mj_step calls this robot may make ([`Robot::limit_steps`]).
    step_limit: Option<u64>,
}

/// Physics and servo state; restores bitwise.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSnapshot {
    physics: Snapshot,
    servos: Servos,
    ticks: u64,
    motion: RecentMotion,
}

impl RobotSnapshot {
    /// Every value as bits: two snapshots restore the same state exactly when these are equal
    /// (`==` on the floats would equate 0.0 with -0.0).
    pub fn bits(&self) -> Vec<u64> {
        let mut out: Vec<u64> = self
            .physics
            .as_slice()
            .iter()
            .map(|v| v.to_bits())
            .collect();
        for targets in [self.servos.target, self.servos.setpoint] {
            out.extend(targets.map(f64::to_bits));
        }
        out.push(self.ticks);
        self.motion.push_bits(&mut out);
        out
    }

    /// sha256 of [`RobotSnapshot::bits`] (little-endian), hex: names a state exactly.
    pub fn digest(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        for b in self.bits() {
            h.update(b.to_le_bytes());
        }
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The snapshot as plain numbers, for logs and exports.
    pub fn record(&self) -> SnapshotRecord {
        let (speeds, next, len) = self.motion.parts();
        SnapshotRecord {
            integration: self.physics.as_slice().to_vec(),
            servo_target: self.servos.target,
            servo_setpoint: self.servos.setpoint,
            ticks: self.ticks,
            recent_speeds: speeds.to_vec(),
            recent_next: next,
            recent_len: len,
        }
    }

    /// The snapshot a [`SnapshotRecord`] describes, for a robot of `model`; an error says what
    /// does not fit (a record from another model, a damaged one).
    pub fn from_record(model: &RobotModel, r: &SnapshotRecord) -> Result<RobotSnapshot, String> {
        let expected = model.model.state_size();
        if r.integration.len() != expected {
            return Err(format!(
                "the integration state has {} values; this model's has {expected}",
                r.integration.len()
            ));
        }
        if let Some(bad) = r.integration.iter().find(|v| !v.is_finite()) {
            return Err(format!("the integration state holds {bad}"));
        }
        let motion = RecentMotion::from_parts(&r.recent_speeds, r.recent_next, r.recent_len)
            .ok_or_else(|| {
                format!(
                    "the motion history needs {} speed pairs, a next slot below that and a count at \
                     most that (got {}, {}, {})",
                    super::rest::RECENT_TICKS,
                    r.recent_speeds.len(),
                    r.recent_next,
                    r.recent_len
                )
            })?;
        Ok(RobotSnapshot {
            physics: Snapshot::from_values(r.integration.clone()),
            servos: Servos {
                target: r.servo_target,
                setpoint: r.servo_setpoint,
            },
            ticks: r.ticks,
            motion,
        })
    }

    /// Bytes this snapshot occupies, heap included (memory budgets).
    pub fn bytes(&self) -> usize {
        std::mem::size_of::<RobotSnapshot>() + self.physics.as_slice().len() * 8
    }
}

/// A [`RobotSnapshot`] in plain numbers (JSON-friendly; finite floats round-trip exactly with
/// a shortest-representation writer): restores bitwise ([`RobotSnapshot::from_record`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SnapshotRecord {
    /// MuJoCo's integration state (`mj_getState`, `mjSTATE_INTEGRATION`): time, qpos, qvel,
    /// act, warm start, ctrl, applied forces, ..., in MuJoCo's order.
    pub integration: Vec<f64>,
    /// Servo targets and moving setpoints, rad, in motor order.
    pub servo_target: MotorTargets,
    pub servo_setpoint: MotorTargets,
    /// Control ticks since the robot was created.
    pub ticks: u64,
    /// The stand judgement's motion history: root (linear m/s, angular rad/s) speed per ring
    /// slot, the slot written next, and how many ticks it holds.
    pub recent_speeds: Vec<[f64; 2]>,
    pub recent_next: usize,
    pub recent_len: usize,
}

impl Robot {
    /// A robot standing at its spawn pose, motors at mid position.
    pub fn new(model: Arc<RobotModel>, params: ServoParams) -> mujoco::Result<Robot> {
        let mut data = Data::new(model.model.clone())?;
        let steps_per_tick =
            ((params.control_period_s / model.model.timestep()).round() as usize).max(1);
        let mid: MotorTargets = MOTORS.map(|m| model.position(m, 0));
        let (pos, quat) = model.spawn_pose();
        {
            let qpos = data.qpos_mut();
            qpos[..3].copy_from_slice(pos.as_slice());
            qpos[3..7].copy_from_slice(&[quat.w, quat.i, quat.j, quat.k]);
            for m in MOTORS {
                qpos[model.motor_qpos[m.index()]] = mid[m.index()];
            }
        }
        data.forward()?;
        let mut robot = Robot {
            model,
            data,
            servos: Servos::at(mid),
            params,
            steps_per_tick,
            ticks: 0,
            motion: RecentMotion::default(),
            steps: 0,
            step_limit: None,
        };
        robot.write_ctrl();
        Ok(robot)
    }

    /// Puts the robot at rest in a pose: root body position and orientation (world frame) and
    /// the six motor angles, which also become the servos' targets and setpoints. The leg
    /// springs are at their rest length, every velocity is zero and no push is applied.
    pub fn place(
        &mut self,
        pos: Vector3<f64>,
        quat: UnitQuaternion<f64>,
        angles: MotorTargets,
    ) -> mujoco::Result<()> {
        let model = self.model.clone();
        let qpos = self.data.qpos_mut();
        qpos[..3].copy_from_slice(pos.as_slice());
        qpos[3..7].copy_from_slice(&[quat.w, quat.i, quat.j, quat.k]);
        qpos[7..].fill(0.0);
        for m in MOTORS {
            let [lo, hi] = model.range[m.index()];
            qpos[model.motor_qpos[m.index()]] = angles[m.index()].clamp(lo, hi);
        }
        self.data.qvel_mut().fill(0.0);
        self.clear_push();
        self.servos = Servos::at(self.motor_angles());
        self.motion = RecentMotion::default();
        self.write_ctrl();
        self.data.forward()
    }

    pub fn model(&self) -> &Arc<RobotModel> {
        &self.model
    }
    pub fn data(&self) -> &Data {
        &self.data
    }
    pub fn servo_params(&self) -> &ServoParams {
        &self.params
    }
    pub fn time(&self) -> f64 {
        self.data.time()
    }
    pub fn steps(&self) -> u64 {
        self.steps
    }
    pub fn ticks(&self) -> u64 {
        self.ticks
    }
    /// Physics steps per control tick.
    pub fn steps_per_tick(&self) -> usize {
        self.steps_per_tick
    }
    /// Seconds per control tick as actually simulated (a whole number of physics steps).
    pub fn tick_seconds(&self) -> f64 {
        self.steps_per_tick as f64 * self.model.model.timestep()
    }

    /// Commands new targets; each is clamped to its motor's range.
    pub fn set_targets(&mut self, targets: MotorTargets) {
        for m in MOTORS {
            let [lo, hi] = self.model.range[m.index()];
            self.servos.target[m.index()] = targets[m.index()].clamp(lo, hi);
        }
    }

    /// The servos' setpoints now (moving towards the targets at the servo speed).
    pub fn setpoints(&self) -> MotorTargets {
        self.servos.setpoint
    }

    pub fn targets(&self) -> MotorTargets {
        self.servos.target
    }

    /// Current joint angles of the six motors.
    pub fn motor_angles(&self) -> MotorTargets {
        let qpos = self.data.qpos();
        MOTORS.map(|m| qpos[self.model.motor_qpos[m.index()]])
    }

    fn write_ctrl(&mut self) {
        let setpoint = self.servos.setpoint;
        let actuator = self.model.actuator;
        let ctrl = self.data.ctrl_mut();
        for m in MOTORS {
            ctrl[actuator[m.index()]] = setpoint[m.index()];
        }
    }

    /// Bounds this robot's mj_step calls in all: a tick that would pass `limit` fails with
    /// [`mujoco::Error::StepLimit`] before it steps. Speed measurements use it, so that they
    /// end whatever the settings (a control tick can be billions of steps).
    pub fn limit_steps(&mut self, limit: u64) {
        self.step_limit = Some(limit);
    }

    /// One control tick: servo setpoints advance, then the physics steps.
    pub fn tick(&mut self) -> mujoco::Result<()> {
        if let Some(limit) = self.step_limit
            && self.steps.saturating_add(self.steps_per_tick as u64) > limit
        {
            return Err(mujoco::Error::StepLimit { limit });
        }
        self.servos.tick(&self.params);
        self.write_ctrl();
        for _ in 0..self.steps_per_tick {
            self.data.step()?;
        }
        self.steps += self.steps_per_tick as u64;
        self.ticks += 1;
        let (v, w) = self.root_speed();
        self.motion.record(v, w);
        Ok(())
    }

    /// Still for the last `ticks` control ticks: the root body's linear and angular speed below
    /// `below` (m/s, rad/s) at each of them, and the servo setpoints at their targets now.
    pub fn is_still(&self, ticks: usize, below: [f64; 2]) -> bool {
        self.servos.setpoint == self.servos.target && self.motion.still_for(ticks, below)
    }

    /// Ticks until at least `seconds` have passed.
    pub fn advance(&mut self, seconds: f64) -> mujoco::Result<()> {
        for _ in 0..self.ticks_for(seconds) {
            self.tick()?;
        }
        Ok(())
    }

    /// Number of whole ticks covering `seconds`.
    pub fn ticks_for(&self, seconds: f64) -> u64 {
        (seconds / self.tick_seconds() - 1e-9).ceil().max(0.0) as u64
    }

    pub fn snapshot(&self) -> RobotSnapshot {
        RobotSnapshot {
            physics: self.data.snapshot(),
            servos: self.servos,
            ticks: self.ticks,
            motion: self.motion,
        }
    }

    /// Like [`Robot::snapshot`], reusing the buffer of `into`.
    pub fn snapshot_into(&self, into: &mut RobotSnapshot) {
        self.data.snapshot_into(&mut into.physics);
        into.servos = self.servos;
        into.ticks = self.ticks;
        into.motion = self.motion;
    }

    pub fn restore(&mut self, snapshot: &RobotSnapshot) -> mujoco::Result<()> {
        self.data.restore(&snapshot.physics)?;
        self.servos = snapshot.servos;
        self.ticks = snapshot.ticks;
        self.motion = snapshot.motion;
        self.write_ctrl();
        // Derived quantities (poses, contacts) must match the restored state for the sensors.
        self.data.forward()
    }

    /// Applies a force (world frame, N) at the head's centre of mass until cleared.
    pub fn push_head(&mut self, force: Vector3<f64>) {
        let head = self.model.body_head;
        self.data.xfrc_applied_mut()[head] = [force.x, force.y, force.z, 0.0, 0.0, 0.0];
    }

    pub fn clear_push(&mut self) {
        let head = self.model.body_head;
        self.data.xfrc_applied_mut()[head] = [0.0; 6];
    }

    fn body_rot(&self, body: usize) -> Matrix3<f64> {
        Matrix3::from_row_slice(&self.data.xmat()[body])
    }

    fn body_pos(&self, body: usize) -> Vector3<f64> {
        Vector3::from(self.data.xpos()[body])
    }

    /// The torso frame (see [`super::posture`]) in world coordinates.
    pub fn torso_frame(&self) -> Matrix3<f64> {
        let (h, f) = (self.model.body_hind, self.model.body_front);
        torso_frame(
            self.body_pos(h),
            &self.body_rot(h),
            self.body_pos(f),
            &self.body_rot(f),
        )
    }

    /// The ground normal expressed in the torso frame.
    pub fn normal_in_torso(&self) -> Vector3<f64> {
        self.torso_frame().transpose() * self.model.ground.normal()
    }

    pub fn posture(&self) -> Posture {
        Posture::classify(self.normal_in_torso())
    }

    /// Torso centre (mid-point of the two halves) in world coordinates.
    pub fn torso_centre(&self) -> Vector3<f64> {
        0.5 * (self.body_pos(self.model.body_hind) + self.body_pos(self.model.body_front))
    }

    /// Height of the torso centre above the ground plane, along its normal.
    pub fn torso_height(&self) -> f64 {
        self.torso_centre().dot(&self.model.ground.normal())
    }

    /// Whole-robot centre of mass.
    pub fn com(&self) -> Vector3<f64> {
        Vector3::from(self.data.subtree_com()[self.model.body_hind])
    }

    /// Largest linear speed (m/s) and angular speed (rad/s) of the root body.
    pub fn root_speed(&self) -> (f64, f64) {
        let v = self.data.qvel();
        (
            Vector3::new(v[0], v[1], v[2]).norm(),
            Vector3::new(v[3], v[4], v[5]).norm(),
        )
    }

    /// True if any geom other than a foot touches the ground.
    pub fn body_touches_ground(&self) -> bool {
        let g = self.model.geom_ground;
        self.data.contacts().any(|c| {
            let other = if c.geom[0] == g {
                c.geom[1]
            } else if c.geom[1] == g {
                c.geom[0]
            } else {
                return false;
            };
            !self.model.geom_feet.contains(&other)
        })
    }

    /// True if any head geom touches the ground.
    pub fn head_touches_ground(&self) -> bool {
        let g = self.model.geom_ground;
        self.data.contacts().any(|c| {
            (c.geom[0] == g && self.model.geom_head.contains(&c.geom[1]))
                || (c.geom[1] == g && self.model.geom_head.contains(&c.geom[0]))
        })
    }

    /// The motor-target angle a posture level (−1, 0, +1) means for `motor`.
    pub fn level_angle(&self, motor: Motor, level: i8) -> f64 {
        self.model.position(motor, level)
    }
}
