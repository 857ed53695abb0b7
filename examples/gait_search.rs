//! The search that tuned `experiments/gait.yaml` (docs/gait.md): random sampling of symmetric
//! sinusoidal gaits, hill climbing on a robustness suite, and checks of a candidate.
//!
//! ```text
//! gait_search random <family> <seed> <samples>      best random gaits on the nine grounds
//! gait_search climb  <family> <seed> <steps> <p>    hill climbing from parameter vector p
//! gait_search phases <family> <p> <starts> [mu]     falls over several start phases
//! gait_search robust <gait.yaml>                    heads × grounds × perturbed physics
//! ```
//! `family`: `free` (any left/right phase), `bound` (left = right, no twist) or `trot`
//! (left/right 180° apart, bend at twice the stride frequency: mirror-symmetric, runs straight).
//! `p` is comma-separated: frequency Hz, front amplitude, front offset, hind amplitude, hind offset,
//! hind phase, left/right phase, bend amplitude, bend offset, bend phase, twist amplitude,
//! twist phase (degrees; front-left has phase 0).
//! Single-threaded on purpose: the machines it runs on are shared.
//!
//! What it teaches of the library API (no subcommand searches gaits): building [`GaitParams`]
//! from [`Sinusoid`]s, running them with `run_gait` on any ground, and perturbing the physics
//! ([`PhysicsOverrides`]: friction, timestep) to test robustness.

use std::sync::Arc;

use minidog::robot::gait::{GaitParams, Sinusoid, run_gait};
use minidog::robot::model::PhysicsOverrides;
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MjcfSource, Robot, RobotModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type Params = [f64; 12];
const LO: Params = [
    1.5, 0.0, -45.0, 0.0, -45.0, 0.0, 0.0, 0.0, -25.0, 0.0, 0.0, 0.0,
];
const HI: Params = [
    5.0, 60.0, 45.0, 60.0, 45.0, 360.0, 360.0, 35.0, 25.0, 360.0, 40.0, 360.0,
];
const PHASES: [usize; 4] = [5, 6, 9, 11];

#[derive(Clone, Copy, PartialEq)]
enum Family {
    Free,
    Bound,
    Trot,
}

fn family(s: &str) -> Family {
    match s {
        "free" => Family::Free,
        "bound" => Family::Bound,
        "trot" => Family::Trot,
        other => panic!("unknown family {other}: free, bound or trot"),
    }
}

fn parse_params(s: &str) -> Params {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse().expect("number"))
        .collect();
    v.try_into().expect("12 parameters")
}

fn gait(family: Family, p: &Params) -> GaitParams {
    let mut p = *p;
    match family {
        Family::Free => {}
        Family::Bound => {
            p[6] = 0.0;
            p[10] = 0.0;
        }
        Family::Trot => p[6] = 180.0,
    }
    let f = p[0];
    let s = |a: f64, o: f64, ph: f64| Sinusoid {
        amplitude_deg: a,
        frequency_hz: f,
        offset_deg: o,
        phase_deg: ph.rem_euclid(360.0),
    };
    let bend_f = if family == Family::Trot { 2.0 * f } else { f };
    GaitParams {
        front_left: s(p[1], p[2], 0.0),
        front_right: s(p[1], p[2], p[6]),
        hind_left: s(p[3], p[4], p[5]),
        hind_right: s(p[3], p[4], p[5] + p[6]),
        bend: Sinusoid {
            frequency_hz: bend_f,
            ..s(p[7], p[8], p[9])
        },
        twist: s(p[10], 0.0, p[11]),
    }
}

/// The gait started `shift` degrees later in its stride cycle.
fn shifted(g: &GaitParams, shift: f64) -> GaitParams {
    let stride = g.front_left.frequency_hz;
    let mut g = *g;
    for s in [
        &mut g.front_left,
        &mut g.front_right,
        &mut g.hind_left,
        &mut g.hind_right,
        &mut g.bend,
        &mut g.twist,
    ] {
        s.phase_deg += shift * s.frequency_hz / stride;
    }
    g
}

fn load(head: Head, ground: Ground, o: PhysicsOverrides) -> Arc<RobotModel> {
    Arc::new(RobotModel::load(&MjcfSource::builtin(), head, ground, o).expect("model loads"))
}

