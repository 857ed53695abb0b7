//! The prefix-tree search with snapshots finds exactly what naive replay of every sequence finds.

use std::collections::BTreeMap;

use crate::common::{
    POSTURES, execute_posture as execute, original_flat, posture_targets, posture_task,
};

use minidog::primitives::StandUpTask;
use minidog::robot::Robot;
use minidog::robot::gait::GaitParams;
use minidog::robot::initial::canonical_initial_states;
use minidog::robot::knockdown::KnockdownParams;
use minidog::robot::servo::ServoParams;
use minidog::robot::sim::RobotSnapshot;
use minidog::robot::stand::StandCriteria;
use minidog::search::{
    Naive, SearchOutcome, SearchSpec, naive_search, tree_search, tree_search_parallel,
};

#[test]
fn tree_search_equals_naive_replay() {
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let initial =
        canonical_initial_states(&model, servo, &gait, &KnockdownParams::default(), 1, 60).unwrap();
    assert!(!initial.is_empty());
    let spec = SearchSpec {
        task: posture_task(&gait),
        depth: 3,
        record_end_states: true,
        store: None,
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
        task: StandUpTask {
            actions: &actions,
            execute: exec,
            commands: commanded_targets,
            criteria: StandCriteria::default(),
            gait: &gait,
        },
        depth: 3,
        record_end_states: true,
        store: None,
    };
    // The same walk with every action told apart: what the tree would cost without mirroring.
    let distinct = SearchSpec {
        task: StandUpTask {
            actions: &actions,
            execute: exec,
            commands: |_: &Robot, p: &Primitive| {
                let i = actions.iter().position(|a| a == p).unwrap();
                [i as f64; 6]
            },
            criteria: StandCriteria::default(),
            gait: &gait,
        },
        depth: 3,
        record_end_states: true,
        store: None,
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
        task: posture_task(&gait),
        depth: 2,
        record_end_states: false,
        store: None,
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
    let shared = replay_all(fresh, &spec.task, &sequences, None).unwrap();
    let mut lone_steps = 0;
    for (sequence, &ran) in sequences.iter().zip(&shared.ran) {
        let mut robot = fresh().unwrap();
        let ok = replay(&mut robot, &spec.task, sequence).unwrap();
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

/// The sequential tree search and the parallel one from `state`, the latter run in a rayon pool
/// of `threads` workers.
fn both_searches<A, E, C>(
    model: &std::sync::Arc<minidog::robot::model::RobotModel>,
    state: &RobotSnapshot,
    spec: &SearchSpec<'_, A, E, C>,
    threads: usize,
) -> (
    minidog::mujoco::Result<SearchOutcome>,
    minidog::mujoco::Result<SearchOutcome>,
)
where
    A: Sync,
    E: Fn(&mut Robot, &A) -> minidog::mujoco::Result<()> + Sync,
    C: Fn(&Robot, &A) -> minidog::robot::MotorTargets + Sync,
{
    let servo = ServoParams::default();
    let fresh = || {
        let mut robot = Robot::new(model.clone(), servo)?;
        robot.restore(state)?;
        Ok(robot)
    };
    let sequential = fresh().and_then(|mut robot| tree_search(&mut robot, spec));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let parallel = pool.install(|| tree_search_parallel(fresh, spec));
    (sequential, parallel)
}

/// The parallel search gives bitwise the sequential tree search's outcome (solutions in order,
/// tried, end states, steps) from several initial states, in a pool of one thread and of three;
/// in the latter the initial states are themselves searched in parallel, as a cell would.
#[test]
fn parallel_search_equals_tree_search() {
    use rayon::prelude::*;
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let initial =
        canonical_initial_states(&model, servo, &gait, &KnockdownParams::default(), 1, 60).unwrap();
    let states: Vec<_> = initial.iter().take(3).collect();
    assert!(states.len() >= 2, "{} initial states", states.len());
    let spec = SearchSpec {
        task: posture_task(&gait),
        depth: 3,
        record_end_states: true,
        store: None,
    };
    for threads in [1, 3] {
        let outcomes: Vec<_> = states
            .par_iter()
            .with_max_len(1)
            .map(|(posture, start)| (posture, both_searches(&model, &start.state, &spec, threads)))
            .collect();
        let mut found = 0;
        for (posture, (sequential, parallel)) in outcomes {
            let (sequential, parallel) = (sequential.unwrap(), parallel.unwrap());
            assert_eq!(
                parallel.solutions, sequential.solutions,
                "{posture}, {threads} threads"
            );
            assert_eq!(
                parallel.tried, sequential.tried,
                "{posture}, {threads} threads"
            );
            assert_eq!(
                parallel.steps, sequential.steps,
                "{posture}, {threads} threads"
            );
            assert!(
                parallel.end_states == sequential.end_states,
                "{posture}, {threads} threads: end states differ"
            );
            assert!(
                sequential.tried > POSTURES.len() as u64,
                "{posture}: no second level"
            );
            found += sequential.solutions.len();
        }
        assert!(found > 0, "no solutions to compare");
    }
}

/// First-level actions that command the same targets (Don't-Care primitives: `++++xx` and
/// `++++x0` from mid targets) are simulated once and mirrored by the parallel search too, with
/// the same outcome as the sequential search's.
#[test]
fn parallel_search_mirrors_coinciding_first_actions() {
    use minidog::primitives::{Primitive, commanded_targets, execute as execute_primitive};
    use nalgebra::{UnitQuaternion, Vector3};

    let actions: Vec<Primitive> = ["000000", "++++xx", "++++x0", "xxxx+0", "--++xx"]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let spec = SearchSpec {
        task: StandUpTask {
            actions: &actions,
            execute: |r: &mut Robot, p: &Primitive| execute_primitive(r, p, 0.6),
            commands: commanded_targets,
            criteria: StandCriteria::default(),
            gait: &gait,
        },
        depth: 3,
        record_end_states: true,
        store: None,
    };
    for (roll_deg, threads) in [(180.0, 1), (180.0, 3), (90.0, 3)] {
        let mut start = Robot::new(model.clone(), servo).unwrap();
        let (spawn, tilt) = model.spawn_pose();
        let roll = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), f64::to_radians(roll_deg));
        let mid = minidog::robot::MOTORS.map(|m| model.position(m, 0));
        start.place(spawn, tilt * roll, mid).unwrap();
        start.advance(1.0).unwrap();
        let firsts: Vec<_> = actions
            .iter()
            .map(|a| commanded_targets(&start, a))
            .collect();
        assert_eq!(firsts[1], firsts[2], "the first level has no twins");
        let (sequential, parallel) = both_searches(&model, &start.snapshot(), &spec, threads);
        let (sequential, parallel) = (sequential.unwrap(), parallel.unwrap());
        let what = format!("roll {roll_deg}, {threads} threads");
        assert_eq!(parallel.solutions, sequential.solutions, "{what}");
        assert_eq!(parallel.tried, sequential.tried, "{what}");
        assert_eq!(parallel.steps, sequential.steps, "{what}");
        assert!(
            parallel.end_states == sequential.end_states,
            "{what}: end states differ"
        );
        let mirrored = |s: &[usize]| s[0] == 2;
        assert!(
            sequential.end_states.iter().any(|(s, _)| mirrored(s)),
            "{what}: nothing under the mirrored action"
        );
    }
}

/// The parallel search fails with the error the sequential one meets first (the first in action
/// order), not with whichever task failed first: here the last first-level action fails at
/// once, and the first action's subtree fails later, at its second level.
#[test]
fn parallel_search_reports_the_first_error_in_action_order() {
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let initial =
        canonical_initial_states(&model, servo, &gait, &KnockdownParams::default(), 1, 60).unwrap();
    let (_, start) = initial.iter().next().expect("an initial state");
    let failing = POSTURES.len() - 1;
    let spec = SearchSpec {
        task: StandUpTask {
            actions: &POSTURES,
            execute: |r: &mut Robot, p: &[i8; 6]| {
                if *p == POSTURES[failing] {
                    let at = r.ticks();
                    return Err(minidog::mujoco::Error::Mujoco(format!(
                        "failed at tick {at}"
                    )));
                }
                execute(r, p)
            },
            commands: posture_targets,
            criteria: StandCriteria::default(),
            gait: &gait,
        },
        depth: 2,
        record_end_states: false,
        store: None,
    };
    let mut robot = Robot::new(model.clone(), servo).unwrap();
    robot.restore(&start.state).unwrap();
    let first_level = format!("MuJoCo error: failed at tick {}", robot.ticks());
    for threads in [1, 3] {
        let (sequential, parallel) = both_searches(&model, &start.state, &spec, threads);
        let (sequential, parallel) = (sequential.unwrap_err(), parallel.unwrap_err());
        assert_ne!(
            sequential.to_string(),
            first_level,
            "no deeper failure first"
        );
        assert_eq!(parallel, sequential, "{threads} threads");
    }
}

/// Depth 0 tries no sequence, sequentially and in parallel.
#[test]
fn depth_zero_tries_nothing() {
    let model = original_flat();
    let gait = GaitParams::builtin();
    let spec = SearchSpec {
        task: posture_task(&gait),
        depth: 0,
        record_end_states: true,
        store: None,
    };
    let start = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let (sequential, parallel) = both_searches(&model, &start.snapshot(), &spec, 2);
    let empty = SearchOutcome {
        solutions: Vec::new(),
        tried: 0,
        steps: 0,
        simulated_steps: 0,
        end_states: Vec::new(),
    };
    assert_eq!(sequential.unwrap(), empty);
    assert_eq!(parallel.unwrap(), empty);
}

/// A stop request (the runner's Ctrl-C or SIGTERM) ends a cell's search, its slope replays and
/// its learning at their next primitive with `Stopped`, which the grid counts as a cancelled
/// cell (stored nowhere, run again on resume); the same calls without a stop give results.
/// Here the flag is set by the search's own phase callback, as a signal arriving once the
/// search has begun.
#[test]
fn a_stop_request_ends_search_replays_and_learning_at_the_next_primitive() {
    use std::sync::atomic::{AtomicBool, Ordering};

    use minidog::cell::{self, CellSettings, Simulation};
    use minidog::experiment::CellError;
    use minidog::learning::{LearningError, LearningParams, StartBank, TransitionStore};
    use minidog::mujoco::Error;
    use minidog::primitives::Stop;
    use minidog::primitives::Vocabularies;

    let model = original_flat();
    let gait = GaitParams::builtin();
    let settings = CellSettings {
        depth: 2,
        sensitivity: false,
        ..CellSettings::default()
    };
    let knockdown = KnockdownParams::default();
    let initial =
        canonical_initial_states(&model, settings.servo, &gait, &knockdown, 1, 8).unwrap();
    let vocabularies = Vocabularies::builtin();
    let vocabulary = vocabularies.get("V1").unwrap();
    let flag = AtomicBool::new(false);
    let stopped = |e: &Error| matches!(e, Error::Stopped);
    // A store each: a search that finds every decision step stored executes nothing.
    let stores: [TransitionStore; 3] = Default::default();
    let sim = |k: usize, stop| Simulation {
        gait: &gait,
        settings: &settings,
        store: &stores[k],
        stop,
    };
    let never = cell::search_cell(
        vocabulary,
        &model,
        None,
        &initial,
        &sim(0, Stop::NEVER),
        |_| {},
    );
    let (flat, steps) = never.unwrap();
    assert!(steps.search > 0);

    let search = cell::search_cell(
        vocabulary,
        &model,
        None,
        &initial,
        &sim(1, Stop::on(&flag)),
        |_| flag.store(true, Ordering::Relaxed),
    );
    match search {
        Err(cell::AnalysisError::Simulation(e)) => assert!(stopped(&e), "{e}"),
        other => panic!("the search went on: {:?}", other.map(|_| ())),
    }
    let replays = cell::replay_cell(
        vocabulary,
        &model,
        &initial,
        &flat,
        &sim(2, Stop::on(&flag)),
        |_| {},
    );
    match replays {
        Err(cell::AnalysisError::Simulation(e)) => assert!(stopped(&e), "{e}"),
        other => panic!("the replays went on: {:?}", other.map(|_| ())),
    }
    let bank = StartBank::build(&model, settings.servo, &gait, &knockdown, 1, 6, &initial).unwrap();
    let params = LearningParams {
        seeds: 1,
        episodes: 4,
        ..LearningParams::default()
    };
    let learn = |stop| {
        let task = cell::learning_task(vocabulary, &model, &gait, &settings, &bank, &initial, stop);
        minidog::learning::learn(&task, &params, "V1")
    };
    assert!(learn(Stop::NEVER).is_ok());
    match learn(Stop::on(&flag)) {
        Err(LearningError::Mujoco(e)) => assert!(stopped(&e), "{e}"),
        other => panic!("the learning went on: {:?}", other.map(|_| ())),
    }
    assert_eq!(CellError::from(Error::Stopped), CellError::Cancelled);
}
