//! The step model behind [`super::PaperCells::estimate`], `runner check`, the long-run guard and the
//! single-run commands' guard: mj_step calls a cell simulates, per phase, from its settings.
//! The coefficients were measured on the full grid at the default settings (docs/performance.md,
//! "The step model"); every phase scales with the settings that drive it (timestep, control
//! period, holds, judging, the knockdown's durations and counts), in whole control ticks as
//! [`crate::robot::Robot`] simulates them, so that a setting that makes a run long makes its
//! estimate long. Pure arithmetic: it never simulates and cannot loop on a user's value.
//! Wall time then follows from a step rate measured when the estimate is made.

use crate::cell::{CellSettings, PhaseSteps};
use crate::robot::Head;
use crate::robot::knockdown::KnockdownParams;
use crate::robot::stand::StandCriteria;

/// `<option timestep>` of mjcf/minidog6m.xml, for experiments that do not override it.
pub const MJCF_TIMESTEP_S: f64 = 0.002;
/// Simulated seconds of one knockdown trial after the shared run-up (pushes, fall, settle).
const KNOCKDOWN_TRIAL_S: f64 = 18.8;
/// Trials a pair runs when its head reaches all four classes on flat ground (the original
/// head finds them within about 40); every other pair misses a class and runs them all.
const TRIALS_ALL_CLASSES: f64 = 40.0;
/// Of the search tree's nodes, the share of the judge's time a node costs on average (most
/// sequences are rejected at once; those that end upright settle and run).
const JUDGED_SHARE: f64 = 0.045;
/// Solutions per search node.
const SOLUTIONS_PER_NODE: f64 = 0.078;
/// Simulated seconds of one judged replay of a solution (its holds, settle and run; shared
/// prefixes simulated once).
const REPLAY_S: f64 = 4.0;
/// Simulated seconds of one logged replay (holds only, no judge).
const LOGGED_S: f64 = 2.0;
/// Simulated seconds per learning episode (training or greedy), before the cache.
const EPISODE_S: f64 = 8.0;
/// Share of a seed's decision steps not yet in the cache after the first seed.
const CACHE_MISS: f64 = 0.25;
/// Share of a greedy evaluation's decision steps not in the cache after a seed's first.
const EVALUATION_MISS: f64 = 0.01;
/// Slope replays simulated per flat solution: shared prefixes and the knockdown's other
/// initial states make it less than one judged replay each.
const SLOPE_REPLAY_SHARE: f64 = 0.5;
/// Greedy evaluation episodes logged per initial position (before, ¼, ½, ¾, end).
const LOGGED_EVALUATIONS: f64 = 5.0;
/// A slope cell logs its surviving solutions, on the positions its ground reaches.
const SLOPE_LOGGED_SHARE: f64 = 0.24;
/// Largest step count of one phase of one cell (about 180 years at 200 k steps/s): sums
/// over phases and many cells stay far from u64's end.
pub const PHASE_CAP: u64 = 1 << 50;

/// The control clock, as [`crate::robot::Robot`] runs it: whole ticks of
/// `round(control period / timestep)` mj_step calls (at least one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    pub dt: f64,
    pub steps_per_tick: f64,
}

impl Clock {
    pub fn new(dt: f64, control_period_s: f64) -> Clock {
        Clock {
            dt,
            steps_per_tick: (control_period_s / dt).round().max(1.0),
        }
    }

    /// The clock the coefficients were measured with: MiniDog6M's timestep, 100 Hz.
    fn reference() -> Clock {
        Clock::new(
            MJCF_TIMESTEP_S,
            CellSettings::default().servo.control_period_s,
        )
    }

    /// mj_step calls of one stretch of `seconds` ([`crate::robot::Robot::advance`]: the
    /// whole ticks that cover it); infinite where the numbers overflow.
    pub fn steps(&self, seconds: f64) -> f64 {
        let tick_s = self.steps_per_tick * self.dt;
        let ticks = (seconds / tick_s - 1e-9).ceil().max(0.0);
        let steps = ticks * self.steps_per_tick;
        if steps.is_nan() { f64::INFINITY } else { steps }
    }
}

