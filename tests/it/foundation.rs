//! The physical substrate: models, servos, snapshots, MuJoCo errors and divergence.

use std::path::Path;
use std::sync::Arc;

use crate::common;

use minidog::mujoco::{self, Data, Model};
use minidog::robot::gait::GaitParams;
use minidog::robot::model::{MjcfSource, ModelError, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MOTORS, Motor, Robot};

fn load(head: Head, ground: Ground, overrides: PhysicsOverrides) -> Arc<RobotModel> {
    Arc::new(RobotModel::load(&MjcfSource::builtin(), head, ground, overrides).unwrap())
}

#[test]
fn every_head_on_every_ground_loads_and_stands() {
    for head in Head::ALL {
        for ground in Ground::paper_set() {
            let mut robot = Robot::new(
                load(head, ground, PhysicsOverrides::default()),
                ServoParams::default(),
            )
            .unwrap();
            robot.advance(0.5).unwrap();
            assert_eq!(
                robot.posture(),
                minidog::robot::Posture::Upright,
                "{head} on {ground}"
            );
            assert!(
                robot.torso_height() > 0.08,
                "{head} on {ground}: torso at {}",
                robot.torso_height()
            );
        }
    }
}

#[test]
fn motor_ranges_are_documented_values() {
    let model = load(Head::Original, Ground::FLAT, PhysicsOverrides::default());
    let deg = |m: Motor| model.range[m.index()].map(f64::to_degrees);
    for (motor, expected) in [
        (Motor::FrontLeft, [-135.0, 135.0]),
        (Motor::FrontRight, [-135.0, 135.0]),
        (Motor::HindLeft, [-135.0, 135.0]),
        (Motor::HindRight, [-135.0, 135.0]),
        (Motor::Bend, [-45.0, 45.0]),
        (Motor::Twist, [-90.0, 90.0]),
    ] {
        let got = deg(motor);
        assert!(
            (got[0] - expected[0]).abs() < 1e-9 && (got[1] - expected[1]).abs() < 1e-9,
            "{motor}: {got:?}"
        );
    }
}

/// Each motor, alone, reaches −, + and 0 within its servo time (the slew time of the move plus
/// 0.25 s for the position loop to settle), in zero gravity so the legs swing freely.
#[test]
fn each_motor_reaches_its_three_positions_within_servo_time() {
    let overrides = PhysicsOverrides {
        gravity: Some([0.0; 3]),
        ..PhysicsOverrides::default()
    };
    let model = load(Head::Original, Ground::FLAT, overrides);
    let servo = ServoParams::default();
    for motor in MOTORS {
        let mut robot = Robot::new(model.clone(), servo).unwrap();
        let mut current = model.position(motor, 0);
        for level in [-1i8, 1, 0] {
            let goal = model.position(motor, level);
            let mut targets = robot.targets();
            targets[motor.index()] = goal;
            robot.set_targets(targets);
            let servo_time = (goal - current).abs() / servo.speed_rad_s + 0.25;
            robot.advance(servo_time).unwrap();
            let angle = robot.motor_angles()[motor.index()];
            assert!(
                (angle - goal).abs() < 3f64.to_radians(),
                "{motor} to level {level}: {:.1}° after {servo_time:.2} s, wanted {:.1}°",
                angle.to_degrees(),
                goal.to_degrees()
            );
            current = goal;
        }
    }
}

#[test]
fn robot_snapshot_replays_bitwise_through_contacts() {
    let model = load(Head::Original, Ground::FLAT, PhysicsOverrides::default());
    let gait = GaitParams::builtin();
    let mut robot = Robot::new(model, ServoParams::default()).unwrap();
    robot.advance(0.5).unwrap();
    for _ in 0..50 {
        robot.set_targets(gait.targets(robot.time()));
        robot.tick().unwrap();
    }
    let snapshot = robot.snapshot();
    let run = |robot: &mut Robot| -> Vec<u64> {
        let mut trace = Vec::new();
        for _ in 0..200 {
            robot.set_targets(gait.targets(robot.time()));
            robot.tick().unwrap();
            trace.extend(
                robot
                    .data()
                    .qpos()
                    .iter()
                    .chain(robot.data().qvel())
                    .map(|v| v.to_bits()),
            );
        }
        trace
    };
    let first = run(&mut robot);
    robot.restore(&snapshot).unwrap();
    let second = run(&mut robot);
    assert_eq!(first, second);
}

fn resident_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4
}

