//! One cell of the paper's grid: a (vocabulary, head, ground). On flat ground the cell runs the
//! full search from each canonical initial position, its BDI, and the timestep sensitivity of
//! every solution; on a slope it replays the flat cell's solutions from that ground's own
//! initial positions (robustness). See docs/search.md for why slopes replay instead of search.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::diversity::{self, SolutionSet, Weights};
use crate::learning::{LearningTask, StartBank};
use crate::mujoco;
use crate::primitives::{
    NamedPrimitive, StandUpTask, Stop, TransitionStore, Vocabulary, commanded_targets, execute,
    indices,
};
use crate::robot::gait::GaitParams;
use crate::robot::initial::{
    InitialState, KnockdownSteps, Knockdowns, canonical_from, canonical_initial_states,
    trials_scanned,
};
use crate::robot::knockdown::{KnockdownParams, trial_seed};
use crate::robot::model::{MjcfSource, ModelError, PhysicsOverrides, RobotModel};
use crate::robot::servo::ServoParams;
use crate::robot::stand::StandCriteria;
use crate::robot::{Ground, Head, Posture, Robot};
use crate::robustness::{Tally, replay_all};
use crate::search::{SearchSpec, tree_search_parallel};

/// Everything that fixes a cell's result besides its identity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CellSettings {
    /// Longest stand-up sequence searched.
    pub depth: usize,
    /// How long each primitive is held, s.
    pub hold_s: f64,
    pub criteria: StandCriteria,
    pub servo: ServoParams,
    pub knockdown: KnockdownParams,
    /// Knockdown trials tried per (head, ground) to find each class's canonical initial state.
    pub initial_trials: u64,
    /// Also replay every flat solution at half the timestep.
    pub sensitivity: bool,
    pub bdi_weights: Weights,
}

impl Default for CellSettings {
    fn default() -> Self {
        CellSettings {
            depth: 3,
            hold_s: 0.75,
            criteria: StandCriteria::default(),
            servo: ServoParams::default(),
            knockdown: KnockdownParams::default(),
            initial_trials: 100,
            sensitivity: true,
            bdi_weights: Weights::Equal,
        }
    }
}

/// mj_step calls per phase of a cell (docs/performance.md, "Step accounting"). A cell's result
/// holds them *as defined*: what this cell alone, run naively, would simulate (every knockdown
/// trial it needs from the start, every replay alone, every learning step with no cache); the
/// timings beside the cells hold what was *simulated* in the run, after sharing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhaseSteps {
    /// Knockdown trials up to their first push: settling and the gait.
    pub run_up: u64,
    /// Knockdown trials from their first push until they came to rest.
    pub knockdown: u64,
    /// The tree search from every initial position.
    pub search: u64,
    /// Flat cells: every solution replayed at half the timestep.
    pub half_dt: u64,
    /// Slope cells: the flat solutions replayed on this ground.
    pub slope_replays: u64,
    /// Learning: training episodes.
    pub learning: u64,
    /// Learning: greedy evaluation episodes.
    pub evaluation: u64,
    /// Replays into the MCAP log.
    pub logging: u64,
}

impl PhaseSteps {
    /// The phases by name, in order.
    pub fn phases(&self) -> [(&'static str, u64); 8] {
        [
            ("run_up", self.run_up),
            ("knockdown", self.knockdown),
            ("search", self.search),
            ("half_dt", self.half_dt),
            ("slope_replays", self.slope_replays),
            ("learning", self.learning),
            ("evaluation", self.evaluation),
            ("logging", self.logging),
        ]
    }

    pub fn total(&self) -> u64 {
        self.phases().iter().map(|(_, n)| n).sum()
    }

    /// Phase-wise sum.
    pub fn add(&mut self, other: &PhaseSteps) {
        self.run_up += other.run_up;
        self.knockdown += other.knockdown;
        self.search += other.search;
        self.half_dt += other.half_dt;
        self.slope_replays += other.slope_replays;
        self.learning += other.learning;
        self.evaluation += other.evaluation;
        self.logging += other.logging;
    }

    /// The knockdown phases.
    pub fn knockdowns(steps: KnockdownSteps) -> PhaseSteps {
        PhaseSteps {
            run_up: steps.run_up,
            knockdown: steps.trials,
            ..PhaseSteps::default()
        }
    }
}

/// The search result from one initial position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PositionResult {
    /// The head reaches this position on this ground (a knockdown ended there).
    pub reachable: bool,
    /// Sequences executed: the tree search's nodes, or the flat solutions replayed on a slope.
    pub tried: u64,
    /// Solutions as primitive names, in search order.
    pub solutions: Vec<Vec<String>>,
    /// The knockdown trial that made the initial state, if reachable.
    pub knockdown_trial: Option<u64>,
    /// Flat cells: solutions that still succeed at half the timestep.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub dt_stable: Option<Tally>,
}

