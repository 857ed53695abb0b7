//! Knockdown: a running robot is toppled by a random push on its head; once it has settled,
//! the resting posture is classified. This produces the paper's initial positions.
//!
//! One trial (docs/knockdown.md): the robot settles at its spawn pose and runs the gait. After a
//! random running time its head is pushed (random magnitude and direction, applied at the head's
//! fixed centre of mass, so every head shape gets the same push) while it keeps running. Once
//! the torso tilts past `fall_tilt_deg` the fall reflex takes over the motors (by default all
//! go to mid). If the robot does not fall, or falls but lands on its feet, it runs on and is
//! pushed again, up to `max_pushes` pushes. Then it settles with the motors holding their
//! targets until it is still, is nudged sideways and settles again (a rest state must survive a
//! small disturbance), and the posture is classified from the ground normal in the torso frame.

use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::gait::{GaitParams, SETTLE_S};
use super::model::RobotModel;
use super::servo::ServoParams;
use super::sim::RobotSnapshot;
use super::{MOTORS, MotorTargets, Posture, Robot};
use crate::mujoco;

/// The push distribution, the fall reflex and the settling rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnockdownParams {
    /// Running time before the push, s: uniform in [lo, hi].
    pub run_before_push_s: [f64; 2],
    /// Push magnitude, N: uniform in [lo, hi].
    pub force_n: [f64; 2],
    /// Push duration, s.
    pub push_duration_s: f64,
    /// Push elevation above the ground plane, degrees: uniform in [lo, hi]. The azimuth is
    /// uniform over the full circle in the robot's heading frame.
    pub elevation_deg: [f64; 2],
    /// Torso tilt from the ground normal at which the robot counts as falling: the motors stop
    /// following the gait, degrees.
    pub fall_tilt_deg: f64,
    /// What the motors do from then on until the posture is classified.
    pub reflex: FallReflex,
    /// Longest time the motors keep following the gait after a push, s. A robot that has not
    /// fallen by then runs on and is pushed again, as is one that fell but settled on its feet.
    pub max_run_after_push_s: f64,
    /// Most pushes per trial; a robot still on its feet after the last one counts as Upright.
    pub max_pushes: u32,
    /// Longest settling time, s.
    pub max_settle_s: f64,
    /// Still means root speed below these for `still_for_s`: m/s and rad/s.
    pub still_speed: [f64; 2],
    pub still_for_s: f64,
    /// After settling, the head is nudged sideways with this force (N) for `nudge_s` and the
    /// robot settles again: a rest state must survive a small disturbance, so a balance on an
    /// unstable equilibrium (possible in a perfectly symmetric simulation) is not taken for one.
    /// 0 disables the nudge.
    pub nudge_n: f64,
    pub nudge_s: f64,
}

impl Default for KnockdownParams {
    fn default() -> Self {
        KnockdownParams {
            run_before_push_s: [1.0, 2.0],
            force_n: [5.0, 25.0],
            push_duration_s: 0.2,
            elevation_deg: [-60.0, 60.0],
            fall_tilt_deg: 45.0,
            reflex: FallReflex::Mid,
            max_run_after_push_s: 1.0,
            max_pushes: 5,
            max_settle_s: 8.0,
            still_speed: [0.01, 0.05],
            still_for_s: 0.3,
            nudge_n: 1.0,
            nudge_s: 0.05,
        }
    }
}

/// The motors' behaviour once the fall is detected (the torso tilts past `fall_tilt_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FallReflex {
    /// All six motors go to their mid position (the primitives' `0`), slew-limited as always.
    /// The rest state then depends on the body and head shape only, not on the gait.
    Mid,
    /// The motors hold the gait's targets of the moment the fall was detected; the rest state
    /// then also depends on the gait's phase at the fall.
    HoldGait,
}

/// One push as applied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Push {
    /// Gait time at which the push began, s.
    pub at_s: f64,
    pub magnitude_n: f64,
    /// Direction in the robot's heading frame: 0° = forward, 90° = left.
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    /// The force in world coordinates, N.
    pub force: [f64; 3],
}

impl std::fmt::Display for Push {
    /// In words, for messages: `17.6 N at 3.2 s (azimuth 45°, elevation 10°)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} N at {} s (azimuth {}°, elevation {}°)",
            self.magnitude_n, self.at_s, self.azimuth_deg, self.elevation_deg
        )
    }
}