/// A step count as a phase's figure, capped at [`PHASE_CAP`].
fn count(steps: f64) -> u64 {
    if steps.is_nan() || steps >= PHASE_CAP as f64 {
        PHASE_CAP
    } else {
        steps.round().max(0.0) as u64
    }
}

/// The longest a knockdown trial lasts after the run-up, in steps: every push after the
/// first with its longest run before it, every push with its longest run after it, and the
/// settling (twice with the nudge) at its longest.
fn longest_trial(k: &KnockdownParams, c: Clock) -> f64 {
    let pushes = f64::from(k.max_pushes.max(1));
    let before = k.run_before_push_s[0].max(k.run_before_push_s[1]);
    let settles = if k.nudge_n > 0.0 { 2.0 } else { 1.0 };
    let nudge = if k.nudge_n > 0.0 {
        c.steps(k.nudge_s)
    } else {
        0.0
    };
    (pushes - 1.0) * c.steps(before)
        + pushes * c.steps(k.max_run_after_push_s.max(k.push_duration_s))
        + settles * c.steps(k.max_settle_s)
        + nudge
}

/// Expected steps of one knockdown trial after the run-up: the measured mean, scaled by
/// how much longer the settings let a trial last than the defaults it was measured with.
pub fn trial_steps(k: &KnockdownParams, c: Clock) -> f64 {
    let reference = Clock::reference();
    let reference_steps = longest_trial(&KnockdownParams::default(), reference);
    KNOCKDOWN_TRIAL_S / reference.dt * longest_trial(k, c) / reference_steps
}

/// Steps of the run-up the trials of a model share: the settling, then the gait until the
/// latest first push.
pub fn run_up_steps(k: &KnockdownParams, c: Clock) -> f64 {
    c.steps(crate::robot::gait::SETTLE_S)
        + c.steps(k.run_before_push_s[0].max(k.run_before_push_s[1]))
}

/// The settings a decision step's cost depends on.
fn decision(hold_s: f64, criteria: &StandCriteria, c: Clock) -> f64 {
    c.steps(hold_s) + JUDGED_SHARE * judge(criteria, c)
}

/// A full judgement: the settling at its longest and the run.
fn judge(criteria: &StandCriteria, c: Clock) -> f64 {
    c.steps(criteria.settle_s) + c.steps(criteria.run_s)
}

/// What the coefficient `coefficient_s` (seconds at the reference settings) becomes with
/// these settings: scaled by `unit`, the steps of what drives it, against its reference.
fn scaled(
    coefficient_s: f64,
    unit: impl Fn(&CellSettings, Clock) -> f64,
    s: &CellSettings,
    c: Clock,
) -> f64 {
    let reference = Clock::reference();
    coefficient_s / reference.dt * unit(s, c) / unit(&CellSettings::default(), reference)
}

/// A judged replay: a solution's holds (two on average), the settling and the run.
fn replay_unit(s: &CellSettings, c: Clock) -> f64 {
    2.0 * c.steps(s.hold_s) + judge(&s.criteria, c)
}

/// A logged replay: the holds only.
fn logged_unit(s: &CellSettings, c: Clock) -> f64 {
    c.steps(s.hold_s)
}

/// An episode: decision steps.
fn episode_unit(s: &CellSettings, c: Clock) -> f64 {
    decision(s.hold_s, &s.criteria, c)
}

/// Initial positions a knockdown reaches for each head (docs/knockdown.md).
fn positions(head: Head) -> u64 {
    match head {
        Head::Original => 4,
        Head::Vertical => 3,
        Head::Round => 2,
    }
}

/// Search tree nodes: every sequence up to the depth from every reachable position.
pub fn nodes(head: Head, n: u64, depth: usize) -> u64 {
    let per_position: u64 = (1..=depth.min(64) as u32)
        .map(|d| n.saturating_pow(d))
        .fold(0, u64::saturating_add);
    per_position.saturating_mul(positions(head))
}

