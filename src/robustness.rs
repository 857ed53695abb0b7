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