/// What one knockdown trial produced. The robot is left at rest in that posture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KnockdownOutcome {
    pub posture: Posture,
    /// The ground normal in the torso frame at rest, from which `posture` was classified.
    pub normal_in_torso: [f64; 3],
    /// The last push applied (the toppling one, if one did); none if the gait toppled the robot
    /// before the first push.
    pub push: Option<Push>,
    /// Pushes applied.
    pub pushes: u32,
    /// The targets the motors hold at rest (mid with [`FallReflex::Mid`]; a stand-up sequence
    /// starts from them).
    pub held_targets: MotorTargets,
    /// The robot came to rest within `max_settle_s`.
    pub settled: bool,
    /// Control ticks from the robot's creation to the first push (all of them if it toppled
    /// before one): the part of the trial the shared [`RunUp`] can stand in for, for step
    /// accounting only.
    #[serde(skip)]
    pub run_up_ticks: u64,
}

/// What a knockdown trial is doing at a control tick, for an observer ([`knock_down_observed`]):
/// logs tell the story of a trial with it (run-up, push, fall, settle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KnockdownPhase {
    /// Settling at the spawn pose with the motors at mid, before the gait starts.
    Spawn,
    /// Running the gait, no push applied.
    Running,
    /// Pushed on the head with this force (world frame, N).
    Pushed { force: [f64; 3] },
    /// After a push, or toppled by the gait itself: running on, or falling with the reflex.
    AfterPush,
    /// Holding the targets until still.
    Settling,
    /// The sideways nudge a rest state must survive, with its force (world frame, N).
    Nudged { force: [f64; 3] },
}

/// One observed moment of a trial: called after every control tick with the phase that tick
/// belonged to; `fall_detected` is true on the tick the fall reflex took over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnockdownTick {
    pub phase: KnockdownPhase,
    pub fall_detected: bool,
}

/// A per-trial seed from the base seed, so trials are independent of order and thread.
pub fn trial_seed(seed: u64, trial: u64) -> u64 {
    // SplitMix64 finaliser over the pair.
    let mut z = seed
        ^ trial
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn uniform(rng: &mut impl Rng, [lo, hi]: [f64; 2]) -> f64 {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

/// The random draws of one push, before any simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushPlan {
    /// Running time before the push, s.
    pub run_before_push_s: f64,
    pub magnitude_n: f64,
    /// Direction in the robot's heading frame: 0° = forward, 90° = left.
    pub azimuth_deg: f64,
    /// Above the ground plane, degrees (negative: downwards).
    pub elevation_deg: f64,
}

impl KnockdownParams {
    /// Draws the next push from `rng`.
    pub fn draw(&self, rng: &mut impl Rng) -> PushPlan {
        let run_before_push_s = uniform(rng, self.run_before_push_s);
        let magnitude_n = uniform(rng, self.force_n);
        let azimuth_deg: f64 = rng.random_range(0.0..360.0);
        let elevation_deg = uniform(rng, self.elevation_deg);
        PushPlan {
            run_before_push_s,
            magnitude_n,
            azimuth_deg,
            elevation_deg,
        }
    }
}

/// Runs one knockdown trial on a freshly spawned robot, the pushes drawn from `seed`.
pub fn knock_down(
    robot: &mut Robot,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
) -> mujoco::Result<KnockdownOutcome> {
    knock_down_seeded(robot, None, gait, params, seed)
}

/// [`knock_down`] starting from the shared run-up where it covers the first push
/// ([`knock_down_from`]); bitwise the same outcome and end state.
pub fn knock_down_seeded(
    robot: &mut Robot,
    run_up: Option<&RunUp>,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
) -> mujoco::Result<KnockdownOutcome> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    knock_down_from(robot, run_up, gait, params, || params.draw(&mut rng))
}

/// [`knock_down`] calling `observe` after every control tick with what the trial was doing: the
/// same simulation (the observer only reads), so the outcome and end state are bitwise those of
/// [`knock_down`].
pub fn knock_down_observed(
    robot: &mut Robot,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
    mut observe: impl FnMut(&Robot, KnockdownTick),
) -> mujoco::Result<KnockdownOutcome> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    trial(
        robot,
        None,
        gait,
        params,
        || params.draw(&mut rng),
        &mut observe,
    )
}

/// Runs one knockdown trial, taking each push from `next_push`; `params` supplies the rest
/// (duration, number of pushes, reflex, settling).
pub fn knock_down_with(
    robot: &mut Robot,
    gait: &GaitParams,
    params: &KnockdownParams,
    next_push: impl FnMut() -> PushPlan,
) -> mujoco::Result<KnockdownOutcome> {
    knock_down_from(robot, None, gait, params, next_push)
}

