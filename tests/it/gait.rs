//! Acceptance of the running gait (`experiments/gait.yaml`, docs/gait.md): on flat ground every
//! head runs forward at a minimum speed for 30 s without falling, and on every ground of the
//! paper every head stays on its feet for 10 s.

use std::sync::Arc;

use minidog::robot::gait::{GaitParams, GaitReport, run_gait};
use minidog::robot::model::PhysicsOverrides;
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MOTORS, MjcfSource, Robot, RobotModel};

/// What a run must achieve.
#[derive(Debug, Clone, Copy)]
enum Expect {
    /// Forward (+x) at no less than this many body lengths per second, without falling.
    RunsForward(f64),
    /// Never leaves the Upright posture.
    StaysUp,
}

const ALL: &[Head] = &Head::ALL;

/// (heads, ground, seconds, expectation): the acceptance table.
const CASES: &[(&[Head], &str, f64, Expect)] = &[
    (ALL, "flat", 30.0, Expect::RunsForward(1.0)),
    (ALL, "up22", 10.0, Expect::StaysUp),
    (ALL, "down22", 10.0, Expect::StaysUp),
    (ALL, "left22", 10.0, Expect::StaysUp),
    (ALL, "right22", 10.0, Expect::StaysUp),
    (ALL, "up30", 10.0, Expect::StaysUp),
    (ALL, "down30", 10.0, Expect::StaysUp),
    (ALL, "left30", 10.0, Expect::StaysUp),
    (ALL, "right30", 10.0, Expect::StaysUp),
];

fn run(head: Head, ground: Ground, seconds: f64) -> GaitReport {
    let model = RobotModel::load(
        &MjcfSource::builtin(),
        head,
        ground,
        PhysicsOverrides::default(),
    )
    .expect("model loads");
    let mut robot = Robot::new(Arc::new(model), ServoParams::default()).expect("robot");
    run_gait(&mut robot, &GaitParams::builtin(), seconds).expect("simulation does not diverge")
}

/// Why a report misses its expectation, if it does.
fn check(report: &GaitReport, expect: Expect) -> Option<String> {
    if report.fell {
        return Some(format!(
            "fell at {:.2} s",
            report.fell_at_s.expect("a fall has a time")
        ));
    }
    match expect {
        Expect::StaysUp => None,
        Expect::RunsForward(min_body_lengths_per_s) => {
            if report.distance_m <= 0.0 {
                Some(format!("ran backwards ({:.3} m)", report.distance_m))
            } else if report.body_lengths_per_s < min_body_lengths_per_s {
                Some(format!(
                    "too slow: {:.2} < {min_body_lengths_per_s} body lengths/s",
                    report.body_lengths_per_s
                ))
            } else {
                None
            }
        }
    }
}

#[test]
fn gait_meets_acceptance_on_every_head_and_ground() {
    let mut failures = vec![];
    let mut rows = 0;
    for &(heads, ground, seconds, expect) in CASES {
        let ground: Ground = ground.parse().expect("ground name");
        for &head in heads {
            let report = run(head, ground, seconds);
            rows += 1;
            // A fall has a time and a time means a fall; the time lies inside the run (up to
            // one 10 ms control tick of rounding).
            assert_eq!(
                report.fell,
                report.fell_at_s.is_some(),
                "{head}/{ground}: {report:?}"
            );
            if let Some(at) = report.fell_at_s {
                assert!(
                    (0.0..=seconds + 0.011).contains(&at),
                    "{head}/{ground}: fall time {at}"
                );
            }
            if let Some(why) = check(&report, expect) {
                failures.push(format!("{head}/{ground} ({seconds} s): {why}; {report:?}"));
            }
        }
    }
    assert_eq!(rows, 27, "the table covers three heads on nine grounds");
    assert!(
        failures.is_empty(),
        "gait acceptance failed:\n{}",
        failures.join("\n")
    );
}

/// The table covers exactly the paper's nine grounds, so a renamed ground cannot drop out.
#[test]
fn table_covers_the_paper_grounds() {
    let mut names: Vec<String> = CASES
        .iter()
        .map(|c| c.1.parse::<Ground>().expect("ground name").name())
        .collect();
    let mut paper: Vec<String> = Ground::paper_set().iter().map(Ground::name).collect();
    names.sort();
    paper.sort();
    assert_eq!(names, paper);
}

/// The built-in gait stays inside every motor's range, so no sinusoid is silently clipped.
#[test]
fn gait_targets_stay_within_motor_ranges() {
    let gait = GaitParams::builtin();
    let model = RobotModel::load(
        &MjcfSource::builtin(),
        Head::Original,
        Ground::FLAT,
        PhysicsOverrides::default(),
    )
    .expect("model loads");
    // 2 s in 2 ms steps: several strides of every motor.
    for k in 0..1000 {
        let t = k as f64 * 0.002;
        let targets = gait.targets(t);
        for m in MOTORS {
            let [lo, hi] = model.range[m.index()];
            let a = targets[m.index()];
            assert!(
                a.is_finite() && lo <= a && a <= hi,
                "{m} target {:.1}° outside [{:.0}°, {:.0}°] at t = {t}",
                a.to_degrees(),
                lo.to_degrees(),
                hi.to_degrees()
            );
        }
    }
}
