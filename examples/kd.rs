//! Knockdown histogram with the default push distribution on flat ground:
//! `cargo run --release --example kd <head> <trials> [seed]`.
use std::sync::Arc;

use minidog::robot::gait::GaitParams;
use minidog::robot::knockdown::{KnockdownParams, histogram};
use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, Posture};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let head: Head = args
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Head::Original);
    let trials: u64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(50);
    let seed: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1);
    let m = Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            head,
            Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    );
    let t = std::time::Instant::now();
    let h = histogram(
        &m,
        ServoParams::default(),
        &GaitParams::builtin(),
        &KnockdownParams::default(),
        trials,
        seed,
    )
    .unwrap();
    let shares: Vec<String> = Posture::FALLEN
        .iter()
        .map(|&p| format!("{p} {:.0}%", 100.0 * h.share_of_toppled(p)))
        .collect();
    println!(
        "{head} seed {seed}: {:?} unsettled {}; toppled {} ({}) ({:.1}s)",
        h.counts,
        h.unsettled,
        h.toppled(),
        shares.join(", "),
        t.elapsed().as_secs_f64()
    );
}
