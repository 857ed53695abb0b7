//! Knockdown acceptance (docs/knockdown.md): the three heads differ in shape only, and the shape
//! decides which initial positions a knockdown can produce. The table below is the paper's
//! morphology: "the vertical head cannot roll over on the back, whereas the round head cannot
//! stand on the head or lying on the back".

use std::sync::Arc;

use minidog::robot::gait::{GaitParams, run_gait};
use minidog::robot::knockdown::{
    KnockdownParams, PushPlan, histogram, knock_down, knock_down_with, trial_seed,
};
use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MOTORS, Posture, Robot};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

use Posture::{Back, Head as OnHead, Left, Right};

/// Each head with the fallen postures it can rest in; the others must never occur.
const ALLOWED: [(Head, &[Posture]); 3] = [
    (Head::Original, &[OnHead, Left, Right, Back]),
    (Head::Vertical, &[OnHead, Left, Right]),
    (Head::Round, &[Left, Right]),
];

/// A possible class must make up at least this share of the toppled trials.
const MIN_SHARE: f64 = 0.05;

fn model(head: Head) -> Arc<RobotModel> {
    Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            head,
            Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    )
}

fn allowed(head: Head) -> &'static [Posture] {
    ALLOWED.iter().find(|(h, _)| *h == head).unwrap().1
}

#[test]
fn heads_differ_in_shape_only() {
    let reference = model(Head::Original);
    let mass = |m: &RobotModel| m.model.body_mass().iter().sum::<f64>();
    let com = |m: &Arc<RobotModel>| Robot::new(m.clone(), ServoParams::default()).unwrap().com();
    let head_shapes = |m: &RobotModel| -> Vec<[f64; 3]> {
        m.geom_head
            .iter()
            .map(|&g| m.model.geom_size()[g])
            .collect()
    };
    for head in [Head::Vertical, Head::Round] {
        let m = model(head);
        assert!(
            (mass(&m) - mass(&reference)).abs() < 1e-9,
            "{head}: mass {} vs {}",
            mass(&m),
            mass(&reference)
        );
        let d = (com(&m) - com(&reference)).norm();
        assert!(
            d < 1e-9,
            "{head}: centre of mass differs from the original's by {d} m"
        );
        assert_ne!(
            head_shapes(&m),
            head_shapes(&reference),
            "{head}: same head geoms as the original"
        );
    }
    assert!(
        (mass(&reference) - 1.12).abs() < 1e-9,
        "MiniDog6M weighs 1.12 kg, not {}",
        mass(&reference)
    );
}

#[test]
fn heads_do_not_touch_the_ground_while_running() {
    // Same masses and no head contact: the gait runs bitwise identically with every head.
    let distance = |head| {
        let mut robot = Robot::new(model(head), ServoParams::default()).unwrap();
        run_gait(&mut robot, &GaitParams::builtin(), 3.0)
            .unwrap()
            .distance_m
    };
    let reference = distance(Head::Original);
    for head in [Head::Vertical, Head::Round] {
        assert_eq!(
            distance(head),
            reference,
            "{head} changes the run: its head touches the ground"
        );
    }
}

#[test]
fn knockdown_histogram_matches_head_morphology() {
    const TRIALS: u64 = 60;
    let params = KnockdownParams::default();
    let gait = GaitParams::builtin();
    let histograms = std::thread::scope(|s| {
        let runs: Vec<_> = ALLOWED
            .iter()
            .map(|&(head, _)| {
                let gait = &gait;
                let params = &params;
                s.spawn(move || {
                    (
                        head,
                        histogram(
                            &model(head),
                            ServoParams::default(),
                            gait,
                            params,
                            TRIALS,
                            1,
                        )
                        .unwrap(),
                    )
                })
            })
            .collect();
        runs.into_iter()
            .map(|r| r.join().unwrap())
            .collect::<Vec<_>>()
    });
    for (head, h) in histograms {
        let summary = format!("{head}: {:?}, unsettled {}", h.counts, h.unsettled);
        assert!(
            h.toppled() >= TRIALS / 2,
            "{summary}: the pushes topple too few robots to judge the shares"
        );
        assert!(
            h.unsettled <= TRIALS / 20,
            "{summary}: too many trials did not come to rest"
        );
        assert!(
            h.min_margin > 0.1,
            "{summary}: a rest lay within {:.3} of a class boundary",
            h.min_margin
        );
        for posture in Posture::FALLEN {
            if allowed(head).contains(&posture) {
                let share = h.share_of_toppled(posture);
                assert!(
                    share >= MIN_SHARE,
                    "{summary}: {posture} is {:.1}% of the toppled trials",
                    100.0 * share
                );
            } else {
                assert_eq!(
                    h.count(posture),
                    0,
                    "{summary}: {posture} is impossible for the {head} head"
                );
            }
        }
    }
}

