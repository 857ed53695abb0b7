//! The paper's cells, plugged into the grid: full search, BDI, sensitivity and learning on flat
//! ground; robustness replays on slopes (src/cell.rs). Initial states and the learner's start
//! bank are computed once per (head, ground) and shared by every vocabulary's cell.

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, OnceLock};

use serde::{Deserialize, Serialize};

use super::{
    CellComputer, CellContext, CellError, CellEstimate, CellId, CellOutput, Experiment, LogKind,
};
use crate::cell::{self, CellDocument, CellSettings};
use crate::experiment::log::{CellLog, FrameScalars};
use crate::learning::{self, LearningParams, LearningResult, StartBank, TransitionCache};
use crate::primitives::{Vocabularies, Vocabulary, execute_observed};
use crate::robot::initial::InitialState;
use crate::robot::model::{PhysicsOverrides, RobotModel};
use crate::robot::{Head, Posture, Robot};

type States = BTreeMap<Posture, InitialState>;

/// What every cell of a (head, ground) starts from: the canonical initial states and, where
/// learning applies, the learner's start bank, both from one run of knockdown trials.
struct Starts {
    states: States,
    bank: Option<StartBank>,
    /// The learners' decision steps from these starts, shared by every vocabulary (exact:
    /// keyed by the commanded targets; docs/learning.md).
    transitions: TransitionCache,
}

/// A value computed once per (head, ground name), shared by every worker; errors are kept (a
/// divergence stays a divergence for every cell that needs the value).
type PerModel<T> = Mutex<HashMap<(Head, String), Arc<OnceLock<Result<Arc<T>, CellError>>>>>;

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
            criteria: exp.criteria,
            servo: exp.servo,
            knockdown: exp.knockdown,
            ..CellSettings::default()
        };
        let l = &exp.learning;
        let mut learning = LearningParams {
            seeds: l.seeds as usize,
            episodes: l.episodes as usize,
            // Seeds run inside one worker: the grid's pool already fills the cores.
            parallel: false,
            ..LearningParams::default()
        };
        learning.qlambda.epsilon = l.epsilon;
        learning.qlambda.alpha = l.alpha;
        learning.qlambda.gamma = l.gamma;
        learning.qlambda.lambda = l.lambda;
        Ok(PaperCells {
            vocabularies,
            settings,
            learning,
            starts: Mutex::default(),
        })
    }

    fn vocabulary(&self, name: &str) -> Result<&Vocabulary, CellError> {
        self.vocabularies
            .get(name)
            .ok_or_else(|| CellError::failed(format!("unknown vocabulary '{name}'")))
    }

    /// Computes a shared per-(head, ground) value once; other workers asking wait for it.
    fn shared<T>(
        map: &PerModel<T>,
        key: (Head, String),
        make: impl FnOnce() -> Result<T, CellError>,
    ) -> Result<Arc<T>, CellError> {
        let slot = map
            .lock()
            .expect("cache lock")
            .entry(key)
            .or_default()
            .clone();
        slot.get_or_init(|| make().map(Arc::new)).clone()
    }

    fn starts(&self, model: &Arc<RobotModel>, exp: &Experiment) -> Result<Arc<Starts>, CellError> {
        let key = (model.head, model.ground.name());
        let bank = exp.learning.applies_to(&model.ground);
        Self::shared(&self.starts, key, || {
            let (states, bank) =
                cell::initial_states_and_bank(model, &exp.gait, &self.settings, exp.seed, bank)
                    .map_err(|e| shared_error("knockdown", e))?;
            Ok(Starts {
                states,
                bank,
                transitions: TransitionCache::default(),
            })
        })
    }

    fn learn(
        &self,
        vocabulary: &Vocabulary,
        model: &Arc<RobotModel>,
        starts: &Starts,
        ctx: &CellContext<'_>,
    ) -> Result<LearningResult, CellError> {
        let exp = ctx.experiment();
        let bank = starts
            .bank
            .as_ref()
            .ok_or_else(|| CellError::failed("no start bank for a ground learning applies to"))?;
        let states = &starts.states;
        let task = cell::learning_task(vocabulary, model, &exp.gait, &self.settings, bank, states);
        ctx.phase(format!(
            "learning: {} seeds × {} episodes",
            self.learning.seeds, self.learning.episodes
        ));
        let params = LearningParams {
            seed: ctx.seed(),
            ..self.learning.clone()
        };
        learning::learn_with(&task, &params, vocabulary.name(), Some(&starts.transitions)).map_err(
            |e| match e {
                learning::LearningError::Mujoco(m) => CellError::from(m),
                other => CellError::failed(other),
            },
        )
    }

    /// Replays every solution of the cell into its MCAP log (the same execution path).
    fn log_solutions(
        &self,
        vocabulary: &Vocabulary,
        model: &Arc<RobotModel>,
        states: &States,
        doc: &CellDocument,
        ctx: &CellContext<'_>,
    ) -> Result<(), CellError> {
        let Some(mut log) = ctx.log(LogKind::Solution)? else {
            return Ok(());
        };
        ctx.phase("logging solutions");
        let mut id = 0;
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
                    episode: None,
                    reward: 0.0,
                };
                self.replay_logged(
                    &mut log, id, &label, vocabulary, model, state, &actions, scalars,
                )?;
                id += 1;
            }
        }
        Ok(())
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
    ) -> Result<(), CellError> {
        let Some(run) = learning.runs.first() else {
            return Ok(());
        };
        let Some(mut log) = ctx.log(LogKind::Solution)? else {
            return Ok(());
        };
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
                    }
                };
                let actions = &greedy.actions;
                self.replay_logged(
                    &mut log, id, &label, vocabulary, model, state, actions, scalars,
                )?;
                id += 1;
            }
        }
        Ok(())
    }

    /// Executes `actions` from `state` through the one primitive path, logging every control
    /// tick as sequence `id`; `scalars(step, action)` gives the plotted numbers of each step.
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
    ) -> Result<(), CellError> {
        let mut robot = Robot::new(model.clone(), self.settings.servo)?;
        robot.restore(&state.state)?;
        log.begin_sequence(id, label)?;
        let mut failure = None;
        for (step, &index) in actions.iter().enumerate() {
            let frame = scalars(step, index);
            execute_observed(
                &mut robot,
                &vocabulary.primitives()[index].motors,
                self.settings.hold_s,
                |r| {
                    if failure.is_none() {
                        failure = log.frame(r, &frame).err();
                    }
                },
            )?;
        }
        if let Some(e) = failure {
            return Err(e.into());
        }
        log.end_sequence();
        Ok(())
    }
}

