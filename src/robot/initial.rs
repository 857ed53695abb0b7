//! Canonical initial positions: for each (head, ground) and each fallen class, the first
//! knockdown trial (in trial order from a fixed seed) that came to rest in that class. Its
//! settled state, with the targets the motors hold at rest, is where every stand-up search
//! starts: mid for every motor with the default fall reflex (`FallReflex::Mid`, set when the
//! fall is detected), so a Don't-Care in a first primitive keeps a motor at mid; the gait's
//! targets at the fall only with `FallReflex::HoldGait`.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::gait::GaitParams;
use super::knockdown::{KnockdownOutcome, KnockdownParams, RunUp, knock_down_seeded, trial_seed};
use super::model::RobotModel;
use super::servo::ServoParams;
use super::sim::RobotSnapshot;
use super::{Posture, Robot};
use crate::mujoco;

/// One canonical initial state.
#[derive(Debug, Clone)]
pub struct InitialState {
    /// Index of the knockdown trial that produced it (seed = `trial_seed(seed, trial)`).
    pub trial: u64,
    pub outcome: KnockdownOutcome,
    pub state: RobotSnapshot,
}

/// The initial states found for the fallen classes within `max_trials` trials. A class missing
/// from the map was not reached: the head cannot (or practically does not) come to rest there.
/// Only trials that came to rest count; a trial whose simulation diverges (seen on 30° slopes,
/// where a toppled round-headed robot can roll downhill until the contacts blow up) did not
/// come to rest and gives no state. If every trial diverges the model is broken rather than
/// the trials unlucky, and the first divergence is the error.
pub fn canonical_initial_states(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    gait: &GaitParams,
    params: &KnockdownParams,
    seed: u64,
    max_trials: u64,
) -> mujoco::Result<BTreeMap<Posture, InitialState>> {
    canonical_from(
        &mut Knockdowns::new(model, servo, gait, params, seed),
        max_trials,
    )
}

/// [`canonical_initial_states`] drawing on `trials` (which keeps every trial it ran). Trials
/// are simulated in parallel ([`Knockdowns::scan`]) and looked at in index order, so the states
/// are those of a sequential scan whatever the thread count.
pub fn canonical_from(
    trials: &mut Knockdowns<'_>,
    max_trials: u64,
) -> mujoco::Result<BTreeMap<Posture, InitialState>> {
    trials.scan(max_trials, 0);
    let mut found = BTreeMap::new();
    let mut divergences = Divergences::default();
    for trial in 0..max_trials {
        let Some(end) = divergences.note(trials.trial(trial)?.map_err(Clone::clone))? else {
            continue;
        };
        let outcome = end.outcome;
        if outcome.settled
            && outcome.posture != Posture::Upright
            && !found.contains_key(&outcome.posture)
        {
            found.insert(
                outcome.posture,
                InitialState {
                    trial,
                    outcome,
                    state: end.state.clone(),
                },
            );
            if found.len() == Posture::FALLEN.len() {
                break;
            }
        }
    }
    divergences.unless_all()?;
    Ok(found)
}

/// How many trials a scan for canonical states looks at: up to the one that completed the set
/// of fallen classes, or all `max_trials` if some class was never reached.
pub fn trials_scanned(states: &BTreeMap<Posture, InitialState>, max_trials: u64) -> u64 {
    if states.len() == Posture::FALLEN.len() {
        states.values().map(|s| s.trial + 1).max().unwrap_or(0)
    } else {
        max_trials
    }
}

/// Where one knockdown trial came to rest.
#[derive(Debug, Clone)]
pub struct TrialEnd {
    pub outcome: KnockdownOutcome,
    pub state: RobotSnapshot,
}

/// One simulated trial: how it ended and what it cost.
struct TrialRun {
    /// Its end, or the error that stopped it (a divergence or anything else; which one matters
    /// only when the trial is looked at, see [`Knockdowns::trial`]).
    end: Result<TrialEnd, mujoco::Error>,
    /// mj_step calls simulated for it (after the shared run-up, where it resumed from it).
    simulated: u64,
    /// mj_step calls of the trial simulated from the start: its control ticks × steps per tick.
    from_start: u64,
    /// Of `from_start`, those before its first push (settle and gait): the run-up's part.
    before_push: u64,
}