/// The learning settings of a cell that learns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Learning {
    pub seeds: u64,
    pub episodes: u64,
    pub eval_every: usize,
}

/// What the step model needs to know about a cell.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    pub head: Head,
    pub flat: bool,
    /// The vocabulary's primitives.
    pub primitives: u64,
    /// The cell's timestep (the MJCF's or the experiment's override), s.
    pub dt: f64,
    /// Search, judging, servo and knockdown settings.
    pub settings: &'a CellSettings,
    /// Cells (vocabularies) that share a (head, ground)'s knockdown trials.
    pub sharing: usize,
    /// Solutions (and greedy episodes) are logged.
    pub logging: bool,
    /// Learning, if the cell learns.
    pub learning: Option<Learning>,
}

pub fn phase_steps(i: &Inputs<'_>) -> PhaseSteps {
    let s = i.settings;
    let c = Clock::new(i.dt, s.servo.control_period_s);
    let k = &s.knockdown;
    // The pair's knockdown trials and run-up, shared by its vocabularies' cells.
    let sharing = i.sharing.max(1) as f64;
    let all_classes = positions(i.head) == 4 && i.flat;
    let trials = if all_classes {
        TRIALS_ALL_CLASSES.min(s.initial_trials as f64)
    } else {
        s.initial_trials as f64
    };
    let mut p = PhaseSteps {
        knockdown: count(trials * trial_steps(k, c) / sharing),
        run_up: count(run_up_steps(k, c) / sharing),
        ..PhaseSteps::default()
    };
    let positions = positions(i.head) as f64;
    let nodes = nodes(i.head, i.primitives, s.depth) as f64;
    let solutions = nodes * SOLUTIONS_PER_NODE;
    let replay = scaled(REPLAY_S, replay_unit, s, c);
    let logged = scaled(LOGGED_S, logged_unit, s, c);
    let episode = scaled(EPISODE_S, episode_unit, s, c);
    let evaluations = i.learning.map_or(1.0, |l| {
        (l.episodes / l.eval_every.max(1) as u64) as f64 + 1.0
    });
    if i.flat {
        p.search = count(nodes * decision(s.hold_s, &s.criteria, c));
        if s.sensitivity {
            // Half the timestep: twice the steps.
            let half = Clock::new(i.dt / 2.0, s.servo.control_period_s);
            p.half_dt = count(solutions * scaled(REPLAY_S, replay_unit, s, half));
        }
        if i.logging {
            let greedy = if i.learning.is_some() {
                LOGGED_EVALUATIONS.min(evaluations) * positions * episode
            } else {
                0.0
            };
            p.logging = count(solutions * logged + greedy);
        }
    } else {
        p.slope_replays = count(solutions * replay * SLOPE_REPLAY_SHARE);
        if i.logging {
            p.logging = count(solutions * SLOPE_LOGGED_SHARE * logged);
        }
    }
    if let Some(l) = i.learning {
        let seeds = l.seeds as f64;
        let episodes = l.episodes as f64;
        let miss = (1.0 + (seeds - 1.0) * CACHE_MISS) / seeds.max(1.0);
        p.learning = count(seeds * episodes * episode * miss);
        let per_seed = positions * episode * (1.0 + (evaluations - 1.0) * EVALUATION_MISS);
        p.evaluation = count(seeds * per_seed * miss);
    }
    p
}

/// Steps of `trials` knockdown trials of one model and their run-up (`runner knockdown`).
pub fn knockdown_steps(trials: u64, k: &KnockdownParams, c: Clock) -> f64 {
    run_up_steps(k, c) + trials as f64 * trial_steps(k, c)
}

