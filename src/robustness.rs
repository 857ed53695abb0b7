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
use crate::robot::gait::GaitParams;
use crate::robot::sim::RobotSnapshot;
use crate::robot::stand::{Achievement, StandCriteria};
use crate::robot::{Head, Posture, Robot};

/// Executes `sequence` (action indices) from the robot's current state and judges it.
pub fn replay<A, E>(
    robot: &mut Robot,
    actions: &[A],
    execute: &E,
    sequence: &[usize],
    criteria: &StandCriteria,
    gait: &GaitParams,
) -> mujoco::Result<bool>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    for &a in sequence {
        execute(robot, &actions[a])?;
    }
    Ok(criteria.judge(robot, gait)? == Achievement::Running)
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

/// Replays every sequence from one start and judges it, as [`replay`] does, simulating each
/// shared prefix once: the state after a prefix is snapshotted and restored for the next
/// sequence that shares it (sequences go in sorted order). The simulation is deterministic and
/// snapshots restore bitwise, so every outcome is what replaying that sequence alone from
/// `start()` gives. A replay whose simulation diverges did not stand the robot up: a failure
/// for it and for every sequence sharing the diverged prefix, not an error. `start` makes a
/// robot at the start state (again after a divergence, as a lone replay would start afresh).
pub fn replay_all<A, E>(
    start: impl Fn() -> mujoco::Result<Robot>,
    actions: &[A],
    execute: &E,
    sequences: &[Vec<usize>],
    criteria: &StandCriteria,
    gait: &GaitParams,
) -> mujoco::Result<Replays>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    let mut out = Replays {
        ran: vec![false; sequences.len()],
        logical_steps: 0,
        simulated_steps: 0,
    };
    if sequences.is_empty() {
        return Ok(out);
    }
    let mut order: Vec<usize> = (0..sequences.len()).collect();
    order.sort_by(|&a, &b| sequences[a].cmp(&sequences[b]));
    let mut robot = start()?;
    // The executed prefix; `at[d]` is the state after its first d actions, `cost[d]` the
    // mj_step calls a lone replay spends reaching it.
    let mut path: Vec<usize> = Vec::new();
    let mut at: Vec<RobotSnapshot> = vec![robot.snapshot()];
    let mut cost: Vec<u64> = vec![0];
    // The prefix length whose last action diverged, and what a lone replay spent up to there.
    let mut diverged: Option<(usize, u64)> = None;
    // The robot has moved on from the states in `at` (judged, or started afresh).
    let mut moved = false;
    for i in order {
        let sequence = &sequences[i];
        let common = path
            .iter()
            .zip(sequence)
            .take_while(|(a, b)| a == b)
            .count();
        if let Some((length, spent)) = diverged {
            if common >= length {
                out.logical_steps += spent;
                continue;
            }
            diverged = None;
            robot = start()?;
            moved = true;
        }
        path.truncate(common);
        at.truncate(common + 1);
        cost.truncate(common + 1);
        if moved {
            robot.restore(&at[common])?;
        }
        for &a in &sequence[common..] {
            let before = robot.steps();
            let result = execute(&mut robot, &actions[a]);
            let spent = robot.steps() - before;
            out.simulated_steps += spent;
            path.push(a);
            let reached = cost[cost.len() - 1] + spent;
            match result {
                Ok(()) => {
                    at.push(robot.snapshot());
                    cost.push(reached);
                }
                Err(mujoco::Error::Diverged { .. }) => {
                    diverged = Some((path.len(), reached));
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        if let Some((_, spent)) = diverged {
            out.logical_steps += spent;
            continue;
        }
        let before = robot.steps();
        let judged = criteria.judge(&mut robot, gait);
        let spent = robot.steps() - before;
        out.simulated_steps += spent;
        out.logical_steps += cost[cost.len() - 1] + spent;
        moved = true;
        match judged {
            Ok(achieved) => out.ran[i] = achieved == Achievement::Running,
            Err(mujoco::Error::Diverged { .. }) => robot = start()?,
            Err(e) => return Err(e),
        }
    }
    Ok(out)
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