/// (body lengths/s, fell, time of the fall or the run's length); a diverged run counts as a
/// fall at time zero.
fn run(model: &Arc<RobotModel>, g: &GaitParams, seconds: f64) -> (f64, bool, f64) {
    let mut robot = Robot::new(model.clone(), ServoParams::default()).expect("robot");
    match run_gait(&mut robot, g, seconds) {
        Ok(r) => (r.body_lengths_per_s, r.fell, r.fell_at_s.unwrap_or(seconds)),
        Err(e) => {
            eprintln!("{} on {}: {e}", model.head, model.ground);
            (-5.0, true, 0.0)
        }
    }
}

/// Nominal score on the nine grounds: flat speed (capped) and survival on the slopes.
fn nominal_score(models: &[(Ground, Arc<RobotModel>)], g: &GaitParams) -> f64 {
    let mut total = 0.0;
    for (ground, m) in models {
        let secs = if ground.is_flat() { 20.0 } else { 10.0 };
        let (bls, fell, at) = run(m, g, secs);
        let surv = at / secs;
        total += if ground.is_flat() {
            4.0 * bls.clamp(-1.0, 1.7) * surv + if fell { 0.0 } else { 2.0 }
        } else {
            surv + if fell { 0.0 } else { 0.5 }
        };
    }
    total
}

fn random(family: Family, seed: u64, samples: usize) {
    let models: Vec<_> = Ground::paper_set()
        .into_iter()
        .map(|gr| (gr, load(Head::Original, gr, PhysicsOverrides::default())))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut scored = vec![];
    for _ in 0..samples {
        let mut p: Params = std::array::from_fn(|k| rng.random_range(LO[k]..HI[k]));
        if rng.random_bool(0.5) {
            p[6] = if rng.random_bool(0.5) { 0.0 } else { 180.0 };
        }
        if rng.random_bool(0.4) {
            p[10] = 0.0;
        }
        scored.push((nominal_score(&models, &gait(family, &p)), p));
    }
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (s, p) in scored.iter().take(10) {
        println!("score {s:.2} p {}", fmt_params(p));
    }
}

