//! Drop test: releases the robot just above flat ground in uniformly random orientations, the
//! motors holding random angles, and counts where it comes to rest. It shows which rest states a
//! head shape allows at all, independent of any push or gait (tests/it/knockdown.rs does the same).
//!
//! `cargo run --release --example drop <head> <drops> [leg_deg] [spine_deg] [seed]`: leg and
//! spine angles uniform in ±leg_deg / ±spine_deg (default 0: all motors mid). V=1 prints each rest.
//!
//! What it teaches of the library API (no subcommand does a drop test): loading a
//! [`RobotModel`] from the built-in or a custom MJCF folder, posing a [`Robot`] freely
//! (`Robot::place`: position, orientation, motor angles), stepping it (`tick`), reading contacts
//! and root speed, and classifying the rest state (`posture`, `normal_in_torso`).
use std::collections::BTreeMap;
use std::sync::Arc;

use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MOTORS, Posture, Robot};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let head: Head = a
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Head::Original);
    let drops: usize = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(100);
    let leg: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let spine: f64 = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let seed: u64 = a.get(5).map(|s| s.parse().unwrap()).unwrap_or(1);
    let source = match std::env::var("MJCF") {
        Ok(dir) => MjcfSource::from_dir(std::path::Path::new(&dir)).unwrap(),
        Err(_) => MjcfSource::builtin(),
    };
    let verbose = std::env::var("V").is_ok();
    let model = Arc::new(
        RobotModel::load(&source, head, Ground::FLAT, PhysicsOverrides::default()).unwrap(),
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut counts: BTreeMap<Posture, usize> = BTreeMap::new();
    let mut unsettled = 0;
    for _ in 0..drops {
        let mut q = [0.0; 4];
        q.iter_mut().for_each(|c| *c = gauss(&mut rng));
        let quat = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let angles = MOTORS.map(|m| {
            let r: f64 = if m.is_leg() { leg } else { spine };
            if r > 0.0 {
                rng.random_range(-r..r).to_radians()
            } else {
                0.0
            }
        });
        let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
        let (settled, posture) = drop_once(&mut robot, quat, angles);
        unsettled += usize::from(!settled);
        if verbose {
            let n = robot.normal_in_torso();
            println!(
                "{posture:8} n_torso=({:+.2},{:+.2},{:+.2}) settled={settled}",
                n.x, n.y, n.z
            );
        }
        *counts.entry(posture).or_default() += 1;
    }
    println!("{head} legs ±{leg}° spine ±{spine}°: {counts:?} unsettled {unsettled}");
}

/// Lowers the robot in 5 mm steps until it touches the ground, releases it 1 cm above that and
/// lets it come to rest (6 s at most).
fn drop_once(robot: &mut Robot, quat: UnitQuaternion<f64>, angles: [f64; 6]) -> (bool, Posture) {
    let mut z = 0.6;
    while z > -0.5 {
        robot
            .place(Vector3::new(0.0, 0.0, z), quat, angles)
            .unwrap();
        if robot.data().contacts().next().is_some() {
            break;
        }
        z -= 0.005;
    }
    robot
        .place(Vector3::new(0.0, 0.0, z + 0.01), quat, angles)
        .unwrap();
    let mut still = 0;
    for _ in 0..600 {
        robot.tick().unwrap();
        let (v, w) = robot.root_speed();
        still = if v < 0.01 && w < 0.05 { still + 1 } else { 0 };
        if still >= 30 {
            return (true, robot.posture());
        }
    }
    (false, robot.posture())
}

fn gauss(rng: &mut impl Rng) -> f64 {
    let u: f64 = rng.random_range(1e-12..1.0);
    let v: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    (-2.0 * u.ln()).sqrt() * v.cos()
}