/// Drops the robot just above the ground in `drops` uniformly random orientations, all motors
/// mid (as the fall reflex leaves them), and returns the postures it comes to rest in.
fn drop_postures(head: Head, drops: usize, seed: u64) -> Vec<Posture> {
    let m = model(head);
    let mid = MOTORS.map(|motor| m.position(motor, 0));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut gauss = || {
        let (u, v): (f64, f64) = (
            rng.random_range(1e-12..1.0),
            rng.random_range(0.0..std::f64::consts::TAU),
        );
        (-2.0 * u.ln()).sqrt() * v.cos()
    };
    (0..drops)
        .map(|_| {
            let q = UnitQuaternion::from_quaternion(Quaternion::new(
                gauss(),
                gauss(),
                gauss(),
                gauss(),
            ));
            let mut robot = Robot::new(m.clone(), ServoParams::default()).unwrap();
            let mut z = 0.6;
            loop {
                robot.place(Vector3::new(0.0, 0.0, z), q, mid).unwrap();
                if robot.data().contacts().next().is_some() {
                    break;
                }
                z -= 0.005;
            }
            robot
                .place(Vector3::new(0.0, 0.0, z + 0.01), q, mid)
                .unwrap();
            robot.advance(5.0).unwrap();
            let (v, w) = robot.root_speed();
            assert!(
                v < 0.01 && w < 0.05,
                "{head}: still moving 5 s after the drop ({v} m/s, {w} rad/s)"
            );
            robot.posture()
        })
        .collect()
}

#[test]
fn impossible_postures_are_no_rest_states() {
    // Independent of pushes and gait: from anywhere, the robot only comes to rest in the
    // postures its head allows, and every allowed one is reachable.
    for (head, allowed) in ALLOWED {
        let rests = drop_postures(head, 80, 7);
        for posture in Posture::FALLEN {
            let n = rests.iter().filter(|&&p| p == posture).count();
            if allowed.contains(&posture) {
                assert!(n > 0, "{head}: no drop came to rest on {posture}");
            } else {
                assert_eq!(
                    n, 0,
                    "{head}: {n} drops came to rest on {posture}, which the head should rule out"
                );
            }
        }
    }
}