impl PositionResult {
    fn unreachable() -> PositionResult {
        PositionResult {
            reachable: false,
            tried: 0,
            solutions: Vec::new(),
            knockdown_trial: None,
            dt_stable: None,
        }
    }
}

/// The JSON document of one cell (issue [Search], section 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellDocument {
    pub vocabulary: String,
    pub head: Head,
    pub ground: Ground,
    pub flx: f64,
    pub co: f64,
    /// Sum over initial positions of the per-position BDI (docs/indices.md).
    pub bdi: f64,
    pub bdi_per_position: BTreeMap<Posture, f64>,
    pub initial_positions: BTreeMap<Posture, PositionResult>,
    /// Flat cells: share of solutions that keep their outcome at half the timestep.
    pub dt_stable_share: Option<f64>,
    /// Slope cells: the flat solutions replayed here and how many still succeed.
    pub robustness: Option<Tally>,
    /// mj_step calls of this cell as defined, per phase (see [`PhaseSteps`]).
    pub steps: PhaseSteps,
}

/// Errors of one cell.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Simulation(#[from] mujoco::Error),
    #[error("BDI: {0}")]
    Bdi(#[from] diversity::BdiError),
}

impl AnalysisError {
    /// A diverged simulation, as opposed to any other failure.
    pub fn is_divergence(&self) -> bool {
        matches!(
            self,
            AnalysisError::Simulation(mujoco::Error::Diverged { .. })
        )
    }
}

/// Base seed of the knockdowns that make a (head, ground)'s initial states: the same for every
/// vocabulary, so all vocabularies start from the same states.
pub fn initial_seed(experiment_seed: u64, head: Head, ground: Ground) -> u64 {
    let label = format!("initial/{head}/{ground}");
    label
        .bytes()
        .fold(experiment_seed, |acc, b| trial_seed(acc, u64::from(b)))
}

/// The canonical initial states of (head, ground) for an experiment seed.
pub fn initial_states(
    model: &Arc<RobotModel>,
    gait: &GaitParams,
    settings: &CellSettings,
    experiment_seed: u64,
) -> mujoco::Result<BTreeMap<Posture, InitialState>> {
    let seed = initial_seed(experiment_seed, model.head, model.ground);
    canonical_initial_states(
        model,
        settings.servo,
        gait,
        &settings.knockdown,
        seed,
        settings.initial_trials,
    )
}

fn names(vocabulary: &Vocabulary, sequence: &[usize]) -> Vec<String> {
    sequence
        .iter()
        .map(|&i| vocabulary.primitives()[i].name.clone())
        .collect()
}

fn indices_of(vocabulary: &Vocabulary, sequence: &[String]) -> Vec<usize> {
    sequence
        .iter()
        .map(|n| {
            vocabulary
                .primitives()
                .iter()
                .position(|p| &p.name == n)
                .expect("sequence from this vocabulary")
        })
        .collect()
}

/// A robot of `model` at `state`.
fn robot_at(
    model: &Arc<RobotModel>,
    servo: ServoParams,
    state: &InitialState,
) -> mujoco::Result<Robot> {
    let mut robot = Robot::new(model.clone(), servo)?;
    robot.restore(&state.state)?;
    Ok(robot)
}

/// Replays `sequences` from `state` on `model` and judges each: the one replay path of the
/// sensitivity and robustness checks. Shared prefixes are simulated once ([`replay_all`]);
/// sequences with different first primitives share nothing, so each first primitive's group is
/// a parallel task (the same outcomes and step counts as one sequential `replay_all`). A
/// replay whose simulation diverges did not stand the robot up: it counts as a failure, not an
/// error. Returns the outcomes in the order given, the mj_step calls replaying each alone
/// would spend, and those simulated.
fn replay_from(
    model: &Arc<RobotModel>,
    state: &InitialState,
    vocabulary: &Vocabulary,
    sequences: &[Vec<usize>],
    sim: &Simulation<'_>,
) -> mujoco::Result<(Vec<bool>, u64, u64)> {
    let settings = sim.settings;
    let task = StandUpTask {
        actions: vocabulary.primitives(),
        execute: executor(settings.hold_s, sim.stop),
        commands: |r: &Robot, p: &NamedPrimitive| commanded_targets(r, &p.motors),
        criteria: settings.criteria,
        gait: sim.gait,
    };
    let mut groups: BTreeMap<Option<usize>, Vec<usize>> = BTreeMap::new();
    for (i, sequence) in sequences.iter().enumerate() {
        groups.entry(sequence.first().copied()).or_default().push(i);
    }
    let groups: Vec<Vec<usize>> = groups.into_values().collect();
    let replayed = in_parallel(&groups, |members| {
        let group: Vec<Vec<usize>> = members.iter().map(|&i| sequences[i].clone()).collect();
        replay_all(
            || robot_at(model, settings.servo, state),
            &task,
            &group,
            Some(sim.store),
        )
    })?;
    let mut ran = vec![false; sequences.len()];
    let (mut logical, mut simulated) = (0, 0);
    for (members, replays) in groups.iter().zip(replayed) {
        for (&i, ok) in members.iter().zip(replays.ran) {
            ran[i] = ok;
        }
        logical += replays.logical_steps;
        simulated += replays.simulated_steps;
    }
    Ok((ran, logical, simulated))
}