/// Steps of the settling and `seconds` of gait (`runner gait`).
pub fn gait_steps(seconds: f64, c: Clock) -> f64 {
    c.steps(crate::robot::gait::SETTLE_S) + c.steps(seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tweaked(change: impl FnOnce(&mut CellSettings)) -> CellSettings {
        let mut s = CellSettings::default();
        change(&mut s);
        s
    }

    fn flat_cell(s: &CellSettings, dt: f64) -> PhaseSteps {
        phase_steps(&Inputs {
            head: Head::Original,
            flat: true,
            primitives: 5,
            dt,
            settings: s,
            sharing: 1,
            logging: true,
            learning: Some(Learning {
                seeds: 2,
                episodes: 10,
                eval_every: 5,
            }),
        })
    }

    /// At the settings the coefficients were measured with, each phase is the coefficient
    /// in seconds over the timestep (the model before it counted ticks).
    #[test]
    fn the_default_settings_keep_the_measured_coefficients() {
        let s = CellSettings::default();
        let p = flat_cell(&s, MJCF_TIMESTEP_S);
        let steps = |seconds: f64| (seconds / MJCF_TIMESTEP_S).round() as u64;
        assert_eq!(p.knockdown, steps(40.0 * KNOCKDOWN_TRIAL_S));
        assert_eq!(p.run_up, steps(0.5 + 2.0));
        let nodes = nodes(Head::Original, 5, 3) as f64;
        assert_eq!(p.search, steps(nodes * (0.75 + JUDGED_SHARE * 3.0)));
        let solutions = nodes * SOLUTIONS_PER_NODE;
        assert_eq!(p.half_dt, 2 * steps(solutions * REPLAY_S));
        assert_eq!(p.learning, steps(2.0 * 10.0 * EPISODE_S * 0.625));
    }

    /// Whole ticks: a control period far longer than a hold makes every stretch a tick.
    #[test]
    fn the_clock_counts_whole_ticks() {
        let c = Clock::new(0.002, 0.01);
        assert_eq!(
            (c.steps_per_tick, c.steps(0.75), c.steps(0.0)),
            (5.0, 375.0, 0.0)
        );
        let slow = Clock::new(0.002, 100.0);
        assert_eq!(slow.steps(0.75), 50_000.0);
        assert!((Clock::new(1e-300, 0.01).steps(1.0) / 1e300 - 1.0).abs() < 1e-9);
        assert!(Clock::new(0.0, 0.01).steps(1.0).is_infinite());
        let s = tweaked(|s| s.servo.control_period_s = 100.0);
        let base = flat_cell(&CellSettings::default(), 0.002);
        let long = flat_cell(&s, 0.002);
        for ((name, a), (_, b)) in base.phases().iter().zip(long.phases()) {
            assert!(b > 10 * a || a + b == 0, "{name}: {a} → {b}");
        }
    }

    /// Every duration and count that lengthens a phase lengthens its estimate; absurd ones
    /// reach the cap rather than overflowing.
    #[test]
    fn each_setting_drives_its_phase() {
        let base = flat_cell(&CellSettings::default(), 0.002);
        let s = tweaked(|s| s.knockdown.run_before_push_s = [1e6, 1e6]);
        assert!(flat_cell(&s, 0.002).knockdown > 1000 * base.knockdown);
        let s = tweaked(|s| s.knockdown.max_settle_s = 800.0);
        assert!(flat_cell(&s, 0.002).knockdown > 10 * base.knockdown);
        let s = tweaked(|s| s.hold_s = 75.0);
        let p = flat_cell(&s, 0.002);
        assert!(p.search > 50 * base.search && p.learning > 50 * base.learning);
        assert!(p.half_dt > 10 * base.half_dt && p.logging > 50 * base.logging);
        let tiny = flat_cell(&CellSettings::default(), 1e-300);
        let phases = tiny.phases();
        assert!(phases.iter().all(|&(_, n)| n == PHASE_CAP || n == 0));
        assert!(phases.iter().filter(|&&(_, n)| n == PHASE_CAP).count() >= 6);
        assert!(tiny.total() < u64::MAX / 1000);
    }
}
