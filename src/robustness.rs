//! Robustness and stability of stand-up solutions (paper, Section 5).
//!
//! * Robustness: a solution found on flat ground is replayed on another ground from that
//!   ground's own initial state of the same class; the share of (solution, ground) pairs that
//!   still succeed is the robustness of a (vocabulary, head).
//! * Sensitivity: every solution is replayed at half the timestep from the same initial state;
//!   the share that keeps its outcome tells how far a single sequence can be trusted.
//! * Stability classes of a sequence, from the solution lists of all heads and positions.

use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};

use crate::diversity::Sequence;
use crate::mujoco;
use crate::primitives::task::StandUpTask;
use crate::primitives::transitions::{Path, TransitionStore};
use crate::robot::stand::Achievement;
use crate::robot::{Head, MotorTargets, Posture, Robot};

/// Executes `sequence` (action indices) from the robot's current state and judges it.
pub fn replay<A, E, C>(
    robot: &mut Robot,
    task: &StandUpTask<'_, A, E, C>,
    sequence: &[usize],
) -> mujoco::Result<bool>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    for &a in sequence {
        task.execute(robot, a)?;
    }
    Ok(task.criteria.judge(robot, task.gait)? == Achievement::Running)
}

/// What [`replay_all`] found: per sequence (in the order given) whether it ran, and its cost.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Replays {
    pub ran: Vec<bool>,
    /// mj_step calls that replaying every sequence from the start would have made: what each
    /// replay stands for, and what the cells report, whatever was shared.
    pub logical_steps: u64,
    /// mj_step calls actually simulated.
    pub simulated_steps: u64,
}

/// Replays every sequence from one start and judges it, as [`replay`] does, one decision step
/// at a time through a [`TransitionStore`] (`store`, or one of this call's own): a step some
/// earlier sequence, search or learner already took from this start with the same commanded
/// targets (the task's `commands`, which must be what its `execute` commands) is not
/// simulated again. The
/// simulation is deterministic and snapshots restore bitwise, so every outcome is what
/// replaying that sequence alone from `start()` gives. Intermediate steps are judged too (the
/// store's records are whole decision steps); their judgement is not used, the replay goes on
/// from the state right after the primitive, and `logical_steps` counts what a lone replay
/// spends. A replay whose simulation diverges did not stand the robot up: a failure, not an
/// error; any other MuJoCo error is an error.
pub fn replay_all<A, E, C>(
    start: impl Fn() -> mujoco::Result<Robot>,
    task: &StandUpTask<'_, A, E, C>,
    sequences: &[Vec<usize>],
    store: Option<&TransitionStore>,
) -> mujoco::Result<Replays>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
    C: Fn(&Robot, &A) -> MotorTargets,
{
    let mut out = Replays {
        ran: vec![false; sequences.len()],
        logical_steps: 0,
        simulated_steps: 0,
    };
    if sequences.is_empty() {
        return Ok(out);
    }
    let mut robot = start()?;
    let local;
    let store = match store {
        Some(store) => store,
        None => {
            local = TransitionStore::default();
            &local
        }
    };
    let mut path = Path::new(store, &robot);
    for (i, sequence) in sequences.iter().enumerate() {
        path.reset();
        let Some((&last, prefix)) = sequence.split_last() else {
            // Nothing to execute: judge the start itself.
            let mut robot = start()?;
            let before = robot.steps();
            let judged = task.criteria.judge(&mut robot, task.gait);
            let spent = robot.steps() - before;
            out.logical_steps += spent;
            out.simulated_steps += spent;
            out.ran[i] = judged_ran(judged)?;
            continue;
        };
        let mut failed = None;
        for (d, &a) in prefix.iter().chain([&last]).enumerate() {
            path.sync(&mut robot)?;
            let targets = task.targets(&robot, a);
            let record = task.step_along(&mut path, &mut robot, a, targets)?;
            out.logical_steps += record.execute_steps;
            if record.after.is_none() {
                failed = Some(record.outcome.clone());
                break;
            }
            if d == prefix.len() {
                out.logical_steps += record.judge_steps;
                failed = Some(record.outcome.clone());
            }
        }
        out.ran[i] = judged_ran(failed.expect("the last step sets the outcome"))?;
    }
    out.simulated_steps += path.simulated;
    Ok(out)
}

