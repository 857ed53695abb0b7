//! The one code path that executes a motor primitive on the robot. The search, the robustness
//! replays, the learner and the MCAP logger all call it, so they simulate exactly the same thing.

use std::sync::atomic::{AtomicBool, Ordering};

use super::Primitive;
use crate::mujoco;
use crate::robot::{MotorTargets, Robot};

/// The targets `primitive` commands from the robot's current targets: its own levels, the
/// current target where it does not care.
pub fn commanded_targets(robot: &Robot, primitive: &Primitive) -> MotorTargets {
    let model = robot.model();
    primitive.apply_angles(robot.targets(), |m, level| model.position(m, level))
}

/// Commands `primitive` (Don't-Care motors keep their current targets) and holds it for
/// `hold_s`, calling `on_tick` after every control tick (for logging; a no-op costs nothing).
pub fn execute_observed(
    robot: &mut Robot,
    primitive: &Primitive,
    hold_s: f64,
    mut on_tick: impl FnMut(&Robot),
) -> mujoco::Result<()> {
    robot.set_targets(commanded_targets(robot, primitive));
    for _ in 0..robot.ticks_for(hold_s) {
        robot.tick()?;
        on_tick(robot);
    }
    Ok(())
}

/// [`execute_observed`] without an observer.
pub fn execute(robot: &mut Robot, primitive: &Primitive, hold_s: f64) -> mujoco::Result<()> {
    execute_observed(robot, primitive, hold_s, |_| {})
}

/// A request to stop (the runner's Ctrl-C or SIGTERM), checked before each primitive executes,
/// so that a cell abandons its search, replays or learning within one hold instead of at the
/// end of the phase. Stopping is an error ([`mujoco::Error::Stopped`]), never an outcome:
/// nothing it interrupts is judged, stored as a decision step, or counted.
#[derive(Clone, Copy, Default)]
pub struct Stop<'a>(Option<&'a AtomicBool>);

impl<'a> Stop<'a> {
    /// Never stops (single runs, benchmarks).
    pub const NEVER: Stop<'static> = Stop(None);

    /// Stops once `flag` is set.
    pub fn on(flag: &'a AtomicBool) -> Stop<'a> {
        Stop(Some(flag))
    }

    /// `Err(Stopped)` once asked to stop.
    pub fn check(self) -> mujoco::Result<()> {
        match self.0 {
            Some(flag) if flag.load(Ordering::Relaxed) => Err(mujoco::Error::Stopped),
            _ => Ok(()),
        }
    }
}