/// The undisturbed start all knockdown trials of one model share: settling for [`SETTLE_S`]
/// with the motors at mid, then the gait until the latest first push. Recorded once per model
/// ([`RunUp::record`]), it lets a trial restore the state one control tick before its first
/// push instead of simulating the 1.5–2.5 s before it.
pub struct RunUp {
    /// Time the gait started (its phase origin).
    t0: f64,
    /// `states[j]` is the state after `first + j` gait ticks, at which the fall check of the
    /// next tick was made and saw no fall.
    states: Vec<RobotSnapshot>,
    first: usize,
}

impl RunUp {
    /// Runs the undisturbed gait on a fresh robot of `robot`'s model, keeping the states a first
    /// push of `params.run_before_push_s` can follow. Stops early if the gait falls by itself.
    pub fn record(
        robot: &mut Robot,
        gait: &GaitParams,
        params: &KnockdownParams,
    ) -> mujoco::Result<RunUp> {
        robot.advance(SETTLE_S)?;
        let t0 = robot.time();
        let [lo, hi] = params.run_before_push_s;
        let first = (robot.ticks_for(lo) as usize).saturating_sub(1);
        let last = robot.ticks_for(hi.max(lo)) as usize;
        // Reserve at most a few thousand: a window of 1e6 s (allowed with --allow-long-run)
        // would otherwise ask for about 1e8 snapshots up front.
        let mut states = Vec::with_capacity(last.saturating_sub(first).min(4096));
        for tick in 0..last {
            if detect_fall(robot, params) {
                break;
            }
            if tick >= first {
                states.push(robot.snapshot());
            }
            robot.set_targets(gait.targets(robot.time() - t0));
            robot.tick()?;
        }
        Ok(RunUp { t0, states, first })
    }

    /// The state after `ticks` gait ticks, if recorded (its next fall check saw no fall).
    fn after(&self, ticks: usize) -> Option<&RobotSnapshot> {
        self.states.get(ticks.checked_sub(self.first)?)
    }
}

/// [`knock_down_with`], starting from the shared run-up where it covers the first push: the
/// robot restores the state one tick before the push and simulates that tick itself, so that it
/// ends that tick bitwise as a trial simulated from the start does (derived quantities such as
/// the torso frame the push direction is read from included). The skipped fall check is the one
/// the recording made there, which saw no fall. Without `run_up`, or beyond it, the trial is
/// simulated from the start.
pub fn knock_down_from(
    robot: &mut Robot,
    run_up: Option<&RunUp>,
    gait: &GaitParams,
    params: &KnockdownParams,
    next_push: impl FnMut() -> PushPlan,
) -> mujoco::Result<KnockdownOutcome> {
    trial(robot, run_up, gait, params, next_push, &mut |_, _| {})
}