/// `f` of every item, each a parallel task on the current rayon pool, in the items' order; or
/// the first error in that order: parallel work reports the error a sequential run would have
/// met first, whichever thread met one first.
fn in_parallel<I: Sync, T: Send, E: Send>(
    items: &[I],
    f: impl Fn(&I) -> Result<T, E> + Sync + Send,
) -> Result<Vec<T>, E> {
    use rayon::prelude::*;
    let results: Vec<Result<T, E>> = items.par_iter().with_max_len(1).map(f).collect();
    results.into_iter().collect()
}

/// Every fallen position's result: for each one `initial` has a state for (reachable), `f` of
/// the position and its state, each a parallel task ([`in_parallel`]); the others unreachable.
/// With what else `f` returned, in [`Posture::FALLEN`] order.
fn per_position<'i, X: Send, E: Send>(
    initial: &'i BTreeMap<Posture, InitialState>,
    f: impl Fn(Posture, &'i InitialState) -> Result<(PositionResult, X), E> + Sync + Send,
) -> Result<(BTreeMap<Posture, PositionResult>, Vec<X>), E> {
    let reachable: Vec<(Posture, &InitialState)> = Posture::FALLEN
        .iter()
        .filter_map(|p| initial.get(p).map(|s| (*p, s)))
        .collect();
    let computed = in_parallel(&reachable, |&(posture, state)| f(posture, state))?;
    let mut positions: BTreeMap<Posture, PositionResult> = Posture::FALLEN
        .iter()
        .map(|&p| (p, PositionResult::unreachable()))
        .collect();
    let mut extras = Vec::with_capacity(computed.len());
    for (&(posture, _), (result, extra)) in reachable.iter().zip(computed) {
        positions.insert(posture, result);
        extras.push(extra);
    }
    Ok((positions, extras))
}

/// How a cell simulates: the gait the judge runs, the cell's settings, the run's store of
/// decision steps (shared by every cell; results never depend on what it holds), and when to
/// stop.
#[derive(Clone, Copy)]
pub struct Simulation<'a> {
    pub gait: &'a GaitParams,
    pub settings: &'a CellSettings,
    pub store: &'a TransitionStore,
    pub stop: Stop<'a>,
}

/// The one way cells execute a primitive: [`execute`] with the cell's hold, unless asked to
/// stop.
fn executor(
    hold: f64,
    stop: Stop<'_>,
) -> impl Fn(&mut Robot, &NamedPrimitive) -> mujoco::Result<()> + Copy + Sync + '_ {
    move |r: &mut Robot, p: &NamedPrimitive| {
        stop.check()?;
        execute(r, &p.motors, hold)
    }
}

