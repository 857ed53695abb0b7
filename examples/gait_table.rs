//! Measures the running gait on every head and every ground of the paper and prints a Markdown
//! table (docs/gait.md). `cargo run --release --example gait_table [gait.yaml] [flat_s] [slope_s]`
//! Without a YAML path (or with `-`) the built-in gait (experiments/gait.yaml) is used.
//! "Sideways" is the displacement of the centre of mass from the spawn pose along the robot's
//! initial left axis, in the ground plane (on left/right slopes, + is downhill for left).
//!
//! What it teaches of the library API: a [`GaitParams`] from YAML or built in, a [`RobotModel`]
//! per (head, ground) of the paper (`Head::ALL`, `Ground::paper_set`), `run_gait` and its
//! report. One (head, ground) at a time: `runner gait --head <head> --ground <ground>`.

use std::sync::Arc;

use minidog::robot::gait::{GaitParams, run_gait};
use minidog::robot::model::PhysicsOverrides;
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MjcfSource, Robot, RobotModel};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let gait = match args.get(1).filter(|a| !a.is_empty() && *a != "-") {
        Some(path) => {
            let text =
                std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
            serde_saphyr::from_str::<GaitParams>(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
        }
        None => GaitParams::builtin(),
    };
    let flat_s: f64 = args
        .get(2)
        .map_or(30.0, |s| s.parse().expect("flat seconds"));
    let slope_s: f64 = args
        .get(3)
        .map_or(10.0, |s| s.parse().expect("slope seconds"));
    println!(
        "| head | ground | seconds | distance (m) | speed (m/s) | body lengths/s | sideways (m) | fell | fell at (s) |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---|---:|");
    for head in Head::ALL {
        for ground in Ground::paper_set() {
            let seconds = if ground.is_flat() { flat_s } else { slope_s };
            let model = RobotModel::load(
                &MjcfSource::builtin(),
                head,
                ground,
                PhysicsOverrides::default(),
            )
            .expect("model loads");
            let mut robot = Robot::new(Arc::new(model), ServoParams::default()).expect("robot");
            let normal = ground.normal();
            let left = robot.torso_frame().column(1).into_owned();
            let left = (left - normal * left.dot(&normal)).normalize();
            let spawn = robot.com();
            let r = run_gait(&mut robot, &gait, seconds).expect("simulation");
            let sideways = (robot.com() - spawn).dot(&left);
            let fell_at = r.fell_at_s.map_or("–".to_owned(), |t| format!("{t:.2}"));
            println!(
                "| {head} | {ground} | {seconds:.0} | {:.3} | {:.3} | {:.2} | {sideways:.3} | {} | {fell_at} |",
                r.distance_m,
                r.speed_mps,
                r.body_lengths_per_s,
                if r.fell { "yes" } else { "no" }
            );
        }
    }
}