/// The one trial loop behind every knockdown function; `observe` sees each control tick.
fn trial(
    robot: &mut Robot,
    run_up: Option<&RunUp>,
    gait: &GaitParams,
    params: &KnockdownParams,
    mut next_push: impl FnMut() -> PushPlan,
    observe: &mut dyn FnMut(&Robot, KnockdownTick),
) -> mujoco::Result<KnockdownOutcome> {
    let seen = |phase, fall_detected| KnockdownTick {
        phase,
        fall_detected,
    };
    let mut plan = next_push();
    let ticks = robot.ticks_for(plan.run_before_push_s) as usize;
    let resume = run_up.and_then(|r| Some((r.t0, r.after(ticks.checked_sub(1)?)?)));
    let (t0, mut done) = match resume {
        Some((t0, state)) => {
            robot.restore(state)?;
            robot.set_targets(gait.targets(robot.time() - t0));
            robot.tick()?;
            observe(robot, seen(KnockdownPhase::Running, false));
            (t0, ticks)
        }
        None => {
            for _ in 0..robot.ticks_for(SETTLE_S) {
                robot.tick()?;
                observe(robot, seen(KnockdownPhase::Spawn, false));
            }
            (robot.time(), 0)
        }
    };
    let gait_time = |r: &Robot| r.time() - t0;
    let push_ticks = robot.ticks_for(params.push_duration_s);
    let mut pushes = 0;
    let mut run_up_ticks = None;
    let mut last_push = None;
    let mut drawn = true;
    loop {
        if !drawn {
            plan = next_push();
        }
        drawn = false;
        let mut fallen = false;
        for _ in done..robot.ticks_for(plan.run_before_push_s) as usize {
            // A late consequence of the previous push, or a gait that topples by itself.
            fallen = detect_fall(robot, params);
            if fallen {
                break;
            }
            robot.set_targets(gait.targets(gait_time(robot)));
            robot.tick()?;
            observe(robot, seen(KnockdownPhase::Running, false));
        }
        done = 0;

        if !fallen {
            // The push direction lives in the heading frame (forward, left, ground normal).
            let normal = robot.model().ground.normal();
            let heading = robot.torso_frame().column(0).into_owned();
            let forward = (heading - normal * heading.dot(&normal)).normalize();
            let left = normal.cross(&forward);
            let (az, el) = (
                plan.azimuth_deg.to_radians(),
                plan.elevation_deg.to_radians(),
            );
            let direction: Vector3<f64> =
                (forward * az.cos() + left * az.sin()) * el.cos() + normal * el.sin();
            let force = direction * plan.magnitude_n;
            run_up_ticks.get_or_insert(robot.ticks());
            pushes += 1;
            last_push = Some(Push {
                at_s: gait_time(robot),
                magnitude_n: plan.magnitude_n,
                azimuth_deg: plan.azimuth_deg,
                elevation_deg: plan.elevation_deg,
                force: [force.x, force.y, force.z],
            });
            for tick in 0..robot.ticks_for(params.max_run_after_push_s).max(push_ticks) {
                let pushed = tick < push_ticks;
                if pushed {
                    robot.push_head(force);
                } else {
                    robot.clear_push();
                }
                let was_fallen = fallen;
                fallen = fallen || detect_fall(robot, params);
                if !fallen {
                    robot.set_targets(gait.targets(gait_time(robot)));
                }
                robot.tick()?;
                let phase = if pushed {
                    KnockdownPhase::Pushed {
                        force: [force.x, force.y, force.z],
                    }
                } else {
                    KnockdownPhase::AfterPush
                };
                observe(robot, seen(phase, fallen && !was_fallen));
                if fallen && tick >= push_ticks {
                    break;
                }
            }
            robot.clear_push();
        }

        let last = pushes >= params.max_pushes;
        if !fallen && !last {
            continue;
        }
        let mut settled = settle(robot, params, fallen, observe)?;
        if params.nudge_n > 0.0 {
            nudge(robot, params, observe)?;
            settled = settle(robot, params, fallen, observe)?;
        }
        let n = robot.normal_in_torso();
        let posture = Posture::classify(n);
        // A robot that landed on its feet runs on and is pushed again.
        if posture != Posture::Upright || last {
            return Ok(KnockdownOutcome {
                posture,
                normal_in_torso: [n.x, n.y, n.z],
                push: last_push,
                pushes,
                held_targets: robot.targets(),
                settled,
                run_up_ticks: run_up_ticks.unwrap_or(robot.ticks()),
            });
        }
    }
}

/// True, and the reflex applied, once the torso tilts past the fall angle.
fn detect_fall(robot: &mut Robot, params: &KnockdownParams) -> bool {
    if robot.normal_in_torso().z >= params.fall_tilt_deg.to_radians().cos() {
        return false;
    }
    if params.reflex == FallReflex::Mid {
        robot.set_targets(MOTORS.map(|m| robot.model().position(m, 0)));
    }
    true
}

/// Pushes the head sideways, horizontally: along whichever of the torso's y and z axes lies
/// flatter (the y axis unless the robot lies on a side).
fn nudge(
    robot: &mut Robot,
    params: &KnockdownParams,
    observe: &mut dyn FnMut(&Robot, KnockdownTick),
) -> mujoco::Result<()> {
    let normal = robot.model().ground.normal();
    let frame = robot.torso_frame();
    let flat = |axis: usize| {
        let a = frame.column(axis).into_owned();
        a - normal * a.dot(&normal)
    };
    let (y, z) = (flat(1), flat(2));
    let direction = if y.norm() >= z.norm() { y } else { z }.normalize();
    let force = direction * params.nudge_n;
    for _ in 0..robot.ticks_for(params.nudge_s) {
        robot.push_head(force);
        robot.tick()?;
        let phase = KnockdownPhase::Nudged {
            force: [force.x, force.y, force.z],
        };
        observe(
            robot,
            KnockdownTick {
                phase,
                fall_detected: false,
            },
        );
    }
    robot.clear_push();
    Ok(())
}

