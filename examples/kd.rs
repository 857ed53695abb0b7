use minidog::robot::{gait::*, knockdown::*, model::*, servo::*, *};
use std::sync::Arc;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let head: Head = args
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Head::Original);
    let trials: u64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(50);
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
        1,
    )
    .unwrap();
    println!(
        "{head}: {:?} unsettled {} ({:.1}s)",
        h.counts,
        h.unsettled,
        t.elapsed().as_secs_f64()
    );
}
