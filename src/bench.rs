//! Benchmarks that print ratios measured in one run, each against its own baseline, so the
//! figures mean something on a shared, noisy machine. Blocks of the two contenders alternate and
//! each side keeps its best block.

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::mujoco;
use crate::robot::gait::GaitParams;
use crate::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use crate::robot::servo::ServoParams;
use crate::robot::{Ground, Head, Robot};

/// `runner bench step`: our stepping path against a raw `mj_step` loop.
#[derive(Debug, Clone, Serialize)]
pub struct StepBench {
    pub raw_steps_per_s: f64,
    pub wrapper_steps_per_s: f64,
    /// wrapper / raw (target ≥ 0.97).
    pub ratio: f64,
    /// Cost of one snapshot + restore, in units of one step (target: a few percent).
    pub snapshot_restore_over_step: f64,
    pub steps_per_block: u64,
    pub blocks: u32,
    /// Both sides ended every round in the bitwise-same state (the comparison is fair).
    pub identical_trajectories: bool,
}

/// Measures on the original head, flat ground, running the gait: `blocks` alternating rounds of
/// `ticks` control ticks each.
pub fn step(blocks: u32, ticks: u64) -> Result<StepBench, Box<dyn std::error::Error>> {
    let model = Arc::new(RobotModel::load(
        &MjcfSource::builtin(),
        Head::Original,
        Ground::FLAT,
        PhysicsOverrides::default(),
    )?);
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();

    // Both sides simulate the same trajectory: a recording pass captures the ctrl our servo
    // model writes each tick, and the raw loop replays it with bare mj_step calls.
    let mut wrapper = Robot::new(model.clone(), servo)?;
    wrapper.advance(0.5)?;
    let start_state = wrapper.snapshot();
    let start_time = wrapper.time();
    let mut recorded = Vec::with_capacity(ticks as usize);
    for _ in 0..ticks {
        wrapper.set_targets(gait.targets(wrapper.time() - start_time));
        wrapper.tick()?;
        recorded.push(wrapper.data().ctrl().to_vec());
    }
    let reference_end = wrapper.data().qpos().to_vec();
    let mut raw_data = mujoco::Data::new(model.model.clone())?;
    let steps_per_tick = (servo.control_period_s / model.model.timestep()).round() as usize;

    let (mut best_raw, mut best_wrapper) = (f64::INFINITY, f64::INFINITY);
    let mut identical = true;
    for _ in 0..blocks {
        wrapper.restore(&start_state)?;
        raw_data.restore(&wrapper.data().snapshot())?;
        let start = Instant::now();
        for ctrl in &recorded {
            raw_data.ctrl_mut().copy_from_slice(ctrl);
            raw_data.step_raw_loop(steps_per_tick)?;
        }
        best_raw = best_raw.min(start.elapsed().as_secs_f64());
        identical &= raw_data.qpos() == reference_end.as_slice();

        let start = Instant::now();
        for _ in 0..ticks {
            wrapper.set_targets(gait.targets(wrapper.time() - start_time));
            wrapper.tick()?;
        }
        best_wrapper = best_wrapper.min(start.elapsed().as_secs_f64());
        identical &= wrapper.data().qpos() == reference_end.as_slice();
    }
    let steps = ticks * steps_per_tick as u64;
    let raw_steps_per_s = steps as f64 / best_raw;
    let wrapper_steps_per_s = steps as f64 / best_wrapper;

    // mj_getState + mj_setState against plain steps, on the same data, interleaved.
    let mut snap = raw_data.snapshot();
    let n = 2000;
    let (mut best_snap, mut best_step) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..blocks {
        let start = Instant::now();
        for _ in 0..n {
            raw_data.snapshot_into(&mut snap);
            raw_data.restore(&snap)?;
        }
        best_snap = best_snap.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        raw_data.step_raw_loop(n)?;
        best_step = best_step.min(start.elapsed().as_secs_f64());
    }
    Ok(StepBench {
        raw_steps_per_s,
        wrapper_steps_per_s,
        ratio: wrapper_steps_per_s / raw_steps_per_s,
        snapshot_restore_over_step: best_snap / best_step,
        steps_per_block: steps,
        blocks,
        identical_trajectories: identical,
    })
}