/// Holds the targets until the robot is still (true) or `max_settle_s` has passed (false). A
/// fall that only begins now still triggers the reflex.
fn settle(
    robot: &mut Robot,
    params: &KnockdownParams,
    mut fallen: bool,
    observe: &mut dyn FnMut(&Robot, KnockdownTick),
) -> mujoco::Result<bool> {
    let still_ticks = robot.ticks_for(params.still_for_s);
    let mut still = 0;
    for _ in 0..robot.ticks_for(params.max_settle_s) {
        let fall_detected = !fallen && detect_fall(robot, params);
        fallen = fallen || fall_detected;
        robot.tick()?;
        observe(
            robot,
            KnockdownTick {
                phase: KnockdownPhase::Settling,
                fall_detected,
            },
        );
        let (v, w) = robot.root_speed();
        still = if v < params.still_speed[0] && w < params.still_speed[1] {
            still + 1
        } else {
            0
        };
        if still >= still_ticks {
            return Ok(true);
        }
    }
    Ok(false)
}

/// Counts of resting postures over many trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    pub trials: u64,
    pub counts: BTreeMap<Posture, u64>,
    /// Trials that had not come to rest within the settling time (still classified).
    pub unsettled: u64,
    /// Trials whose simulation diverged (they never came to rest; not in `counts`).
    pub diverged: u64,
    /// The smallest classification margin ([`Posture::margin`]) over the trials: how close the
    /// most ambiguous rest came to a class boundary (1 if there were no trials).
    pub min_margin: f64,
    /// mj_step calls simulated: the shared run-up once, then each trial from its first push.
    pub simulated_steps: u64,
    /// mj_step calls of every trial simulated alone from the start.
    pub as_defined_steps: u64,
}

impl Histogram {
    pub fn count(&self, posture: Posture) -> u64 {
        self.counts.get(&posture).copied().unwrap_or(0)
    }
    /// The fraction of the toppled trials that ended in `posture` (0 if none toppled).
    pub fn share_of_toppled(&self, posture: Posture) -> f64 {
        let toppled = self.toppled();
        if toppled == 0 {
            0.0
        } else {
            self.count(posture) as f64 / toppled as f64
        }
    }
    /// Trials that ended in one of the fallen postures.
    pub fn toppled(&self) -> u64 {
        Posture::FALLEN.iter().map(|&p| self.count(p)).sum()
    }
}

/// Runs `trials` seeded trials, trial `i` with [`trial_seed`]`(seed, i)`, in parallel on the
/// current rayon pool (the counts do not depend on it). A diverged trial is counted as such
/// and the others go on; any other error stops the histogram (the first in trial order).
pub fn histogram(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    gait: &GaitParams,
    params: &KnockdownParams,
    trials: u64,
    seed: u64,
) -> mujoco::Result<Histogram> {
    use rayon::prelude::*;
    let mut counts: BTreeMap<Posture, u64> = Posture::ALL.iter().map(|&p| (p, 0)).collect();
    let mut unsettled = 0;
    let mut diverged = 0;
    let mut min_margin: f64 = 1.0;
    let mut recorder = Robot::new(model.clone(), servo)?;
    let run_up = RunUp::record(&mut recorder, gait, params)?;
    let mut simulated_steps = recorder.steps();
    let mut as_defined_steps = 0;
    let runs: Vec<(mujoco::Result<KnockdownOutcome>, u64, u64)> = (0..trials)
        .into_par_iter()
        .map(|trial| {
            let mut robot = match Robot::new(model.clone(), servo) {
                Ok(robot) => robot,
                Err(e) => return (Err(e), 0, 0),
            };
            let outcome = knock_down_seeded(
                &mut robot,
                Some(&run_up),
                gait,
                params,
                trial_seed(seed, trial),
            );
            let from_start = robot.ticks() * robot.steps_per_tick() as u64;
            (outcome, robot.steps(), from_start)
        })
        .collect();
    for (outcome, simulated, from_start) in runs {
        simulated_steps += simulated;
        as_defined_steps += from_start;
        let outcome = match outcome {
            Ok(outcome) => outcome,
            Err(mujoco::Error::Diverged { .. }) => {
                diverged += 1;
                continue;
            }
            Err(e) => return Err(e),
        };
        *counts.entry(outcome.posture).or_default() += 1;
        unsettled += u64::from(!outcome.settled);
        min_margin = min_margin.min(Posture::margin(Vector3::from(outcome.normal_in_torso)));
    }
    Ok(Histogram {
        trials,
        counts,
        unsettled,
        diverged,
        min_margin,
        simulated_steps,
        as_defined_steps,
    })
}
