//! The worked examples of docs/standing.md: what the stand judgement decides, and how long it
//! settles before deciding.

use crate::common;

use minidog::robot::gait::GaitParams;
use minidog::robot::servo::ServoParams;
use minidog::robot::stand::{Achievement, StandCriteria};
use minidog::robot::{MOTORS, Posture, Robot};
use nalgebra::{UnitQuaternion, Vector3};

/// How a worked example puts the robot before judging.
enum Start {
    /// Spawned on its feet and held at mid for 1.5 s: at rest when judged.
    StandingStill,
    /// Motors mid, released at rest with the torso this many metres above where the spawn pose
    /// puts it (the spawn pose itself is about 3.7 cm above its standing height): it lands
    /// and bounces.
    Dropped(f64),
    /// Motors mid, rolled this many degrees about its long axis, at rest.
    Rolled(f64),
}

struct Example {
    name: &'static str,
    start: Start,
    /// `still_speed` of the criteria (`[0, 0]` disables the early end of the settling).
    still_speed: [f64; 2],
    achievement: Achievement,
    /// Control ticks the settling may take: [at least, at most].
    settle_ticks: [u64; 2],
}

const STILL: [f64; 2] = [0.01, 0.05];

#[test]
fn worked_examples() {
    let examples = [
        Example {
            name: "lying on the left side: quick rejection",
            start: Start::Rolled(-90.0),
            still_speed: STILL,
            achievement: Achievement::Fallen,
            settle_ticks: [0, 0],
        },
        Example {
            name: "already still when the hold ends: no settling",
            start: Start::StandingStill,
            still_speed: STILL,
            achievement: Achievement::Running,
            settle_ticks: [0, 0],
        },
        Example {
            name: "the same with the early end disabled: the whole 1 s",
            start: Start::StandingStill,
            still_speed: [0.0, 0.0],
            achievement: Achievement::Running,
            settle_ticks: [100, 100],
        },
        Example {
            name: "set down 1.2 cm above its standing height: settles until still, before 1 s",
            start: Start::Dropped(-0.025),
            still_speed: STILL,
            achievement: Achievement::Running,
            settle_ticks: [11, 99],
        },
        Example {
            name: "dropped from 8.7 cm: still bouncing after 1 s, judged then",
            start: Start::Dropped(0.05),
            still_speed: STILL,
            achievement: Achievement::Running,
            settle_ticks: [100, 100],
        },
        Example {
            name: "tips over while settling: fallen at once",
            start: Start::Rolled(44.0),
            still_speed: STILL,
            achievement: Achievement::Fallen,
            settle_ticks: [1, 99],
        },
    ];
    let model = common::original_flat();
    let gait = GaitParams::builtin();
    for example in examples {
        let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
        let mid = MOTORS.map(|m| model.position(m, 0));
        let (spawn, tilt) = model.spawn_pose();
        match example.start {
            Start::StandingStill => robot.advance(1.5).unwrap(),
            Start::Dropped(dz) => robot
                .place(spawn + Vector3::new(0.0, 0.0, dz), tilt, mid)
                .unwrap(),
            Start::Rolled(deg) => {
                let roll = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), deg.to_radians());
                robot.place(spawn, tilt * roll, mid).unwrap();
            }
        }
        let criteria = StandCriteria {
            still_speed: example.still_speed,
            ..StandCriteria::default()
        };
        let run_ticks = robot.ticks_for(criteria.run_s);
        let start = robot.ticks();
        let achievement = criteria.judge(&mut robot, &gait).unwrap();
        let judged = robot.ticks() - start;
        let settled = if achievement == Achievement::Running {
            judged - run_ticks
        } else {
            judged
        };
        assert_eq!(
            achievement,
            example.achievement,
            "{}: settled {settled} ticks, ended {}",
            example.name,
            robot.posture()
        );
        let [lo, hi] = example.settle_ticks;
        assert!(
            (lo..=hi).contains(&settled),
            "{}: settled {settled} ticks, expected {lo}..={hi}",
            example.name
        );
        if example.achievement == Achievement::Fallen && lo > 0 {
            assert_ne!(robot.posture(), Posture::Upright, "{}", example.name);
        }
    }
}