impl CellComputer for PaperCells {
    fn compute(&self, cell: &CellId, ctx: &mut CellContext<'_>) -> Result<CellOutput, CellError> {
        let exp = ctx.experiment();
        let vocabulary = self.vocabulary(&cell.vocabulary)?;
        let model = ctx.model()?;
        ctx.phase("initial states (knockdown)");
        let starts = self.starts(&model, exp)?;
        let states: &States = &starts.states;
        ctx.check_cancelled()?;
        let phase = |p: &str| ctx.phase(p.to_owned());
        let doc = if cell.ground.is_flat() {
            let half = half_timestep(&model, ctx)?;
            cell::search_cell(
                vocabulary,
                &model,
                half.as_ref(),
                states,
                &exp.gait,
                &self.settings,
                phase,
            )
        } else {
            let record = ctx
                .prerequisite()
                .ok_or_else(|| CellError::failed("the flat cell's result is missing"))?;
            let flat: PaperCellResult =
                serde_json::from_value(record.result.clone()).map_err(|e| {
                    CellError::failed(format!("the flat cell's result does not parse: {e}"))
                })?;
            cell::replay_cell(
                vocabulary,
                &model,
                states,
                &flat.cell,
                &exp.gait,
                &self.settings,
                phase,
            )
        };
        let doc = match doc {
            Ok(doc) => doc,
            Err(cell::CellError::Simulation(e)) => return Err(e.into()),
            Err(cell::CellError::Model(e)) => return Err(e.into()),
            Err(e) => return Err(CellError::failed(e)),
        };
        ctx.check_cancelled()?;
        let learning = if exp.learning.applies_to(&cell.ground) {
            Some(self.learn(vocabulary, &model, &starts, ctx)?)
        } else {
            None
        };
        ctx.check_cancelled()?;
        self.log_solutions(vocabulary, &model, states, &doc, ctx)?;
        if let Some(l) = &learning {
            self.log_learning(vocabulary, &model, states, l, ctx)?;
        }
        CellOutput::ok(PaperCellResult {
            cell: doc,
            learning,
        })
    }

    fn shared_work(&self, cell: &CellId) -> Option<String> {
        Some(format!("{}/{}", cell.head, cell.ground))
    }

    fn fingerprint(&self) -> String {
        // Bump when a change to the computation changes results.
        "paper-cells/2".into()
    }

    fn estimate(&self, cell: &CellId, exp: &Experiment) -> CellEstimate {
        let n = self
            .vocabularies
            .get(&cell.vocabulary)
            .map_or(0, |v| v.primitives().len() as u64);
        let judge_s = exp.criteria.settle_s + exp.criteria.run_s;
        if cell.ground.is_flat() {
            // Four positions at most; roughly one node in ten is judged beyond quick rejection.
            let nodes: u64 = (1..=exp.search.depth as u32)
                .map(|d| n.saturating_pow(d))
                .sum::<u64>()
                * 4;
            let mut sim_seconds = nodes as f64 * (exp.search.hold_s + 0.1 * judge_s);
            let mut simulations = nodes;
            if exp.learning.applies_to(&cell.ground) {
                let episodes = exp.learning.seeds * exp.learning.episodes;
                simulations += episodes;
                sim_seconds += episodes as f64 * 4.0 * exp.search.hold_s;
            }
            CellEstimate {
                simulations,
                sim_seconds,
            }
        } else {
            // Replays of the flat solutions: a few dozen sequences.
            let replays = 4 * n;
            CellEstimate {
                simulations: replays,
                sim_seconds: replays as f64 * (2.0 * exp.search.hold_s + judge_s),
            }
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
