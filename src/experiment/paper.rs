//! The paper's cells, plugged into the grid: full search, BDI, sensitivity and learning on flat
//! ground; robustness replays on slopes (src/cell.rs). Initial states and the learner's start
//! bank are computed once per (head, ground) and shared by every vocabulary's cell.

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::once::HelpingOnce;
use super::{
    CellComputer, CellContext, CellError, CellEstimate, CellId, CellOutput, Experiment, LogKind,
    ModelCache,
};
use crate::cell::{self, CellDocument, CellSettings, PhaseSteps};
use crate::experiment::log::{CellLog, FrameScalars, NoteLevel};
use crate::experiment::replay::{Moment, Recipe, RecipeStep, SequenceHeader};
use crate::learning::{self, LearningParams, LearningResult, StartBank, TransitionStore};
use crate::primitives::{Vocabularies, Vocabulary};
use crate::robot::initial::InitialState;
use crate::robot::knockdown::KnockdownPhase;
use crate::robot::model::{PhysicsOverrides, RobotModel};
use crate::robot::{Head, Posture, Robot};

type States = BTreeMap<Posture, InitialState>;

/// What every cell of a (head, ground) starts from: the canonical initial states and, where
/// learning applies, the learner's start bank, both from one run of knockdown trials.
struct Starts {
    states: States,
    bank: Option<StartBank>,
    /// The knockdown trials' mj_step calls as defined (the same for every cell of the pair).
    as_defined: PhaseSteps,
    /// The knockdown trials' mj_step calls simulated, once for the pair.
    simulated: PhaseSteps,
}

/// A value computed once per (head, ground name), shared by every worker (a worker that finds
/// it being computed helps with its parallel pieces); errors are kept (a divergence stays a
/// divergence for every cell that needs the value).
type PerModel<T> = Mutex<HashMap<(Head, String), Arc<HelpingOnce<Result<Arc<T>, CellError>>>>>;

/// A simulation error of a shared computation, prefixed with what was being computed.
fn shared_error(what: &str, e: crate::mujoco::Error) -> CellError {
    match CellError::from(e) {
        CellError::Diverged(r) => CellError::Diverged(format!("{what}: {r}")),
        CellError::Failed(r) => CellError::Failed(format!("{what}: {r}")),
        CellError::Cancelled => CellError::Cancelled,
    }
}

/// A cell's JSON: the search document and, where configured, the learning results.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PaperCellResult {
    #[serde(flatten)]
    pub cell: CellDocument,
    pub learning: Option<LearningResult>,
}

/// The real cell computer.
pub struct PaperCells {
    vocabularies: Vocabularies,
    settings: CellSettings,
    learning: LearningParams,
    starts: PerModel<Starts>,
    /// Every decision step of the run (search nodes, replays, learning and evaluation
    /// episodes, of every vocabulary and model), simulated once while remembered (exact:
    /// keyed by model, start and commanded targets; src/primitives/transitions.rs).
    transitions: TransitionStore,
    /// The MJCF's timestep per head, for the step model ([`PaperCells::mjcf_timestep`]).
    mjcf_timesteps: [OnceLock<f64>; 3],
}

impl PaperCells {
    pub fn new(exp: &Experiment) -> Result<PaperCells, String> {
        let vocabularies = Vocabularies::from_yaml(&exp.vocabularies.yaml).map_err(|e| {
            let file = exp
                .vocabularies
                .source
                .as_ref()
                .map(|p| p.display().to_string());
            format!(
                "{}: {e}",
                file.unwrap_or_else(|| exp.file.display().to_string())
            )
        })?;
        for name in &exp.grid.vocabularies {
            if vocabularies.get(name).is_none() {
                let valid: Vec<&str> = vocabularies.all().iter().map(|v| v.name()).collect();
                return Err(format!(
                    "{}: unknown vocabulary '{name}'; valid: {}",
                    exp.file.display(),
                    valid.join(", ")
                ));
            }
        }
        let settings = CellSettings {
            depth: exp.search.depth,
            hold_s: exp.search.hold_s,
            sensitivity: exp.search.sensitivity,
            criteria: exp.criteria,
            servo: exp.servo,
            knockdown: exp.knockdown,
            ..CellSettings::default()
        };
        let l = &exp.learning;
        let mut learning = LearningParams {
            seeds: l.seeds as usize,
            episodes: l.episodes as usize,
            // Seeds are tasks on the grid's pool: a worker with nothing else to do takes some.
            parallel: true,
            ..LearningParams::default()
        };
        learning.qlambda.epsilon = l.epsilon;
        learning.qlambda.alpha = l.alpha;
        learning.qlambda.gamma = l.gamma;
        learning.qlambda.lambda = l.lambda;
        let transitions =
            learning::observing_store(&learning.state, TransitionStore::DEFAULT_BUDGET);
        Ok(PaperCells {
            vocabularies,
            settings,
            learning,
            starts: Mutex::default(),
            transitions,
            mjcf_timesteps: Default::default(),
        })
    }

