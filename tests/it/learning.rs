//! Q(λ) learning on the real MiniDog6M: deterministic, well-formed, and agreeing with the search
//! on what a successful sequence is.

use crate::common::{POSTURES, original_flat, posture_task};

use minidog::learning::{
    Ending, Environment, LearningParams, LearningTask, StandUpEnv, StartBank, TaskSpec,
    TransitionStore, default_state, learn, learn_with, observing_store, rank_learning_progress,
};
use minidog::robot::gait::GaitParams;
use minidog::robot::initial::canonical_initial_states;
use minidog::robot::knockdown::KnockdownParams;
use minidog::robot::servo::ServoParams;
use minidog::robot::{Posture, Robot};
use minidog::search::{SearchSpec, tree_search};

#[test]
fn learning_is_deterministic_well_formed_and_agrees_with_search() {
    let model = original_flat();
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let knockdown = KnockdownParams::default();
    // Few trials keep the test fast; they still give more than one initial position.
    let canonical = canonical_initial_states(&model, servo, &gait, &knockdown, 1, 8).unwrap();
    assert!(canonical.len() >= 2, "{:?}", canonical.keys());
    let bank = StartBank::build(&model, servo, &gait, &knockdown, 1, 6, &canonical).unwrap();
    // Every canonical state is in the bank, and everything in it is toppled.
    for (posture, initial) in &canonical {
        assert!(
            bank.states
                .iter()
                .any(|s| s.trial == initial.trial && s.posture == *posture),
            "{posture}"
        );
    }
    assert!(bank.states.iter().all(|s| s.posture != Posture::Upright));

    let task = LearningTask {
        task: posture_task(&gait),
        model: &model,
        servo,
        bank: &bank,
        evaluation: &canonical,
    };
    let params = LearningParams {
        seeds: 2,
        episodes: 6,
        eval_every: 3,
        max_steps: 4,
        ..LearningParams::default()
    };
    let parallel = learn(&task, &params, "four").unwrap();
    let sequential = learn(
        &task,
        &LearningParams {
            parallel: false,
            ..params.clone()
        },
        "four",
    )
    .unwrap();
    // Bitwise: the JSON prints every float exactly.
    let json = serde_json::to_string(&parallel).unwrap();
    assert_eq!(json, serde_json::to_string(&sequential).unwrap());
    // The transition store changes what is simulated, never what is learned or counted.
    let cache = observing_store(&params.state, TransitionStore::DEFAULT_BUDGET);
    let longer = LearningParams {
        episodes: 24,
        parallel: false,
        ..params.clone()
    };
    let cached = learn_with(&task, &longer, "four", Some(&cache)).unwrap();
    let uncached = learn_with(&task, &longer, "four", None).unwrap();
    assert_eq!(
        serde_json::to_string(&cached).unwrap(),
        serde_json::to_string(&uncached).unwrap()
    );
    assert!(cache.saved_steps() > 0, "24 episodes repeat some paths");
    assert!(cache.saved_steps() < cached.mj_steps);
    // The seeds are really different runs.
    let (a, b) = (&parallel.runs[0], &parallel.runs[1]);
    assert!(a.start != b.start || a.actions != b.actions || a.ending != b.ending);

    // Well-formed.
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    for key in [
        "vocabulary",
        "head",
        "ground",
        "episodes_to_full_success",
        "success_curve",
        "auc",
    ] {
        assert!(value.get(key).is_some(), "missing {key}");
    }
    assert_eq!(value["head"], "original");
    assert_eq!(value["ground"], "flat");
    let r = &parallel;
    assert_eq!(r.success_curve.len(), 6);
    assert_eq!(r.episodes_to_full_success.len(), 2);
    assert_eq!(r.eval_episodes, vec![0, 3, 6]);
    let mean = r.success_curve.iter().sum::<f64>() / 6.0;
    assert!((r.auc - mean).abs() < 1e-12);
    assert_eq!(r.endings.values().sum::<usize>(), 12);
    for run in &r.runs {
        for i in 0..6 {
            assert_eq!(run.success[i], run.ending[i] == Ending::Running);
            assert!(run.actions[i] >= 1 && run.actions[i] <= 4);
            if run.ending[i] == Ending::StepLimit {
                assert_eq!(run.actions[i], 4);
            }
            let sr = (0..2).filter(|&s| r.runs[s].success[i]).count() as f64 / 2.0;
            assert_eq!(r.success_curve[i], sr);
        }
        for e in &run.evaluations {
            let postures: Vec<_> = e.runs.iter().map(|g| g.posture).collect();
            assert_eq!(postures, r.initial_positions);
            let solved = e
                .runs
                .iter()
                .filter(|g| g.ending == Ending::Running)
                .count();
            assert_eq!(e.success, solved as f64 / e.runs.len() as f64);
        }
        let first_full = run
            .evaluations
            .iter()
            .find(|e| e.success == 1.0)
            .map(|e| e.after_episodes);
        assert_eq!(run.episodes_to_full_success, first_full);
    }
    assert_eq!(rank_learning_progress(std::slice::from_ref(r)), vec![1]);

    // What the search calls a solution is a successful episode, step by step.
    let (posture, start) = canonical.iter().next().unwrap();
    let mut robot = Robot::new(model.clone(), servo).unwrap();
    robot.restore(&start.state).unwrap();
    let found = tree_search(
        &mut robot,
        &SearchSpec {
            task: posture_task(&gait),
            depth: 2,
            record_end_states: false,
            store: None,
        },
    )
    .unwrap();
    let state = default_state();
    let spec = TaskSpec {
        task: posture_task(&gait),
        state: &state,
        rewards: Default::default(),
        max_steps: 2,
    };
    let mut env = StandUpEnv::new(robot, &spec);
    let mut checked = 0;
    for first in 0..POSTURES.len() {
        for second in 0..POSTURES.len() {
            env.reset(&start.state).unwrap();
            let t1 = env.step(first).unwrap();
            let solved_at = |len: usize| {
                found
                    .solutions
                    .iter()
                    .any(|s| s.len() == len && s[0] == first && (len == 1 || s[1] == second))
            };
            if solved_at(1) {
                assert!(t1.terminal && t1.success && t1.reward == 150.0, "{posture}");
                continue;
            }
            assert!(
                !t1.success,
                "{posture}: [{first}] succeeded, search disagrees"
            );
            if t1.terminal {
                continue; // stood but fell while running
            }
            assert_eq!(t1.reward, 0.0);
            let t2 = env.step(second).unwrap();
            assert!(t2.terminal);
            assert_eq!(t2.success, solved_at(2), "{posture}: [{first}, {second}]");
            assert_eq!(env.ending() == Some(Ending::Running), t2.success);
            checked += 1;
        }
    }
    assert!(checked >= 8, "{checked}");

    let b = minidog::bench::learning_speed(&task, &params, 2, 1).unwrap();
    assert!(b.episodes_per_s > 0.0 && b.mj_steps > 0);
    assert!(b.identical_runs);
    assert!(b.robot_replay_s > 0.0 && b.robot_step_ratio > 0.0);
    assert!(b.share_outside_mj_step < 1.0 && b.share_learner < 1.0);
}