/// Thousands of MuJoCo errors: each is an `Err`, the process survives with flat memory, a
/// healthy simulation keeps stepping, and no MUJOCO_LOG.TXT is written. The memory is the
/// process's, so the test runs alone in a child process: beside it, the other tests' threads
/// would count too.
#[test]
fn forced_mujoco_errors_are_contained() {
    if !common::alone("foundation::forced_mujoco_errors_are_contained") {
        return;
    }
    let boxes: String = (0..8)
        .map(|i| {
            format!(
                r#"<body pos="{} 0 .12"><freejoint/><geom type="box" size=".1 .1 .1"/></body>"#,
                0.21 * i as f64
            )
        })
        .collect();
    let xml = format!(
        r#"<mujoco><size memory="16K"/><worldbody><geom type="plane" size="5 5 .1"/>{boxes}</worldbody></mujoco>"#
    );
    let tiny = Arc::new(Model::from_xml_str(&xml).unwrap());
    let model = load(Head::Round, Ground::FLAT, PhysicsOverrides::default());
    let mut healthy = Robot::new(model, ServoParams::default()).unwrap();
    let force = |n: usize| {
        for _ in 0..n {
            assert!(matches!(
                Data::new(tiny.clone()),
                Err(mujoco::Error::Mujoco(_))
            ));
        }
    };
    force(500);
    let before = resident_kib();
    for _ in 0..10 {
        force(500);
        healthy.tick().unwrap();
    }
    let growth = resident_kib().saturating_sub(before);
    assert!(
        growth < 2048,
        "resident memory grew by {growth} KiB over 5000 errors"
    );
    assert!(healthy.time() > 0.0);
    assert!(!Path::new("MUJOCO_LOG.TXT").exists());
}

#[test]
fn huge_timestep_is_a_divergence_error() {
    let overrides = PhysicsOverrides {
        timestep: Some(0.2),
        ..PhysicsOverrides::default()
    };
    let model = load(Head::Original, Ground::FLAT, overrides);
    let mut robot = Robot::new(
        model,
        ServoParams {
            control_period_s: 0.2,
            ..ServoParams::default()
        },
    )
    .unwrap();
    let gait = GaitParams::builtin();
    let result = (0..500).try_for_each(|_| {
        robot.set_targets(gait.targets(robot.time()));
        robot.tick()
    });
    assert!(
        matches!(result, Err(mujoco::Error::Diverged { .. })),
        "{result:?}"
    );
}

/// A copy of mjcf/ in a temporary folder, with one file replaced.
fn mjcf_copy_with(name: &str, file: &str, contents: Option<&str>) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("minidog-mjcf-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("heads")).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    for rel in [
        "minidog6m.xml",
        "heads/original.xml",
        "heads/vertical.xml",
        "heads/round.xml",
    ] {
        std::fs::copy(src.join(rel), dir.join(rel)).unwrap();
    }
    match contents {
        Some(text) => std::fs::write(dir.join(file), text).unwrap(),
        None => std::fs::remove_file(dir.join(file)).unwrap(),
    }
    dir
}

#[test]
fn bad_mjcf_gives_clear_errors() {
    let robot_xml =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/minidog6m.xml"))
            .unwrap();

    // Malformed XML: MuJoCo's own message, with its line.
    let dir = mjcf_copy_with(
        "malformed",
        "minidog6m.xml",
        Some(&robot_xml.replacen("</worldbody>", "", 1)),
    );
    let source = MjcfSource::from_dir(&dir).unwrap();
    let err = RobotModel::load(
        &source,
        Head::Original,
        Ground::FLAT,
        PhysicsOverrides::default(),
    )
    .err()
    .unwrap();
    let text = err.to_string();
    assert!(
        matches!(err, ModelError::Mujoco(mujoco::Error::Load { .. })),
        "{text}"
    );
    assert!(
        text.contains("XML")
            && text.to_lowercase().contains("line number=")
            && text.contains("minidog6m.xml"),
        "{text}"
    );

    // A missing file names the path.
    let dir = mjcf_copy_with("missing", "heads/round.xml", None);
    let err = MjcfSource::from_dir(&dir).err().unwrap().to_string();
    assert!(err.contains("heads/round.xml"), "{err}");

    // A required joint missing: say which.
    let renamed = robot_xml.replace(
        "name=\"twist\" type=\"hinge\"",
        "name=\"roll\" type=\"hinge\"",
    );
    assert_ne!(renamed, robot_xml);
    let dir = mjcf_copy_with(
        "incomplete",
        "minidog6m.xml",
        Some(&renamed.replace("joint=\"twist\"", "joint=\"roll\"")),
    );
    let source = MjcfSource::from_dir(&dir).unwrap();
    let err = RobotModel::load(
        &source,
        Head::Original,
        Ground::FLAT,
        PhysicsOverrides::default(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("joint named 'twist'"), "{err}");
}
