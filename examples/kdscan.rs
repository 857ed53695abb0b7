//! One CSV line per knockdown trial: the push, the resting posture and the ground normal in the
//! torso frame it was classified from. For studying the push distribution.
//!
//! What it teaches of the library API: one knockdown trial at a time (`knock_down` with
//! `trial_seed`, the seeds `runner knockdown` uses) and its outcome (push, posture, settling,
//! ground normal), with [`KnockdownParams`] changed field by field. For the histogram itself use
//! `runner knockdown --head <head> --trials <n> --seed <s>` (`--json` for the counts).
//!
//! `cargo run --release --example kdscan <head> <trials> [seed]`
//! Environment overrides of the defaults: FORCE=lo,hi ELEV=lo,hi DUR=s MAXP=n SETTLE=s REFLEX=mid|hold_gait,
//! GAIT=<gait.yaml>, MJCF=<folder laid out like mjcf/>.
use std::sync::Arc;

use minidog::robot::gait::GaitParams;
use minidog::robot::knockdown::{KnockdownParams, knock_down, trial_seed};
use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, Robot};

fn env_pair(name: &str) -> Option<[f64; 2]> {
    let v: Vec<f64> = std::env::var(name)
        .ok()?
        .split(',')
        .map(|x| x.parse().expect("a number"))
        .collect();
    Some([v[0], v[1]])
}

fn env_num<T: std::str::FromStr>(name: &str) -> Option<T> {
    std::env::var(name)
        .ok()
        .map(|v| v.parse().ok().expect("a number"))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let head: Head = args
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Head::Original);
    let trials: u64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(50);
    let seed: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1);
    let source = match std::env::var("MJCF") {
        Ok(dir) => MjcfSource::from_dir(std::path::Path::new(&dir)).unwrap(),
        Err(_) => MjcfSource::builtin(),
    };
    let gait = match std::env::var("GAIT") {
        Ok(path) if !path.is_empty() => {
            serde_saphyr::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
        }
        _ => GaitParams::builtin(),
    };
    let mut p = KnockdownParams::default();
    p.force_n = env_pair("FORCE").unwrap_or(p.force_n);
    p.elevation_deg = env_pair("ELEV").unwrap_or(p.elevation_deg);
    p.push_duration_s = env_num("DUR").unwrap_or(p.push_duration_s);
    p.max_pushes = env_num("MAXP").unwrap_or(p.max_pushes);
    p.max_settle_s = env_num("SETTLE").unwrap_or(p.max_settle_s);
    if let Ok(r) = std::env::var("REFLEX") {
        p.reflex = serde_json::from_str(&format!("\"{r}\"")).expect("REFLEX=mid or hold_gait");
    }
    let model = Arc::new(
        RobotModel::load(&source, head, Ground::FLAT, PhysicsOverrides::default()).unwrap(),
    );
    println!("trial,at_s,force,azimuth,elevation,posture,settled,pushes,nx,ny,nz");
    for t in 0..trials {
        let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
        let o = knock_down(&mut robot, &gait, &p, trial_seed(seed, t)).unwrap();
        let q = o
            .push
            .map(|q| [q.at_s, q.magnitude_n, q.azimuth_deg, q.elevation_deg])
            .unwrap_or([f64::NAN; 4]);
        let n = o.normal_in_torso;
        println!(
            "{t},{:.3},{:.1},{:.0},{:.0},{},{},{},{:.3},{:.3},{:.3}",
            q[0], q[1], q[2], q[3], o.posture, o.settled, o.pushes, n[0], n[1], n[2]
        );
    }
}
