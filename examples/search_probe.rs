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
    // Leg-pair postures: levels for [FL,FR,HL,HR,bend,twist]
    let prims: Vec<[i8; 6]> = vec![
        [0, 0, 0, 0, 0, 0],
        [1, 1, 1, 1, 0, 0],
        [-1, -1, -1, -1, 0, 0],
        [1, 1, -1, -1, 0, 0],
        [-1, -1, 1, 1, 0, 0],
        [0, 0, 0, 0, 0, 1],
        [0, 0, 0, 0, 0, -1],
        [1, 1, -1, -1, 0, 1],
    ];
    let exec = |r: &mut Robot, p: &[i8; 6]| -> minidog::mujoco::Result<()> {
        let t = MOTORS.map(|mo| r.model().position(mo, p[mo.index()]));
        r.set_targets(t);
        r.advance(hold)
    };
    for (posture, st) in &init {
        let mut robot = Robot::new(m.clone(), ServoParams::default()).unwrap();
        robot.restore(&st.state).unwrap();
        let spec = SearchSpec {
            actions: &prims,
            execute: exec,
            depth,
            criteria: StandCriteria::default(),
            gait: &gait,
            record_end_states: false,
        };
        let t = Instant::now();
        let out = tree_search(&mut robot, &spec).unwrap();
        if args.get(4).is_some() {
            let mut r2 = Robot::new(m.clone(), ServoParams::default()).unwrap();
            r2.restore(&st.state).unwrap();
            let t = Instant::now();
            let naive = naive_search(&mut r2, &spec).unwrap();
            println!(
                "naive: tried {} sol {} steps {} ({:.2}s) same={}",
                naive.tried,
                naive.solutions.len(),
                naive.steps,
                t.elapsed().as_secs_f64(),
                naive.solutions == out.solutions
            );
        }
        println!(
            "{head} {posture} (trial {}): tried {} solutions {} steps {} ({:.2}s) {:?}",
            st.trial,
            out.tried,
            out.solutions.len(),
            out.steps,
            t.elapsed().as_secs_f64(),
            &out.solutions[..out.solutions.len().min(6)]
        );
    }
}
#[allow(dead_code)]
fn unused() {}
