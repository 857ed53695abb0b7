use minidog::robot::{gait::*, model::*, servo::*, *};
use std::sync::Arc;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let head: Head = args
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Head::Original);
    let ground: Ground = args
        .get(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Ground::FLAT);
    let m = Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            head,
            ground,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    );
    println!(
        "mass {:?} total {} len {}",
        m.model.body_mass(),
        m.model.body_mass().iter().sum::<f64>(),
        m.body_length
    );
    let mut r = Robot::new(m.clone(), ServoParams::default()).unwrap();
    r.advance(1.0).unwrap();
    println!(
        "stand: h={:.4} posture={} com={:?}",
        r.torso_height(),
        r.posture(),
        r.com()
    );
    let gait = GaitParams::builtin();
    let x0 = r.com();
    let t0 = r.time();
    for k in 0..3000 {
        let t = r.time() - t0;
        r.set_targets(gait.targets(t));
        r.tick().unwrap();
        if k % 100 == 0 {
            println!(
                "t={:.1} x={:.3} y={:.3} h={:.3} post={}",
                t,
                r.com().x,
                r.com().y,
                r.torso_height(),
                r.posture()
            );
        }
    }
    let d = r.com() - x0;
    println!(
        "dist {:.3} speed {:.3} bl/s {:.2}",
        d.x,
        d.x / 30.0,
        d.x / 30.0 / m.body_length
    );
}
