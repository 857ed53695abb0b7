//! The prefix-tree search with snapshots finds exactly what naive replay of every sequence finds.

use std::collections::BTreeMap;
mod common;

use common::{POSTURES, execute_posture as execute, original_flat, posture_targets};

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
        commands: posture_targets,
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

/// Don't-Care primitives that coincide: from mid targets `tuck` and `tuck_spine_mid` command the
/// same targets, and after `nose_down` so do they again. The tree simulates one of each pair,
/// mirrors the other's subtree, and still finds exactly what naive replay finds, with the same
/// end states.
#[test]
fn coinciding_primitives_are_simulated_once() {
    use minidog::primitives::{Primitive, commanded_targets, execute as execute_primitive};
    use nalgebra::{UnitQuaternion, Vector3};

    let actions: Vec<Primitive> = ["000000", "++++xx", "++++x0", "xxxx+0", "--++xx"]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let exec = |r: &mut Robot, p: &Primitive| execute_primitive(r, p, 0.6);
    let spec = SearchSpec {
        actions: &actions,
        execute: exec,
        commands: commanded_targets,
        depth: 3,
        criteria: StandCriteria::default(),
        gait: &gait,
        record_end_states: true,
    };
    // The same walk with every action told apart: what the tree would cost without mirroring.
    let distinct = SearchSpec {
        commands: |_: &Robot, p: &Primitive| {
            let i = actions.iter().position(|a| a == p).unwrap();
            [i as f64; 6]
        },
        actions: &actions,
        execute: exec,
        depth: 3,
        criteria: StandCriteria::default(),
        gait: &gait,
        record_end_states: true,
    };
    for roll_deg in [180.0, 90.0] {
        let mut start = Robot::new(model.clone(), servo).unwrap();
        let (spawn, tilt) = model.spawn_pose();
        let roll = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), f64::to_radians(roll_deg));
        let mid = minidog::robot::MOTORS.map(|m| model.position(m, 0));
        start.place(spawn, tilt * roll, mid).unwrap();
        start.advance(1.0).unwrap();
        let state = start.snapshot();

        let mut robot = Robot::new(model.clone(), servo).unwrap();
        robot.restore(&state).unwrap();
        let tree = tree_search(&mut robot, &spec).unwrap();
        robot.restore(&state).unwrap();
        let unmirrored = tree_search(&mut robot, &distinct).unwrap();
        robot.restore(&state).unwrap();
        let naive = naive_search(&mut robot, &spec, Naive::SkipSolved).unwrap();

        assert_eq!(tree.solutions, naive.solutions, "roll {roll_deg}");
        assert_eq!(tree.solutions, unmirrored.solutions, "roll {roll_deg}");
        assert_eq!(tree.tried, naive.tried, "roll {roll_deg}");
        assert_eq!(tree.end_states, unmirrored.end_states, "roll {roll_deg}");
        let naive_ends: BTreeMap<_, _> = naive.end_states.into_iter().collect();
        for (sequence, bits) in &tree.end_states {
            assert_eq!(Some(bits), naive_ends.get(sequence), "{sequence:?}");
        }
        assert!(
            tree.steps < unmirrored.steps,
            "roll {roll_deg}: mirroring saved nothing ({} steps)",
            tree.steps
        );
    }
}

/// Replaying many sequences with shared prefixes simulated once gives, sequence by sequence,
/// what replaying each alone from the start gives, and accounts for the steps the lone replays
/// would spend (the cells report those).
#[test]
fn shared_prefix_replays_equal_lone_replays() {
    use minidog::robustness::{replay, replay_all};
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let criteria = StandCriteria::default();
    let initial =
        canonical_initial_states(&model, servo, &gait, &KnockdownParams::default(), 1, 60).unwrap();
    let (posture, start) = initial.iter().next().expect("an initial state");
    let fresh = || {
        let mut robot = Robot::new(model.clone(), servo)?;
        robot.restore(&start.state)?;
        Ok(robot)
    };
    // Some solutions (so that both outcomes occur), shared prefixes, a duplicate, a sequence
    // that is a prefix of another, and an unsorted order.
    let spec = SearchSpec {
        actions: &POSTURES,
        execute,
        commands: posture_targets,
        depth: 2,
        criteria,
        gait: &gait,
        record_end_states: false,
    };
    let solutions = tree_search(&mut fresh().unwrap(), &spec).unwrap().solutions;
    let mut sequences = vec![
        vec![3, 1, 2],
        vec![1],
        vec![1, 0],
        vec![3, 1, 0],
        vec![1, 0],
    ];
    sequences.extend(solutions.iter().cloned());
    sequences.push(vec![0, 2, 1]);
    let shared = replay_all(fresh, &POSTURES, &execute, &sequences, &criteria, &gait).unwrap();
    let mut lone_steps = 0;
    for (sequence, &ran) in sequences.iter().zip(&shared.ran) {
        let mut robot = fresh().unwrap();
        let ok = replay(&mut robot, &POSTURES, &execute, sequence, &criteria, &gait).unwrap();
        lone_steps += robot.steps();
        assert_eq!(ran, ok, "{posture}: {sequence:?}");
    }
    assert!(shared.ran.iter().any(|&r| r), "{posture}: no sequence ran");
    assert!(
        shared.ran.iter().any(|&r| !r),
        "{posture}: every sequence ran"
    );
    assert_eq!(shared.logical_steps, lone_steps, "{posture}");
    assert!(
        shared.simulated_steps < lone_steps,
        "{posture}: simulated {} of {lone_steps}",
        shared.simulated_steps
    );
}
