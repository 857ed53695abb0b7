//! The prefix-tree search with snapshots finds exactly what naive replay of every sequence finds.

use std::collections::BTreeMap;
mod common;

use common::{POSTURES, execute_posture as execute, original_flat};

use minidog::robot::Robot;
use minidog::robot::gait::GaitParams;
use minidog::robot::initial::canonical_initial_states;
use minidog::robot::knockdown::KnockdownParams;
use minidog::robot::servo::ServoParams;
use minidog::robot::stand::StandCriteria;
use minidog::search::{Naive, SearchSpec, naive_search, tree_search};

#[test]
fn tree_search_equals_naive_replay() {
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let initial =
        canonical_initial_states(&model, servo, &gait, &KnockdownParams::default(), 1, 60).unwrap();
    assert!(!initial.is_empty());
    let spec = SearchSpec {
        actions: &POSTURES,
        execute,
        depth: 3,
        criteria: StandCriteria::default(),
        gait: &gait,
        record_end_states: true,
    };
    let mut compared = 0;
    for (posture, start) in initial.iter().take(2) {
        let mut robot = Robot::new(model.clone(), servo).unwrap();
        robot.restore(&start.state).unwrap();
        let tree = tree_search(&mut robot, &spec).unwrap();
        robot.restore(&start.state).unwrap();
        let pruned = naive_search(&mut robot, &spec, Naive::SkipSolved).unwrap();
        robot.restore(&start.state).unwrap();
        let naive = naive_search(&mut robot, &spec, Naive::Every).unwrap();
        assert_eq!(tree.solutions, naive.solutions, "{posture}");
        assert_eq!(tree.solutions, pruned.solutions, "{posture}");
        // The tree tries what the pruned replay tries; the literal replay tries everything.
        assert_eq!(tree.tried, pruned.tried, "{posture}");
        let n = POSTURES.len() as u64;
        assert_eq!(naive.tried, n + n * n + n * n * n, "{posture}");
        assert!(tree.steps < pruned.steps && pruned.steps <= naive.steps);
        assert!(
            tree.steps < naive.steps,
            "{posture}: tree {} steps, naive {}",
            tree.steps,
            naive.steps
        );
        let naive_ends: BTreeMap<_, _> = naive.end_states.into_iter().collect();
        for (sequence, bits) in &tree.end_states {
            assert_eq!(
                Some(bits),
                naive_ends.get(sequence),
                "{posture}: end state of {sequence:?}"
            );
            compared += 1;
        }
    }
    assert!(compared > 20);
}