fn fmt_params(p: &Params) -> String {
    p.iter()
        .map(|x| format!("{x:.1}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Climbing objective on the original head: eight start phases on the nine grounds at nominal
/// physics, two of them also at friction ×0.8 and a 1 ms timestep, and (as a tie-breaker only)
/// friction ×0.7 on the 30° slopes. Returns (score, failures, least flat speed).
fn suite(g: &GaitParams, models: &[(&str, Ground, Arc<RobotModel>)]) -> (f64, usize, f64) {
    let mut total = 0.0;
    let mut fails = 0;
    let mut min_flat = f64::INFINITY;
    for k in 0..8 {
        let g = shifted(g, 45.0 * k as f64);
        for (name, ground, m) in models {
            if k % 4 != 0 && *name != "nominal" {
                continue;
            }
            let secs = if ground.is_flat() { 15.0 } else { 10.0 };
            let (bls, fell, at) = run(m, &g, secs);
            let surv = at / secs;
            if ground.is_flat() {
                min_flat = min_flat.min(if fell { -1.0 } else { bls });
                total += 3.0 * bls.clamp(-1.0, 1.6) * surv;
                fails += (fell || bls < 1.3) as usize;
            } else if *name == "mu0.7" {
                total += 0.3 * surv;
            } else {
                total += surv + if fell { 0.0 } else { 1.0 };
                fails += fell as usize;
            }
        }
    }
    (total, fails, min_flat)
}

fn climb(family: Family, seed: u64, steps: usize, start: Params) {
    let mut models = vec![];
    for (name, o) in [
        ("nominal", PhysicsOverrides::default()),
        (
            "mu0.8",
            PhysicsOverrides {
                friction_scale: 0.8,
                ..Default::default()
            },
        ),
        (
            "dt1ms",
            PhysicsOverrides {
                timestep: Some(0.001),
                ..Default::default()
            },
        ),
        (
            "mu0.7",
            PhysicsOverrides {
                friction_scale: 0.7,
                ..Default::default()
            },
        ),
    ] {
        for gr in Ground::paper_set() {
            if name == "mu0.7" && gr.slope_deg < 30.0 {
                continue;
            }
            models.push((name, gr, load(Head::Original, gr, o)));
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut best = start;
    let (mut best_s, f, mf) = suite(&gait(family, &best), &models);
    println!("start score {best_s:.2} failures {f} least flat bl/s {mf:.2}");
    let mut step = 0.1;
    for i in 0..steps {
        let mut p = best;
        for _ in 0..rng.random_range(1..4) {
            let k = rng.random_range(0..12);
            p[k] += rng.random_range(-1.0..1.0) * step * (HI[k] - LO[k]);
            p[k] = if PHASES.contains(&k) {
                p[k].rem_euclid(360.0)
            } else {
                p[k].clamp(LO[k], HI[k])
            };
        }
        let (s, f, mf) = suite(&gait(family, &p), &models);
        if s >= best_s {
            best_s = s;
            best = p;
            println!(
                "step {i} score {s:.2} failures {f} least flat bl/s {mf:.2} p {}",
                fmt_params(&p)
            );
        }
        if i % 40 == 39 {
            step = (step * 0.8f64).max(0.02);
        }
    }
    println!("best {best_s:.2} p {}", fmt_params(&best));
    println!(
        "{}",
        serde_saphyr::to_string(&gait(family, &best)).expect("yaml")
    );
}

fn phases(g: &GaitParams, starts: usize, mu: f64) {
    let o = PhysicsOverrides {
        friction_scale: mu,
        ..Default::default()
    };
    let grounds = Ground::paper_set();
    let models: Vec<_> = grounds
        .iter()
        .map(|gr| load(Head::Original, *gr, o))
        .collect();
    let mut falls = vec![0; grounds.len()];
    let mut least_flat = f64::INFINITY;
    for k in 0..starts {
        let g = shifted(g, 360.0 * k as f64 / starts as f64);
        let mut line = String::new();
        for (i, (gr, m)) in grounds.iter().zip(&models).enumerate() {
            let secs = if gr.is_flat() { 15.0 } else { 10.0 };
            let (bls, fell, at) = run(m, &g, secs);
            if gr.is_flat() {
                least_flat = least_flat.min(bls);
            }
            falls[i] += fell as usize;
            line += &format!(
                " {gr}:{}",
                if fell {
                    format!("fell@{at:.1}")
                } else {
                    format!("{bls:.2}")
                }
            );
        }
        println!("start {:5.1}°:{line}", 360.0 * k as f64 / starts as f64);
    }
    let names: Vec<String> = grounds.iter().map(Ground::name).collect();
    println!("falls per ground {names:?} = {falls:?}; least flat bl/s {least_flat:.2}");
}

/// Every head and ground at nominal and perturbed physics; flat 30 s, slopes 20 s. A failure is
/// a fall within 10 s or a flat run under 1.2 body lengths/s.
fn robust(g: &GaitParams) {
    let variants = [
        ("nominal", PhysicsOverrides::default()),
        (
            "mu0.7",
            PhysicsOverrides {
                friction_scale: 0.7,
                ..Default::default()
            },
        ),
        (
            "mu1.3",
            PhysicsOverrides {
                friction_scale: 1.3,
                ..Default::default()
            },
        ),
        (
            "dt1ms",
            PhysicsOverrides {
                timestep: Some(0.001),
                ..Default::default()
            },
        ),
    ];
    let mut failures = 0;
    let mut least_flat = f64::INFINITY;
    for (name, o) in variants {
        for h in Head::ALL {
            for gr in Ground::paper_set() {
                let secs = if gr.is_flat() { 30.0 } else { 20.0 };
                let (bls, fell, at) = run(&load(h, gr, o), g, secs);
                if gr.is_flat() {
                    least_flat = least_flat.min(bls);
                }
                let failed = fell && at <= 10.0 || gr.is_flat() && (fell || bls < 1.2);
                if fell || failed {
                    println!(
                        "{name}/{h}/{gr}: {bls:.2} bl/s, fell at {at:.1} s{}",
                        if failed { " FAIL" } else { "" }
                    );
                }
                failures += failed as usize;
            }
        }
    }
    println!("failures {failures}; least flat bl/s {least_flat:.2}");
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize| {
        a.get(i)
            .map(String::as_str)
            .unwrap_or_else(|| panic!("missing argument {i}; see the file's doc"))
    };
    match arg(1) {
        "random" => random(
            family(arg(2)),
            arg(3).parse().expect("seed"),
            arg(4).parse().expect("samples"),
        ),
        "climb" => climb(
            family(arg(2)),
            arg(3).parse().expect("seed"),
            arg(4).parse().expect("steps"),
            parse_params(arg(5)),
        ),
        "phases" => phases(
            &gait(family(arg(2)), &parse_params(arg(3))),
            arg(4).parse().expect("starts"),
            a.get(5).map_or(1.0, |m| m.parse().expect("friction scale")),
        ),
        "robust" => {
            let text = std::fs::read_to_string(arg(2)).expect("gait file");
            robust(&serde_saphyr::from_str(&text).expect("gait yaml"));
        }
        other => panic!("unknown mode {other}; see the file's doc"),
    }
}
