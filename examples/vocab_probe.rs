use minidog::primitives::{NamedPrimitive, Vocabularies, execute};
use minidog::robot::{gait::*, initial::*, knockdown::*, model::*, servo::*, stand::*, *};
use minidog::search::*;
use std::sync::Arc;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let head: Head = args
        .get(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(Head::Original);
    let depth: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(2);
    let hold: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.75);
    let m = Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            head,
            Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    );
    let gait = GaitParams::builtin();
    let init = canonical_initial_states(
        &m,
        ServoParams::default(),
        &gait,
        &KnockdownParams::default(),
        1,
        200,
    )
    .unwrap();
    let vocabs = Vocabularies::builtin();
    for v in vocabs.all() {
        let prims = v.primitives();
        let exec = |r: &mut Robot, p: &NamedPrimitive| execute(r, &p.motors, hold);
        let mut line = format!("{}:", v.name());
        for (posture, st) in &init {
            let mut robot = Robot::new(m.clone(), ServoParams::default()).unwrap();
            robot.restore(&st.state).unwrap();
            let spec = SearchSpec {
                actions: prims,
                execute: exec,
                depth,
                criteria: StandCriteria::default(),
                gait: &gait,
                record_end_states: false,
            };
            let t = Instant::now();
            let out = tree_search(&mut robot, &spec).unwrap();
            line += &format!(
                " {posture}={}/{} ({:.1}s)",
                out.solutions.len(),
                out.tried,
                t.elapsed().as_secs_f64()
            );
        }
        println!("{line}");
    }
}