    /// The same computer with a transition store of `bytes` (results never depend on it).
    pub fn with_store_budget(mut self, bytes: usize) -> PaperCells {
        self.transitions = learning::observing_store(&self.learning.state, bytes);
        self
    }

    fn simulation<'a>(&'a self, exp: &'a Experiment, stop: cell::Stop<'a>) -> cell::Simulation<'a> {
        cell::Simulation {
            gait: &exp.gait,
            settings: &self.settings,
            store: &self.transitions,
            stop,
        }
    }

    /// The cells' search settings.
    pub fn settings(&self) -> &CellSettings {
        &self.settings
    }

    /// The learners' settings (the seed is each cell's own, [`super::cell_seed`]).
    pub fn learning_params(&self) -> &LearningParams {
        &self.learning
    }

    /// A vocabulary of the experiment's vocabularies file, by name.
    pub fn vocabulary_named(&self, name: &str) -> Option<&Vocabulary> {
        self.vocabularies.get(name)
    }

    /// What the run's transition store did so far.
    pub fn store_stats(&self) -> crate::primitives::StoreStats {
        self.transitions.stats()
    }

    fn vocabulary(&self, name: &str) -> Result<&Vocabulary, CellError> {
        self.vocabularies
            .get(name)
            .ok_or_else(|| CellError::failed(format!("unknown vocabulary '{name}'")))
    }

    /// Computes a shared per-(head, ground) value once; other workers asking help compute it.
    /// The flag tells whether this call computed it.
    fn shared<T>(
        map: &PerModel<T>,
        key: (Head, String),
        make: impl FnOnce() -> Result<T, CellError>,
    ) -> (Result<Arc<T>, CellError>, bool) {
        let slot = map
            .lock()
            .expect("cache lock")
            .entry(key)
            .or_default()
            .clone();
        let mut computed = false;
        let value = slot.get_or_init(|| {
            computed = true;
            make().map(Arc::new)
        });
        (value, computed)
    }

    /// The (head, ground)'s starts, and whether this call computed them.
    fn starts(
        &self,
        model: &Arc<RobotModel>,
        exp: &Experiment,
    ) -> (Result<Arc<Starts>, CellError>, bool) {
        let key = (model.head, model.ground.name());
        let bank = exp.learning.applies_to(&model.ground);
        Self::shared(&self.starts, key, || {
            let prepared =
                cell::initial_states_and_bank(model, &exp.gait, &self.settings, exp.seed, bank)
                    .map_err(|e| shared_error("knockdown", e))?;
            Ok(Starts {
                states: prepared.states,
                bank: prepared.bank,
                as_defined: PhaseSteps::knockdowns(prepared.as_defined),
                simulated: PhaseSteps::knockdowns(prepared.simulated),
            })
        })
    }

    fn learn(
        &self,
        vocabulary: &Vocabulary,
        model: &Arc<RobotModel>,
        starts: &Starts,
        ctx: &CellContext<'_>,
    ) -> Result<(LearningResult, learning::LearnSteps), CellError> {
        let exp = ctx.experiment();
        let bank = starts
            .bank
            .as_ref()
            .ok_or_else(|| CellError::failed("no start bank for a ground learning applies to"))?;
        let states = &starts.states;
        let task = cell::learning_task(
            vocabulary,
            model,
            &exp.gait,
            &self.settings,
            bank,
            states,
            ctx.stop(),
        );
        ctx.phase(format!(
            "learning: {} seeds × {} episodes",
            self.learning.seeds, self.learning.episodes
        ));
        let params = LearningParams {
            seed: ctx.seed(),
            ..self.learning.clone()
        };
        learning::learn_counted(&task, &params, vocabulary.name(), Some(&self.transitions)).map_err(
            |e| match e {
                learning::LearningError::Mujoco(m) => CellError::from(m),
                other => CellError::failed(other),
            },
        )
    }

    /// Logs the story of every initial state into the cell's MCAP log: its knockdown trial
    /// re-simulated from the spawn pose (settle, run-up, push, fall, rest), whose end state
    /// must be the canonical state bit for bit. Returns the mj_step calls it made.
    fn log_stories(
        &self,
        model: &Arc<RobotModel>,
        states: &States,
        exp: &Experiment,
        ctx: &CellContext<'_>,
    ) -> Result<u64, CellError> {
        if states.is_empty() {
            ctx.no_log(
                "no log: no fallen class was reached in the knockdown trials, so there is no \
                 knockdown, stand-up or learning episode to show",
            );
            return Ok(0);
        }
        let Some(mut log) = ctx.log(LogKind::Solution)? else {
            return Ok(0);
        };
        ctx.phase("logging knockdowns");
        // The plate covers every place the robot comes to rest (it runs there from the origin).
        for state in states.values() {
            let mut robot = Robot::new(model.clone(), self.settings.servo)?;
            robot.restore(&state.state)?;
            let c = robot.torso_centre();
            log.cover([c.x, c.y]);
        }
        let seed = cell::initial_seed(exp.seed, model.head, model.ground);
        let mut steps = 0;
        for (k, (posture, state)) in states.iter().enumerate() {
            let recipe = Recipe::knockdown_of(state, seed, exp.gait, self.settings.knockdown);
            let mut robot = Robot::new(model.clone(), self.settings.servo)?;
            let header =
                SequenceHeader::new(recipe.clone(), self.settings.servo, &robot.snapshot());
            let id = STORY_SEQUENCE_IDS + k as u64;
            let label = format!(
                "knockdown trial {} → {posture} (run-up, push, fall, rest)",
                state.trial
            );
            log.begin_sequence(id, &label, header.to_json())?;
            let mut failure = None;
            let mut last_phase = None;
            let run = recipe.run(&mut robot, |r, moment| {
                let Moment::Knockdown(tick) = moment else {
                    return;
                };
                let push = match tick.phase {
                    KnockdownPhase::Pushed { force } | KnockdownPhase::Nudged { force } => {
                        Some(force)
                    }
                    _ => None,
                };
                let phase = std::mem::discriminant(&tick.phase);
                let mut notes = Vec::new();
                if last_phase != Some(phase) {
                    notes.push(match tick.phase {
                        KnockdownPhase::Spawn => "settling at the spawn pose, motors at mid".into(),
                        KnockdownPhase::Running => "running the gait".into(),
                        KnockdownPhase::Pushed { force } => format!(
                            "push on the head: {:.1} N, world ({:.1}, {:.1}, {:.1})",
                            nalgebra::Vector3::from(force).norm(),
                            force[0],
                            force[1],
                            force[2]
                        ),
                        KnockdownPhase::AfterPush => "push over, running on".into(),
                        KnockdownPhase::Settling => "holding the targets until still".into(),
                        KnockdownPhase::Nudged { .. } => {
                            "nudged sideways: a rest must survive it".into()
                        }
                    });
                }
                last_phase = Some(phase);
                if tick.fall_detected {
                    notes.push("fall detected: the reflex sets every motor to mid".to_owned());
                }
                let scalars = FrameScalars {
                    push,
                    ..FrameScalars::default()
                };
                for note in notes {
                    if failure.is_none() {
                        failure = log.note(NoteLevel::Info, &note).err();
                    }
                }
                if failure.is_none() {
                    failure = log.frame(r, &scalars).err();
                }
            });
            if let Some(e) = failure {
                return Err(e.into());
            }
            run.map_err(|e| CellError::failed(format!("logging knockdown trial: {e}")))?;
            steps += robot.steps();
            if robot.snapshot().digest() != state.state.digest() {
                return Err(CellError::failed(format!(
                    "the logged knockdown trial {} of {posture} did not end in the canonical \
                     state (a determinism bug: please report it)",
                    state.trial
                )));
            }
            log.note(NoteLevel::Info, &format!("at rest: {posture}"))?;
            log.end_sequence();
        }
        Ok(steps)
    }

    /// Replays every solution of the cell into its MCAP log (the same execution path).
    fn log_solutions(
        &self,
        vocabulary: &Vocabulary,
        model: &Arc<RobotModel>,
        states: &States,
        doc: &CellDocument,
        ctx: &CellContext<'_>,
    ) -> Result<u64, CellError> {
        let Some(mut log) = ctx.log(LogKind::Solution)? else {
            return Ok(0);
        };
        ctx.phase("logging solutions");
        let mut id = 0;
        let mut steps = 0;
        for (posture, result) in &doc.initial_positions {
            let Some(state) = states.get(posture) else {
                continue;
            };
            for sequence in &result.solutions {
                let actions: Vec<usize> = sequence
                    .iter()
                    .map(|name| {
                        vocabulary
                            .primitives()
                            .iter()
                            .position(|p| &p.name == name)
                            .expect("own solution")
                    })
                    .collect();
                let label = format!("{posture}: {}", sequence.join(" → "));
                let scalars = |_, index| FrameScalars {
                    primitive: Some(index),
                    ..FrameScalars::default()
                };
                steps += self.replay_logged(
                    &mut log, id, &label, vocabulary, model, state, &actions, scalars,
                )?;
                id += 1;
            }
        }
        Ok(steps)
    }

    /// Replays a sample of the learner's episodes into the MCAP log: seed 0's greedy
    /// evaluation episodes (from every initial position) before learning, at a quarter, half
    /// and three quarters of the episodes, and at the end. They start from the canonical
    /// initial states and go through the same execution path, so the replay is the episode.
    fn log_learning(
        &self,
        vocabulary: &Vocabulary,
        model: &Arc<RobotModel>,
        states: &States,
        learning: &LearningResult,
        ctx: &CellContext<'_>,
    ) -> Result<u64, CellError> {
        let Some(run) = learning.runs.first() else {
            return Ok(0);
        };
        let Some(mut log) = ctx.log(LogKind::Solution)? else {
            return Ok(0);
        };
        let mut steps = 0;
        ctx.phase("logging learning episodes");
        let n = run.evaluations.len();
        let mut picks: Vec<usize> = [0, n / 4, n / 2, 3 * n / 4, n.saturating_sub(1)]
            .into_iter()
            .filter(|&k| k < n)
            .collect();
        picks.dedup();
        let rewards = self.learning.rewards;
        // Sequence ids after the solutions' (those count from 0).
        let mut id = 1_000_000;
        for k in picks {
            let evaluation = &run.evaluations[k];
            for greedy in &evaluation.runs {
                let Some(state) = states.get(&greedy.posture) else {
                    continue;
                };
                let label = format!(
                    "learning seed 0, greedy after {} episodes, from {}: {:?}",
                    evaluation.after_episodes, greedy.posture, greedy.ending
                );
                let last = greedy.actions.len().saturating_sub(1);
                let scalars = |step: usize, index| {
                    let reward = if step < last {
                        rewards.otherwise
                    } else {
                        match greedy.ending {
                            learning::Ending::Running => rewards.running,
                            learning::Ending::Standing => rewards.standing,
                            _ => rewards.failure,
                        }
                    };
                    FrameScalars {
                        primitive: Some(index),
                        episode: Some(evaluation.after_episodes as u64),
                        reward,
                        push: None,
                    }
                };
                let actions = &greedy.actions;
                steps += self.replay_logged(
                    &mut log, id, &label, vocabulary, model, state, actions, scalars,
                )?;
                id += 1;
            }
        }
        Ok(steps)
    }

    /// Executes `actions` from `state` through the one primitive path ([`Recipe::run`], as
    /// `runner replay` does), logging every control tick as sequence `id`; `scalars(step,
    /// action)` gives the plotted numbers of each step. Returns the mj_step calls it made.
    #[allow(clippy::too_many_arguments)]
    fn replay_logged(
        &self,
        log: &mut CellLog,
        id: u64,
        label: &str,
        vocabulary: &Vocabulary,
        model: &Arc<RobotModel>,
        state: &InitialState,
        actions: &[usize],
        scalars: impl Fn(usize, usize) -> FrameScalars,
    ) -> Result<u64, CellError> {
        let primitives = vocabulary.primitives();
        let recipe = Recipe::Primitives {
            hold_s: self.settings.hold_s,
            steps: actions
                .iter()
                .map(|&index| RecipeStep {
                    name: primitives[index].name.clone(),
                    index,
                    motors: primitives[index].motors,
                })
                .collect(),
        };
        let mut robot = Robot::new(model.clone(), self.settings.servo)?;
        robot.restore(&state.state)?;
        let header = SequenceHeader::new(recipe.clone(), self.settings.servo, &state.state);
        log.begin_sequence(id, label, header.to_json())?;
        let mut failure = None;
        let run = recipe.run(&mut robot, |r, moment| {
            let Moment::Primitive { step, first } = moment else {
                return;
            };
            let index = actions[step];
            if first && failure.is_none() {
                let p = &primitives[index];
                let note = format!("primitive {}: {} ({})", step + 1, p.name, p.motors);
                failure = log.note(NoteLevel::Info, &note).err();
            }
            if failure.is_none() {
                failure = log.frame(r, &scalars(step, index)).err();
            }
        });
        if let Some(e) = failure {
            return Err(e.into());
        }
        run.map_err(|e| match e {
            crate::experiment::replay::RecipeError::Simulation(m) => CellError::from(m),
            other => CellError::failed(other),
        })?;
        log.end_sequence();
        Ok(robot.steps())
    }
}