/// A replay's judgement as success: diverged is a failure, another MuJoCo error an error.
fn judged_ran(judged: mujoco::Result<Achievement>) -> mujoco::Result<bool> {
    match judged {
        Ok(achieved) => Ok(achieved == Achievement::Running),
        Err(mujoco::Error::Diverged { .. }) => Ok(false),
        Err(e) => Err(e),
    }
}

/// Successes out of trials; `share` is `None` with no trials.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tally {
    pub tried: u64,
    pub succeeded: u64,
}

impl Tally {
    pub fn add(&mut self, success: bool) {
        self.tried += 1;
        self.succeeded += u64::from(success);
    }
    pub fn merge(&mut self, other: Tally) {
        self.tried += other.tried;
        self.succeeded += other.succeeded;
    }
    pub fn share(&self) -> Option<f64> {
        (self.tried > 0).then(|| self.succeeded as f64 / self.tried as f64)
    }
}

/// How a solution sequence generalises across positions and heads.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Stability {
    /// A solution for every initial position its head reaches (for at least one head).
    pub position_stable: bool,
    /// A solution for the same initial position with every head that reaches it (for at least
    /// one position).
    pub form_stable: bool,
    /// A solution for every reachable (head, position) pair.
    pub form_and_position_stable: bool,
}

/// Stability of every sequence that is a solution somewhere. `solutions[(head, position)]` is
/// the solution list of a reachable pair; unreachable pairs are absent. Validity is membership
/// of the searched solution lists (as the paper compares solution lists), so a sequence whose
/// proper prefix already solved a position does not count as solving it (docs/robustness.md).
pub fn stability(
    solutions: &BTreeMap<(Head, Posture), Vec<Sequence>>,
) -> BTreeMap<Sequence, Stability> {
    let sets: BTreeMap<(Head, Posture), BTreeSet<&Sequence>> = solutions
        .iter()
        .map(|(k, v)| (*k, v.iter().collect()))
        .collect();
    let heads: BTreeSet<Head> = sets.keys().map(|k| k.0).collect();
    let positions: BTreeSet<Posture> = sets.keys().map(|k| k.1).collect();
    let valid =
        |s: &Sequence, h: Head, p: Posture| sets.get(&(h, p)).is_some_and(|set| set.contains(s));
    let reaches = |h: Head, p: Posture| sets.contains_key(&(h, p));
    let all: BTreeSet<&Sequence> = sets.values().flatten().copied().collect();
    all.into_iter()
        .map(|s| {
            let position_stable = heads.iter().any(|&h| {
                positions
                    .iter()
                    .filter(|&&p| reaches(h, p))
                    .all(|&p| valid(s, h, p))
                    && positions.iter().any(|&p| valid(s, h, p))
            });
            let form_stable = positions.iter().any(|&p| {
                heads
                    .iter()
                    .filter(|&&h| reaches(h, p))
                    .all(|&h| valid(s, h, p))
                    && heads.iter().filter(|&&h| reaches(h, p)).count() > 1
            });
            let form_and_position_stable = sets.keys().all(|&(h, p)| valid(s, h, p));
            (
                s.clone(),
                Stability {
                    position_stable,
                    form_stable,
                    form_and_position_stable,
                },
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seq(s: &str) -> Sequence {
        s.split(' ').map(str::to_owned).collect()
    }

    #[test]
    fn stability_classes_on_a_hand_made_set() {
        // Original reaches Left and Back, vertical reaches Left only.
        let solutions = BTreeMap::from([
            ((Head::Original, Posture::Left), vec![seq("a b"), seq("c")]),
            ((Head::Original, Posture::Back), vec![seq("a b"), seq("d")]),
            ((Head::Vertical, Posture::Left), vec![seq("a b"), seq("d")]),
        ]);
        let st = stability(&solutions);
        // "a b" solves everything: all three.
        assert_eq!(
            st[&seq("a b")],
            Stability {
                position_stable: true,
                form_stable: true,
                form_and_position_stable: true
            }
        );
        // "c": one position of one head only.
        assert_eq!(st[&seq("c")], Stability::default());
        // "d": all of vertical's positions (position stable), but Left fails with original.
        assert_eq!(
            st[&seq("d")],
            Stability {
                position_stable: true,
                form_stable: false,
                form_and_position_stable: false
            }
        );
    }

    #[test]
    fn tally_share() {
        let mut t = Tally::default();
        assert_eq!(t.share(), None);
        t.add(true);
        t.add(false);
        t.add(true);
        t.add(true);
        assert_eq!(t.share(), Some(0.75));
    }
}
