//! The paper's cells, plugged into the grid: full search, BDI, sensitivity and learning on flat
//! ground; robustness replays on slopes (src/cell.rs). Initial states and the learner's start
//! bank are computed once per (head, ground) and shared by every vocabulary's cell.

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use serde::{Deserialize, Serialize};

pub mod compact;
pub mod cost;
pub mod summaries;

use crate::cell::{self, CellDocument, CellSettings, PhaseSteps};
use crate::experiment::log::CellLog;
use crate::experiment::log::recipe::{
    EpisodeScalars, Recipe, RecipeError, RecipeStep, SequenceHeader, SequenceLogError, log_sequence,
};
use crate::experiment::results::{CellRecord, SummaryFile};
use crate::experiment::schedule::once::HelpingOnce;
use crate::experiment::{
    CellComputer, CellContext, CellError, CellEstimate, CellId, CellOutput, Experiment, LogKind,
    ModelCache,
};
use crate::learning::{self, LearningParams, LearningResult, StartBank, TransitionStore};
use crate::primitives::{Vocabularies, Vocabulary};
use crate::robot::initial::InitialState;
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

/// The paper's cells' fingerprint (`experiment.json`'s `computer`, part of the config hash);
/// bump its version when a change to the computation changes results.
pub const FINGERPRINT: &str = "paper-cells/3";

/// Whether a results folder's `computer` is (any version of) the paper's cells: only those
/// folders have a report and the learning summaries.
pub fn made_by_paper_cells(computer: &str) -> bool {
    computer.starts_with("paper-cells")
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

    fn simulation<'a>(
        &'a self,
        exp: &'a Experiment,
        stop: crate::primitives::Stop<'a>,
    ) -> cell::Simulation<'a> {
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
            log.cover(&model.ground, [c.x, c.y, c.z]);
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
            log_sequence(&mut log, id, &label, &header, &mut robot).map_err(|e| match e {
                SequenceLogError::Log(e) => CellError::from(e),
                SequenceLogError::Recipe(e) => {
                    CellError::failed(format!("logging knockdown trial: {e}"))
                }
            })?;
            steps += robot.steps();
            if robot.snapshot().digest() != state.state.digest() {
                return Err(CellError::failed(format!(
                    "the logged knockdown trial {} of {posture} did not end in the canonical \
                     state (a determinism bug: please report it)",
                    state.trial
                )));
            }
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
                steps += self.replay_logged(
                    &mut log, id, &label, vocabulary, model, state, &actions, None,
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
                let ending_reward = match greedy.ending {
                    learning::Ending::Running => rewards.running,
                    learning::Ending::Standing => rewards.standing,
                    _ => rewards.failure,
                };
                let episode = EpisodeScalars {
                    after_episodes: evaluation.after_episodes as u64,
                    rewards: (0..greedy.actions.len())
                        .map(|step| {
                            if step < last {
                                rewards.otherwise
                            } else {
                                ending_reward
                            }
                        })
                        .collect(),
                };
                let actions = &greedy.actions;
                steps += self.replay_logged(
                    &mut log,
                    id,
                    &label,
                    vocabulary,
                    model,
                    state,
                    actions,
                    Some(episode),
                )?;
                id += 1;
            }
        }
        Ok(steps)
    }

    /// Executes `actions` from `state` through the one primitive path and logs it as sequence
    /// `id` ([`log_sequence`], as `runner replay` re-derives it), with a learning episode's
    /// plotted numbers when it is one. Returns the mj_step calls it made.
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
        episode: Option<EpisodeScalars>,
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
        let header = SequenceHeader {
            episode,
            ..SequenceHeader::new(recipe, self.settings.servo, &state.state)
        };
        log_sequence(log, id, label, &header, &mut robot).map_err(|e| match e {
            SequenceLogError::Log(e) => CellError::from(e),
            SequenceLogError::Recipe(RecipeError::Simulation(m)) => CellError::from(m),
            SequenceLogError::Recipe(other) => CellError::failed(other),
        })?;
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
            Err(cell::AnalysisError::Simulation(e)) => return Err(e.into()),
            Err(cell::AnalysisError::Model(e)) => return Err(e.into()),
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

    fn summaries(&self, cells: &[CellId], records: &[Option<CellRecord>]) -> Vec<SummaryFile> {
        summaries::learning_summaries(cells, records)
    }

    fn fingerprint(&self) -> String {
        FINGERPRINT.into()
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