/// Sequence ids of the knockdown stories (solutions count from 0, learning episodes from
/// 1,000,000).
pub const STORY_SEQUENCE_IDS: u64 = 2_000_000;

/// The process's peak resident memory (VmHWM), where /proc has it.
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Wall seconds per phase of one cell, for its timings file.
#[derive(Default)]
struct Walls(Vec<(&'static str, f64)>);

impl Walls {
    /// Runs `f`, adding its wall time to `phase`.
    fn time<T>(&mut self, phase: &'static str, f: impl FnOnce() -> T) -> T {
        let t0 = Instant::now();
        let out = f();
        self.0.push((phase, t0.elapsed().as_secs_f64()));
        out
    }
}

impl CellComputer for PaperCells {
    fn compute(&self, cell: &CellId, ctx: &mut CellContext<'_>) -> Result<CellOutput, CellError> {
        let exp = ctx.experiment();
        let vocabulary = self.vocabulary(&cell.vocabulary)?;
        let model = ctx.model()?;
        let mut walls = Walls::default();
        ctx.phase("initial states (knockdown)");
        let (starts, computed_here) = walls.time("initial_states", || self.starts(&model, exp));
        let starts = starts?;
        let states: &States = &starts.states;
        ctx.check_cancelled()?;
        // The pair's trials count as simulated for the cell that computed them.
        let mut simulated = if computed_here {
            starts.simulated
        } else {
            PhaseSteps::default()
        };
        let phase = |p: &str| ctx.phase(p.to_owned());
        let doc = if cell.ground.is_flat() {
            let half = half_timestep(&model, ctx)?;
            walls.time("search", || {
                cell::search_cell(
                    vocabulary,
                    &model,
                    half.as_ref(),
                    states,
                    &self.simulation(exp, ctx.stop()),
                    phase,
                )
            })
        } else {
            let record = ctx
                .prerequisite()
                .ok_or_else(|| CellError::failed("the flat cell's result is missing"))?;
            let flat: PaperCellResult =
                serde_json::from_value(record.result.clone()).map_err(|e| {
                    CellError::failed(format!("the flat cell's result does not parse: {e}"))
                })?;
            walls.time("slope_replays", || {
                cell::replay_cell(
                    vocabulary,
                    &model,
                    states,
                    &flat.cell,
                    &self.simulation(exp, ctx.stop()),
                    phase,
                )
            })
        };
        let mut doc = match doc {
            Ok((doc, sim)) => {
                simulated.add(&sim);
                doc
            }
            Err(cell::CellError::Simulation(e)) => return Err(e.into()),
            Err(cell::CellError::Model(e)) => return Err(e.into()),
            Err(e) => return Err(CellError::failed(e)),
        };
        doc.steps.add(&starts.as_defined);
        ctx.check_cancelled()?;
        let learning = if exp.learning.applies_to(&cell.ground) {
            let (result, steps) =
                walls.time("learning", || self.learn(vocabulary, &model, &starts, ctx))?;
            doc.steps.learning = steps.training_as_defined;
            doc.steps.evaluation = steps.evaluation_as_defined;
            simulated.learning = steps.training_simulated;
            simulated.evaluation = steps.evaluation_simulated;
            Some(result)
        } else {
            None
        };
        ctx.check_cancelled()?;
        let mut story_steps = 0;
        let logged = walls.time("logging", || {
            story_steps = self.log_stories(&model, states, exp, ctx)?;
            let mut steps = self.log_solutions(vocabulary, &model, states, &doc, ctx)?;
            if let Some(l) = &learning {
                steps += self.log_learning(vocabulary, &model, states, l, ctx)?;
            }
            Ok::<_, CellError>(steps)
        })?;
        // The stories are re-simulated knockdowns for watching only: they are counted apart
        // (timings) so that a cell's step counts do not depend on its log.
        doc.steps.logging = logged;
        simulated.logging = logged;
        let timings = serde_json::json!({
            "cell": cell.key(),
            "simulated": simulated,
            "simulated_logging_knockdowns": story_steps,
            "as_defined": doc.steps,
            "wall_s": walls.0.iter().map(|(p, s)| (p.to_string(), serde_json::json!(s)))
                .collect::<serde_json::Map<_, _>>(),
            "computed_shared_knockdowns": computed_here,
        });
        Ok(CellOutput::ok(PaperCellResult {
            cell: doc,
            learning,
        })?
        .with_timings(timings))
    }

    fn prepare(&self, cell: &CellId, exp: &Experiment, models: &ModelCache) {
        // Errors are kept in the slot and reported by the cells that need it.
        if let Ok(model) = models.get(cell.head, cell.ground) {
            let _ = self.starts(&model, exp);
        }
    }

    fn shared_work(&self, cell: &CellId) -> Option<String> {
        Some(format!("{}/{}", cell.head, cell.ground))
    }

    fn sharing(&self) -> Option<serde_json::Value> {
        let stats = self.transitions.stats();
        Some(serde_json::json!({
            "transitions": stats,
            "budget_bytes": self.transitions.budget(),
            // The process's peak resident memory (VmHWM, Linux), to check the store's bound.
            "peak_rss_bytes": peak_rss_bytes(),
        }))
    }

    fn fingerprint(&self) -> String {
        // Bump when a change to the computation changes results.
        "paper-cells/3".into()
    }

    fn estimate(&self, cell: &CellId, exp: &Experiment) -> CellEstimate {
        let n = self
            .vocabularies
            .get(&cell.vocabulary)
            .map_or(0, |v| v.primitives().len() as u64);
        let dt = exp
            .physics
            .overrides(cell.head)
            .timestep
            .unwrap_or_else(|| self.mjcf_timestep(exp, cell));
        let learning = exp
            .learning
            .applies_to(&cell.ground)
            .then_some(cost::Learning {
                seeds: exp.learning.seeds,
                episodes: exp.learning.episodes,
                eval_every: self.learning.eval_every,
            });
        let phases = cost::phase_steps(&cost::Inputs {
            head: cell.head,
            flat: cell.ground.is_flat(),
            primitives: n,
            dt,
            settings: &self.settings,
            sharing: exp.grid.vocabularies.len(),
            logging: exp.logging != crate::experiment::LogLevel::None,
            learning,
        });
        let steps = phases.total();
        CellEstimate {
            simulations: cost::nodes(cell.head, n, exp.search.depth),
            sim_seconds: steps as f64 * dt,
            phases: phases.phases(),
        }
    }
}

impl PaperCells {
    /// The timestep of the experiment's MJCF (compiled once per head: a folder's
    /// `<option timestep>` may be anything), or MiniDog6M's where it does not compile (the run
    /// then stops at `validate_models` with the reason).
    fn mjcf_timestep(&self, exp: &Experiment, cell: &CellId) -> f64 {
        *self.mjcf_timesteps[cell.head as usize].get_or_init(|| {
            RobotModel::load(
                &exp.mjcf,
                cell.head,
                cell.ground,
                PhysicsOverrides::default(),
            )
            .map_or(cost::MJCF_TIMESTEP_S, |m| m.model.timestep())
        })
    }
}

/// The step model behind [`PaperCells::estimate`], `runner check`, the long-run guard and the
/// single-run commands' guard: mj_step calls a cell simulates, per phase, from its settings.
/// The coefficients were measured on the full grid at the default settings (docs/performance.md,
/// "The step model"); every phase scales with the settings that drive it (timestep, control
/// period, holds, judging, the knockdown's durations and counts), in whole control ticks as
/// [`crate::robot::Robot`] simulates them, so that a setting that makes a run long makes its
/// estimate long. Pure arithmetic: it never simulates and cannot loop on a user's value.
/// Wall time then follows from a step rate measured when the estimate is made.
pub mod cost {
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
}

/// The cell's model at half the timestep, for the sensitivity replays.
fn half_timestep(
    model: &Arc<RobotModel>,
    ctx: &CellContext<'_>,
) -> Result<Option<Arc<RobotModel>>, CellError> {
    let overrides = PhysicsOverrides {
        timestep: Some(model.model.timestep() / 2.0),
        ..ctx.physics()
    };
    Ok(Some(Arc::new(RobotModel::load(
        ctx.mjcf(),
        model.head,
        model.ground,
        overrides,
    )?)))
}