/// mj_step calls of knockdown trials, split into the run-up (settle and gait up to the first
/// push) and the rest of the trials (docs/performance.md, "Step accounting").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct KnockdownSteps {
    pub run_up: u64,
    pub trials: u64,
}

/// The knockdown trials `0, 1, …` of one model and seed (trial i pushes with
/// `trial_seed(seed, i)`), each simulated at most once and from the shared [`RunUp`]: the
/// canonical initial states and the learner's start bank draw on the same trials. Missing
/// trials are simulated in parallel on the current rayon pool ([`Self::scan`]);
/// each trial depends on its index alone, so results never depend on the thread count.
pub struct Knockdowns<'a> {
    model: &'a Arc<RobotModel>,
    servo: ServoParams,
    gait: &'a GaitParams,
    params: &'a KnockdownParams,
    seed: u64,
    /// Recorded on first use; `Some(None)` if the undisturbed gait itself diverged.
    run_up: Option<Option<RunUp>>,
    /// mj_step calls the run-up's recording simulated.
    run_up_steps: u64,
    /// The first error recording the run-up met that was not a divergence.
    run_up_error: Option<mujoco::Error>,
    /// Per trial index: its run, once simulated.
    runs: Vec<Option<TrialRun>>,
}

impl<'a> Knockdowns<'a> {
    pub fn new(
        model: &'a Arc<RobotModel>,
        servo: ServoParams,
        gait: &'a GaitParams,
        params: &'a KnockdownParams,
        seed: u64,
    ) -> Knockdowns<'a> {
        Knockdowns {
            model,
            servo,
            gait,
            params,
            seed,
            run_up: None,
            run_up_steps: 0,
            run_up_error: None,
            runs: Vec::new(),
        }
    }

    /// Simulates trials `0, 1, …` on the current rayon pool until the completed prefix decides a
    /// canonical scan (every fallen class has come to rest in it, or a trial in it failed with
    /// an error other than a divergence) and holds at least `at_least` trials, or until
    /// `max` trials have run. Each thread claims the next index when it is free, so nobody waits
    /// for a batch to end, and at most one trial per thread is simulated beyond the deciding
    /// one. On one thread this is the sequential scan itself.
    pub fn scan(&mut self, max: u64, at_least: u64) {
        use std::sync::Mutex;
        use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
        self.record_run_up();
        let end = usize::try_from(max).expect("trial index fits in memory");
        if self.runs.len() < end {
            self.runs.resize_with(end, || None);
        }
        let runs = Mutex::new(std::mem::take(&mut self.runs));
        if decided(&runs.lock().expect("runs"), at_least, max) {
            self.runs = runs.into_inner().expect("runs");
            return;
        }
        let next = AtomicU64::new(0);
        let stop = AtomicBool::new(false);
        let this = &*self;
        let claim = || {
            while !stop.load(Ordering::Relaxed) {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= max {
                    break;
                }
                if runs.lock().expect("runs")[i as usize].is_some() {
                    continue;
                }
                let run = this.simulate(i);
                let mut runs = runs.lock().expect("runs");
                runs[i as usize] = Some(run);
                if decided(&runs, at_least, max) {
                    stop.store(true, Ordering::Relaxed);
                }
            }
        };
        rayon::scope(|s| {
            for _ in 1..rayon::current_num_threads() {
                s.spawn(|_| claim());
            }
            claim();
        });
        self.runs = runs.into_inner().expect("runs");
    }

    fn record_run_up(&mut self) {
        if self.run_up.is_some() {
            return;
        }
        let recorded = Robot::new(self.model.clone(), self.servo).and_then(|mut robot| {
            let run_up = RunUp::record(&mut robot, self.gait, self.params);
            self.run_up_steps = robot.steps();
            run_up
        });
        self.run_up = Some(match recorded {
            Ok(run_up) => Some(run_up),
            Err(mujoco::Error::Diverged { .. }) => None,
            Err(e) => {
                self.run_up_error = Some(e);
                None
            }
        });
    }

    fn simulate(&self, i: u64) -> TrialRun {
        let failed = |e| TrialRun {
            end: Err(e),
            simulated: 0,
            from_start: 0,
            before_push: 0,
        };
        if let Some(e) = &self.run_up_error {
            return failed(e.clone());
        }
        let run_up = self.run_up.as_ref().and_then(Option::as_ref);
        let mut robot = match Robot::new(self.model.clone(), self.servo) {
            Ok(robot) => robot,
            Err(e) => return failed(e),
        };
        let seed = trial_seed(self.seed, i);
        let end =
            knock_down_seeded(&mut robot, run_up, self.gait, self.params, seed).map(|outcome| {
                TrialEnd {
                    outcome,
                    state: robot.snapshot(),
                }
            });
        let per_tick = robot.steps_per_tick() as u64;
        TrialRun {
            before_push: end
                .as_ref()
                .map_or(0, |e| e.outcome.run_up_ticks * per_tick),
            from_start: robot.ticks() * per_tick,
            simulated: robot.steps(),
            end,
        }
    }

    /// Trial `i`'s end, simulating it if it has not run yet; a divergence is the inner error
    /// (the trial never came to rest), other failures the outer one.
    pub fn trial(&mut self, i: u64) -> mujoco::Result<Result<&TrialEnd, &mujoco::Error>> {
        let index = usize::try_from(i).expect("trial index fits in memory");
        if self.runs.len() <= index {
            self.runs.resize_with(index + 1, || None);
        }
        if self.runs[index].is_none() {
            self.record_run_up();
            self.runs[index] = Some(self.simulate(i));
        }
        match &self.runs[index].as_ref().expect("just run").end {
            Ok(end) => Ok(Ok(end)),
            Err(e @ mujoco::Error::Diverged { .. }) => Ok(Err(e)),
            Err(e) => Err(e.clone()),
        }
    }

    /// mj_step calls simulated so far: the run-up's recording once, and every trial run
    /// (including those simulated ahead of a scan's end).
    pub fn simulated(&self) -> KnockdownSteps {
        KnockdownSteps {
            run_up: self.run_up_steps,
            trials: self.runs.iter().flatten().map(|r| r.simulated).sum(),
        }
    }

    /// mj_step calls of trials `0..n` each simulated alone from the start: what a run that
    /// needs those trials costs as defined, with nothing shared. Trials not run count 0.
    pub fn as_defined(&self, n: u64) -> KnockdownSteps {
        let runs = self.runs.iter().take(n as usize).flatten();
        let (mut run_up, mut total) = (0, 0);
        for r in runs {
            run_up += r.before_push;
            total += r.from_start;
        }
        KnockdownSteps {
            run_up,
            trials: total - run_up,
        }
    }
}