/// The flat cell: full search from every reachable initial position, BDI, sensitivity.
/// `half_dt` is the same (head, flat) model at half the timestep, for the sensitivity replays.
/// Positions, and the first level's subtrees of each search, are parallel tasks on the current
/// rayon pool; the result does not depend on the pool. Returns the document (its `steps` as
/// defined) and the mj_step calls simulated per phase.
pub fn search_cell(
    vocabulary: &Vocabulary,
    model: &Arc<RobotModel>,
    half_dt: Option<&Arc<RobotModel>>,
    initial: &BTreeMap<Posture, InitialState>,
    sim: &Simulation<'_>,
    mut phase: impl FnMut(&str),
) -> Result<(CellDocument, PhaseSteps), AnalysisError> {
    let Simulation {
        gait,
        settings,
        store,
        stop,
    } = *sim;
    let hold = settings.hold_s;
    let exec = executor(hold, stop);
    let spec = SearchSpec {
        task: StandUpTask {
            actions: vocabulary.primitives(),
            execute: exec,
            commands: |r: &Robot, p: &NamedPrimitive| commanded_targets(r, &p.motors),
            criteria: settings.criteria,
            gait,
        },
        depth: settings.depth,
        record_end_states: false,
        store: Some(store),
    };
    let sensitivity = settings.sensitivity && half_dt.is_some();
    phase(if sensitivity {
        "search and half-dt replays"
    } else {
        "search"
    });
    // Each position's result with its as-defined and simulated steps.
    let (positions, spent) = per_position(initial, |_, state| {
        let found = tree_search_parallel(|| robot_at(model, settings.servo, state), &spec)?;
        let mut defined = PhaseSteps {
            search: found.steps,
            ..PhaseSteps::default()
        };
        let mut simulated = PhaseSteps {
            search: found.simulated_steps,
            ..PhaseSteps::default()
        };
        let dt_stable = match half_dt.filter(|_| sensitivity) {
            Some(half) => {
                let (ran, logical, simulated_here) =
                    replay_from(half, state, vocabulary, &found.solutions, sim)?;
                defined.half_dt = logical;
                simulated.half_dt = simulated_here;
                let mut tally = Tally::default();
                ran.into_iter().for_each(|ok| tally.add(ok));
                Some(tally)
            }
            None => None,
        };
        let result = PositionResult {
            reachable: true,
            tried: found.tried,
            solutions: found
                .solutions
                .iter()
                .map(|s| names(vocabulary, s))
                .collect(),
            knockdown_trial: Some(state.trial),
            dt_stable,
        };
        Ok::<_, mujoco::Error>((result, (defined, simulated)))
    })?;
    let mut steps = PhaseSteps::default();
    let mut simulated = PhaseSteps::default();
    for (defined, sim) in spent {
        steps.add(&defined);
        simulated.add(&sim);
    }
    let doc = finish(vocabulary, model, positions, settings, steps, None)?;
    Ok((doc, simulated))
}

/// A slope cell: replays the flat cell's solutions from this ground's initial positions, the
/// positions in parallel. Returns the document and the mj_step calls simulated per phase.
pub fn replay_cell(
    vocabulary: &Vocabulary,
    model: &Arc<RobotModel>,
    initial: &BTreeMap<Posture, InitialState>,
    flat: &CellDocument,
    sim: &Simulation<'_>,
    mut phase: impl FnMut(&str),
) -> Result<(CellDocument, PhaseSteps), AnalysisError> {
    let settings = sim.settings;
    phase("slope replays");
    // Each position's result with its replays' tally and their logical and simulated steps.
    let (positions, spent) = per_position(initial, |posture, state| {
        let flat_solutions = flat
            .initial_positions
            .get(&posture)
            .map(|p| p.solutions.as_slice())
            .unwrap_or(&[]);
        let sequences: Vec<Vec<usize>> = flat_solutions
            .iter()
            .map(|s| indices_of(vocabulary, s))
            .collect();
        let (ran, logical, simulated_here) =
            replay_from(model, state, vocabulary, &sequences, sim)?;
        let mut tally = Tally::default();
        let mut valid = Vec::new();
        for (sequence, ok) in flat_solutions.iter().zip(ran) {
            tally.add(ok);
            if ok {
                valid.push(sequence.clone());
            }
        }
        let result = PositionResult {
            reachable: true,
            tried: flat_solutions.len() as u64,
            solutions: valid,
            knockdown_trial: Some(state.trial),
            dt_stable: None,
        };
        Ok::<_, mujoco::Error>((result, (tally, logical, simulated_here)))
    })?;
    let mut steps = PhaseSteps::default();
    let mut simulated = PhaseSteps::default();
    let mut robustness = Tally::default();
    for (tally, logical, sim) in spent {
        robustness.merge(tally);
        steps.slope_replays += logical;
        simulated.slope_replays += sim;
    }
    let doc = finish(
        vocabulary,
        model,
        positions,
        settings,
        steps,
        Some(robustness),
    )?;
    Ok((doc, simulated))
}

