//! The one code path that executes a motor primitive on the robot. The search, the robustness
//! replays, the learner and the MCAP logger all call it, so they simulate exactly the same thing.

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