#[test]
fn symmetric_pushes_do_not_leave_the_robot_balanced_on_an_impossible_face() {
    // Pushes straight ahead or back keep a run mirror-symmetric, so a robot thrown onto its
    // crest or shell could balance there for ever in simulation. Such a balance is no rest: the
    // settling nudge must tip it off.
    let gait = GaitParams::builtin();
    let params = KnockdownParams {
        max_pushes: 1,
        ..Default::default()
    };
    for (head, allowed) in ALLOWED
        .into_iter()
        .filter(|(head, _)| *head != Head::Original)
    {
        let m = model(head);
        for azimuth_deg in [0.0, 180.0] {
            for elevation_deg in [10.0, 40.0] {
                for magnitude_n in [14.0, 20.0, 25.0] {
                    for run_before_push_s in [1.0, 1.2] {
                        let plan = PushPlan {
                            run_before_push_s,
                            magnitude_n,
                            azimuth_deg,
                            elevation_deg,
                        };
                        let mut robot = Robot::new(m.clone(), ServoParams::default()).unwrap();
                        let o = knock_down_with(&mut robot, &gait, &params, || plan).unwrap();
                        assert!(
                            o.posture == Posture::Upright || allowed.contains(&o.posture),
                            "{head}: {plan:?} left it on {} (settled {})",
                            o.posture,
                            o.settled
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn knockdown_is_deterministic() {
    let m = model(Head::Original);
    let (gait, params) = (GaitParams::builtin(), KnockdownParams::default());
    let run = |seed| {
        let mut robot = Robot::new(m.clone(), ServoParams::default()).unwrap();
        let outcome = knock_down(&mut robot, &gait, &params, seed).unwrap();
        (outcome, robot.snapshot())
    };
    let seed = trial_seed(1, 3);
    let (first, first_state) = run(seed);
    let (again, again_state) = run(seed);
    assert_eq!(first, again);
    assert_eq!(
        first_state, again_state,
        "same outcome but a different final state"
    );
    let (other, _) = run(trial_seed(2, 3));
    assert_ne!(first.push, other.push, "another seed drew the same push");
}

/// With the default fall reflex a toppled robot rests with every motor's target at mid, which
/// is where a stand-up sequence starts (a first primitive's Don't-Care keeps mid, not a gait
/// angle; docs/search.md).
#[test]
fn a_toppled_robot_rests_with_the_motors_at_mid() {
    let m = model(Head::Original);
    let (gait, params) = (GaitParams::builtin(), KnockdownParams::default());
    let mid = MOTORS.map(|motor| m.position(motor, 0));
    let toppled = (0..20)
        .find_map(|trial| {
            let mut robot = Robot::new(m.clone(), ServoParams::default()).unwrap();
            let outcome = knock_down(&mut robot, &gait, &params, trial_seed(1, trial)).unwrap();
            (outcome.posture != Posture::Upright).then_some((outcome, robot.targets()))
        })
        .expect("a trial of 20 toppled");
    assert_eq!(toppled.0.held_targets, mid);
    assert_eq!(toppled.1, mid);
}

/// A trial resumed from the shared run-up ends bitwise where the same trial simulated from the
/// start ends, on flat ground and on a slope, while simulating less; so do the trials the
/// canonical states and the start bank draw from `Knockdowns`.
#[test]
fn trials_from_the_shared_run_up_equal_trials_from_the_start() {
    use minidog::robot::initial::Knockdowns;
    use minidog::robot::knockdown::{RunUp, knock_down_from};
    let (gait, params, servo) = (
        GaitParams::builtin(),
        KnockdownParams::default(),
        ServoParams::default(),
    );
    for ground in [Ground::FLAT, "down30".parse::<Ground>().unwrap()] {
        let m = Arc::new(
            RobotModel::load(
                &MjcfSource::builtin(),
                Head::Vertical,
                ground,
                PhysicsOverrides::default(),
            )
            .unwrap(),
        );
        let run_up =
            RunUp::record(&mut Robot::new(m.clone(), servo).unwrap(), &gait, &params).unwrap();
        let mut knockdowns = Knockdowns::new(&m, servo, &gait, &params, 5);
        let mut direct_total = 0;
        for trial in 0..6 {
            let seed = trial_seed(5, trial);
            let run = |run_up: Option<&RunUp>| {
                let mut robot = Robot::new(m.clone(), servo).unwrap();
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                let outcome =
                    knock_down_from(&mut robot, run_up, &gait, &params, || params.draw(&mut rng))
                        .unwrap();
                (outcome, robot.snapshot(), robot.steps())
            };
            let (direct, direct_state, direct_steps) = run(None);
            direct_total += direct_steps;
            let (resumed, resumed_state, resumed_steps) = run(Some(&run_up));
            assert_eq!(direct, resumed, "{ground} trial {trial}");
            assert_eq!(
                direct_state, resumed_state,
                "{ground} trial {trial}: end state"
            );
            assert!(
                resumed_steps < direct_steps,
                "{ground} trial {trial}: {resumed_steps} steps resumed, {direct_steps} direct"
            );
            let mut robot = Robot::new(m.clone(), servo).unwrap();
            assert_eq!(
                knock_down(&mut robot, &gait, &params, seed).unwrap(),
                direct,
                "{ground} trial {trial}: knock_down"
            );
            let end = knockdowns.trial(trial).unwrap().unwrap();
            assert_eq!(end.outcome, direct, "{ground} trial {trial}: Knockdowns");
            assert_eq!(
                end.state, direct_state,
                "{ground} trial {trial}: Knockdowns state"
            );
        }
        // Step accounting: as defined, the trials cost what simulating each from the start
        // costs; simulated, the run-up once and less per trial.
        let defined = knockdowns.as_defined(6);
        let simulated = knockdowns.simulated();
        assert_eq!(defined.run_up + defined.trials, direct_total, "{ground}");
        assert!(
            defined.run_up > 0 && defined.trials > 0,
            "{ground}: {defined:?}"
        );
        assert!(
            simulated.run_up + simulated.trials < direct_total,
            "{ground}: simulated {simulated:?} vs {direct_total} as defined"
        );
    }
}

/// The canonical states and the start bank are the same whether the trials run on one thread
/// or in parallel on three (a parallel scan simulates trials ahead of need and still takes
/// the lowest trial of each class), and so is their step count as defined.
#[test]
fn initial_states_and_bank_do_not_depend_on_the_thread_count() {
    use minidog::cell::{CellSettings, initial_states_and_bank};
    let gait = GaitParams::builtin();
    let settings = CellSettings {
        initial_trials: 40,
        ..CellSettings::default()
    };
    for head in [Head::Original, Head::Round] {
        let m = model(head);
        let prepare = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| initial_states_and_bank(&m, &gait, &settings, 3, true).unwrap())
        };
        let (one, three) = (prepare(1), prepare(3));
        assert_eq!(
            one.states.keys().collect::<Vec<_>>(),
            three.states.keys().collect::<Vec<_>>(),
            "{head}"
        );
        for (posture, a) in &one.states {
            let b = &three.states[posture];
            assert_eq!(
                (a.trial, a.outcome),
                (b.trial, b.outcome),
                "{head} {posture}"
            );
            assert_eq!(a.state, b.state, "{head} {posture}: state");
        }
        let (ba, bb) = (one.bank.unwrap(), three.bank.unwrap());
        assert_eq!(ba.counts(), bb.counts(), "{head}: bank");
        assert!(
            ba.states
                .iter()
                .zip(&bb.states)
                .all(|(x, y)| x.trial == y.trial && x.state == y.state),
            "{head}: bank states"
        );
        assert_eq!(one.as_defined, three.as_defined, "{head}: steps as defined");
        assert!(
            one.simulated.trials <= three.simulated.trials,
            "{head}: one thread simulates nothing ahead of need"
        );
    }
}
