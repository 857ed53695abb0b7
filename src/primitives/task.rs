//! The stand-up task (dm_control's `Task` idea): which actions there are, how one is executed,
//! which targets it commands, and how standing is judged. Search, naive replay and the learner
//! each embed one, so a task field is written once.

use std::sync::Arc;

use crate::mujoco;
use crate::robot::gait::GaitParams;
use crate::robot::stand::StandCriteria;
use crate::robot::{MotorTargets, Robot};

use super::transitions::{Path, StepRecord, TargetBits, decision_step};

/// One stand-up task over actions `A`: `execute` runs one, `commands` names the targets it
/// would command from the robot's current state (the transition store's key, and how the tree
/// search sees that two actions are the same action there).
pub struct StandUpTask<'a, A, E, C = fn(&Robot, &A) -> MotorTargets> {
    pub actions: &'a [A],
    /// Executes one action: commands its targets, then holds them.
    pub execute: E,
    /// The targets `execute` would command from the robot's current state. Execution depends
    /// on nothing else, so two actions that command the same targets from the same state are
    /// the same action there.
    pub commands: C,
    pub criteria: StandCriteria,
    pub gait: &'a GaitParams,
}

impl<'a, A, E, C: Copy> StandUpTask<'a, A, E, C> {
    /// The same task, executing through a reference (to share one task's executor).
    pub fn by_ref(&self) -> StandUpTask<'a, A, &E, C> {
        StandUpTask {
            actions: self.actions,
            execute: &self.execute,
            commands: self.commands,
            criteria: self.criteria,
            gait: self.gait,
        }
    }
}

impl<A, E, C> StandUpTask<'_, A, E, C>
where
    C: Fn(&Robot, &A) -> MotorTargets,
{
    /// The bits of the targets action `index` commands from the robot's state.
    pub fn targets(&self, robot: &Robot, index: usize) -> TargetBits {
        (self.commands)(robot, &self.actions[index]).map(f64::to_bits)
    }
}

impl<A, E, C> StandUpTask<'_, A, E, C>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    /// Executes action `index` on `robot` as it is.
    pub fn execute(&self, robot: &mut Robot, index: usize) -> mujoco::Result<()> {
        (self.execute)(robot, &self.actions[index])
    }

    /// One decision step of action `index` along `path`: the store's record where it has one
    /// for `targets`, else simulated on `robot` and judged.
    pub fn step_along(
        &self,
        path: &mut Path<'_>,
        robot: &mut Robot,
        index: usize,
        targets: TargetBits,
    ) -> mujoco::Result<Arc<StepRecord>> {
        let action = &self.actions[index];
        path.step(
            robot,
            targets,
            |r| (self.execute)(r, action),
            &self.criteria,
            self.gait,
        )
    }

    /// One decision step of action `index`, simulated on `robot` and judged, stored nowhere.
    pub fn step_unstored(&self, robot: &mut Robot, index: usize) -> mujoco::Result<StepRecord> {
        let action = &self.actions[index];
        decision_step(
            robot,
            |r| (self.execute)(r, action),
            &self.criteria,
            self.gait,
            None,
        )
    }
}