/// Whether the completed prefix of `runs` decides a canonical scan of at most `max` trials and
/// holds at least `at_least` of them (see [`Knockdowns::scan`]).
fn decided(runs: &[Option<TrialRun>], at_least: u64, max: u64) -> bool {
    let mut found = std::collections::BTreeSet::new();
    let mut complete = 0;
    for run in runs.iter().take(max as usize) {
        let Some(run) = run else {
            break;
        };
        complete += 1;
        match &run.end {
            Ok(end) => {
                let o = &end.outcome;
                if o.settled && o.posture != Posture::Upright {
                    found.insert(o.posture);
                }
            }
            Err(mujoco::Error::Diverged { .. }) => {}
            Err(_) => return true,
        }
        if complete >= at_least && found.len() == Posture::FALLEN.len() {
            return true;
        }
    }
    complete >= max
}

/// Knockdown trials that diverged, among those run: one is a trial that never came to rest;
/// all of them is an error (the first one).
#[derive(Debug, Default)]
pub struct Divergences {
    completed: u64,
    first: Option<mujoco::Error>,
}

impl Divergences {
    /// The trial's outcome, `None` for a divergence; other errors pass through.
    pub fn note<T>(&mut self, result: mujoco::Result<T>) -> mujoco::Result<Option<T>> {
        match result {
            Ok(outcome) => {
                self.completed += 1;
                Ok(Some(outcome))
            }
            Err(e @ mujoco::Error::Diverged { .. }) => {
                self.first.get_or_insert(e);
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// Err with the first divergence if no trial completed.
    pub fn unless_all(self) -> mujoco::Result<()> {
        match self.first {
            Some(e) if self.completed == 0 => Err(e),
            _ => Ok(()),
        }
    }
}