/// The cell's document from its positions' results: its BDI, the share of solutions that keep
/// at half the timestep over the positions that replayed them (none on a slope), and a slope
/// cell's `robustness`.
fn finish(
    vocabulary: &Vocabulary,
    model: &RobotModel,
    positions: BTreeMap<Posture, PositionResult>,
    settings: &CellSettings,
    steps: PhaseSteps,
    robustness: Option<Tally>,
) -> Result<CellDocument, AnalysisError> {
    let dt_stable_share = {
        let mut total = Tally::default();
        positions
            .values()
            .filter_map(|p| p.dt_stable)
            .for_each(|t| total.merge(t));
        total.share()
    };
    let set: SolutionSet = positions
        .iter()
        .filter(|(_, p)| p.reachable)
        .map(|(k, p)| (*k, p.solutions.clone()))
        .collect();
    let bdi = diversity::cell_bdi(&set, settings.bdi_weights)?;
    Ok(CellDocument {
        vocabulary: vocabulary.name().to_owned(),
        head: model.head,
        ground: model.ground,
        flx: indices::vocabulary_flx(vocabulary).value(),
        co: indices::vocabulary_co(vocabulary).value(),
        bdi: bdi.total,
        bdi_per_position: bdi.per_position.iter().map(|(k, b)| (*k, b.bdi)).collect(),
        initial_positions: positions,
        dt_stable_share,
        robustness,
        steps,
    })
}

/// Loads the (head, ground) model and, if asked, its half-timestep twin for the sensitivity
/// replays.
pub fn load_models(
    source: &MjcfSource,
    head: Head,
    ground: Ground,
    with_half_dt: bool,
) -> Result<(Arc<RobotModel>, Option<Arc<RobotModel>>), ModelError> {
    let model = Arc::new(RobotModel::load(
        source,
        head,
        ground,
        PhysicsOverrides::default(),
    )?);
    let half = if with_half_dt {
        let dt = model.model.timestep() / 2.0;
        Some(Arc::new(RobotModel::load(
            source,
            head,
            ground,
            PhysicsOverrides {
                timestep: Some(dt),
                ..PhysicsOverrides::default()
            },
        )?))
    } else {
        None
    };
    Ok((model, half))
}

/// Knockdown trials in the learner's start bank per (head, ground).
pub const BANK_TRIALS: u64 = 32;

/// What a (head, ground)'s cells start from, made by one run of knockdown trials.
pub struct Prepared {
    pub states: BTreeMap<Posture, InitialState>,
    /// The learner's start bank, if asked for.
    pub bank: Option<StartBank>,
    /// The trials' mj_step calls as defined: every trial the states and bank need, each alone
    /// from the start.
    pub as_defined: KnockdownSteps,
    /// The mj_step calls simulated: the run-up once, every trial run (some ahead of need).
    pub simulated: KnockdownSteps,
}

/// The canonical initial states of (head, ground) and, with `bank`, the learner's start bank,
/// from one run of knockdown trials: the bank's trials are the first ones the initial states
/// tried, so they are simulated once for both. Trials run in parallel on the current rayon
/// pool; the states and bank are those of a sequential run.
pub fn initial_states_and_bank(
    model: &Arc<RobotModel>,
    gait: &GaitParams,
    settings: &CellSettings,
    experiment_seed: u64,
    bank: bool,
) -> mujoco::Result<Prepared> {
    let seed = initial_seed(experiment_seed, model.head, model.ground);
    let mut trials = Knockdowns::new(model, settings.servo, gait, &settings.knockdown, seed);
    if bank {
        trials.scan(settings.initial_trials.max(BANK_TRIALS), BANK_TRIALS);
    }
    let states = canonical_from(&mut trials, settings.initial_trials)?;
    let mut needed = trials_scanned(&states, settings.initial_trials);
    let bank = if bank {
        needed = needed.max(BANK_TRIALS);
        Some(StartBank::from_knockdowns(
            &mut trials,
            BANK_TRIALS,
            &states,
        )?)
    } else {
        None
    };
    Ok(Prepared {
        as_defined: trials.as_defined(needed),
        simulated: trials.simulated(),
        states,
        bank,
    })
}

/// The learning task of a vocabulary on a (head, ground): its primitives executed through the
/// one primitive path with the cell's hold time, trained from `bank`, evaluated from `initial`.
pub fn learning_task<'a>(
    vocabulary: &'a Vocabulary,
    model: &'a Arc<RobotModel>,
    gait: &'a GaitParams,
    settings: &CellSettings,
    bank: &'a StartBank,
    initial: &'a BTreeMap<Posture, InitialState>,
    stop: Stop<'a>,
) -> LearningTask<
    'a,
    NamedPrimitive,
    impl Fn(&mut Robot, &NamedPrimitive) -> mujoco::Result<()> + Sync + 'a,
> {
    let hold = settings.hold_s;
    LearningTask {
        model,
        servo: settings.servo,
        task: StandUpTask {
            actions: vocabulary.primitives(),
            execute: executor(hold, stop),
            commands: |r: &Robot, p: &NamedPrimitive| commanded_targets(r, &p.motors),
            criteria: settings.criteria,
            gait,
        },
        bank,
        evaluation: initial,
    }
}
