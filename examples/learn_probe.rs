//! Learning-progress probe: `learn_probe [head] [seeds] [episodes] [postures: 4|8] [hold_s]`.
//! Prints the curves, timings and a benchmark; for looking, not for results.
use minidog::learning::*;
use minidog::robot::{gait::*, initial::*, knockdown::*, model::*, servo::*, stand::*, *};
use std::sync::Arc;
use std::time::Instant;

const POSTURES: [[i8; 6]; 8] = [
    [0, 0, 0, 0, 0, 0],
    [1, 1, -1, -1, 0, 1],
    [1, 1, 1, 1, 0, 0],
    [-1, -1, 1, 1, 0, -1],
    [-1, -1, -1, -1, 0, 0],
    [1, 1, -1, -1, 0, 0],
    [0, 0, 0, 0, 0, 1],
    [0, 0, 0, 0, 0, -1],
];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_owned());
    let head: Head = arg(1, "original").parse().unwrap();
    let seeds: usize = arg(2, "2").parse().unwrap();
    let episodes: usize = arg(3, "30").parse().unwrap();
    let n: usize = arg(4, "4").parse().unwrap();
    let hold: f64 = arg(5, "0.6").parse().unwrap();
    let model = Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            head,
            Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    );
    let gait = GaitParams::builtin();
    let servo = ServoParams::default();
    let kd = KnockdownParams::default();
    let t = Instant::now();
    let canonical = canonical_initial_states(&model, servo, &gait, &kd, 1, 200).unwrap();
    let bank = StartBank::build(&model, servo, &gait, &kd, 1, 32, &canonical).unwrap();
    println!(
        "canonical {:?}, bank {:?} ({:.1}s)",
        canonical
            .iter()
            .map(|(p, s)| (p, s.trial))
            .collect::<Vec<_>>(),
        bank.counts(),
        t.elapsed().as_secs_f64()
    );
    let execute = move |r: &mut Robot, p: &[i8; 6]| -> minidog::mujoco::Result<()> {
        let targets = MOTORS.map(|m| r.model().position(m, p[m.index()]));
        r.set_targets(targets);
        r.advance(hold)
    };
    let task = LearningTask {
        model: &model,
        servo,
        gait: &gait,
        criteria: StandCriteria::default(),
        actions: &POSTURES[..n],
        execute,
        commands: |r, p| MOTORS.map(|m| r.model().position(m, p[m.index()])),
        bank: &bank,
        evaluation: &canonical,
    };
    // Variants by environment: SAMPLING=by_posture, ROLL=<partitions>, LEGS=1 (leg targets).
    let mut state = default_state();
    if let Ok(p) = std::env::var("ROLL") {
        state[0].partitions = p.parse().unwrap();
    }
    if std::env::var("LEGS").is_ok() {
        for m in [
            MotorName::FrontLeft,
            MotorName::FrontRight,
            MotorName::HindLeft,
            MotorName::HindRight,
        ] {
            state.push(StateDim {
                var: StateVar::Target(m),
                partitions: 3,
            });
        }
    }
    let sampling = match std::env::var("SAMPLING").as_deref() {
        Ok("by_posture") => StartSampling::ByPosture,
        _ => StartSampling::Knockdown,
    };
    let params = LearningParams {
        seeds,
        episodes,
        state,
        sampling,
        ..LearningParams::default()
    };
    let t = Instant::now();
    let result = learn(&task, &params, &format!("postures{n}")).unwrap();
    let secs = t.elapsed().as_secs_f64();
    println!(
        "learn: {seeds} seeds × {episodes} episodes in {secs:.1}s, {} mj steps",
        result.mj_steps
    );
    println!("to full success {:?}", result.episodes_to_full_success);
    println!(
        "auc {:.3} mean-to-full {:.1}",
        result.auc, result.mean_episodes_to_full_success
    );
    println!("endings {:?}", result.endings);
    let chunk = (episodes / 10).max(1);
    let curve: Vec<String> = result
        .success_curve
        .chunks(chunk)
        .map(|c| format!("{:.2}", c.iter().sum::<f64>() / c.len() as f64))
        .collect();
    println!("success per {chunk} episodes: {}", curve.join(" "));
    println!("eval at {:?}", result.eval_episodes);
    println!("eval mean {:.2?}", result.eval_curve);
    for run in &result.runs {
        let last = run.evaluations.last().unwrap();
        println!(
            "seed {}: last greedy {:?}",
            run.seed_index,
            last.runs
                .iter()
                .map(|g| (g.posture, g.actions.clone(), g.ending))
                .collect::<Vec<_>>()
        );
    }
    if std::env::var("BENCH").is_ok() {
        let b = bench(&task, &params, 40, 3).unwrap();
        println!("{}", serde_json::to_string_pretty(&b).unwrap());
    }
}
