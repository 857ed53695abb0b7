//! `runner bench ensemble`: what simulation shared across vocabularies saves. The first K
//! vocabularies of the ensemble's file learn and search one after another on one (head, flat)
//! through one [`TransitionStore`] (the shared run), and each again alone with a store of its
//! own and its own knockdowns (the lone runs), in one process: every vocabulary's mj_step calls
//! and wall in the shared run are its marginal cost given the ones before it.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::cell::{self, PhaseSteps, Simulation};
use crate::experiment::{CellId, Experiment, cell_seed};
use crate::learning::{self, LearningParams, TransitionStore};
use crate::paper::PaperCells;
use crate::primitives::{StoreStats, Vocabulary};
use crate::robot::{Ground, Head};

/// One vocabulary's cost, shared and alone.
#[derive(Debug, Clone, Serialize)]
pub struct VocabularyCost {
    pub vocabulary: String,
    /// mj_step calls simulated for it inside the shared run (knockdowns already done).
    pub shared_steps: u64,
    /// mj_step calls of its lone run: its own knockdowns, search, sensitivity and learning.
    pub lone_steps: u64,
    pub shared_wall_s: f64,
    pub lone_wall_s: f64,
    /// Its flat cell's result and learning are bitwise the same in both runs.
    pub identical: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct EnsembleBench {
    pub experiment: String,
    pub head: Head,
    pub ground: String,
    pub count: usize,
    pub learning_seeds: usize,
    pub learning_episodes: usize,
    pub jobs: usize,
    /// The (head, flat) knockdowns, simulated once in the shared run and in every lone run.
    pub knockdown_steps: u64,
    pub knockdown_wall_s: f64,
    pub vocabularies: Vec<VocabularyCost>,
    /// Shared run (knockdowns once) ÷ the sum of the lone runs: mj_step calls and wall.
    pub step_ratio: f64,
    pub wall_ratio: f64,
    /// The K-th vocabulary's shared cost ÷ its lone run, and the same averaged over the last
    /// tenth of the vocabularies (at least one): mj_step calls and wall.
    pub marginal_step_ratio: f64,
    pub marginal_wall_ratio: f64,
    pub marginal_step_ratio_last_tenth: f64,
    pub marginal_wall_ratio_last_tenth: f64,
    /// The target of [Ensemble I]: marginal ≤ 0.5 at K = 50 (on mj_step calls).
    pub target: f64,
    pub met: bool,
    /// Every vocabulary identical shared and alone.
    pub identical: bool,
    pub store: StoreStats,
    pub peak_rss_bytes: Option<u64>,
}

/// Runs the benchmark on the first `count` vocabularies named E… in `experiment`'s vocabularies
/// file, with its settings, learning `seeds` × `episodes` when given.
pub fn ensemble(
    experiment: &Path,
    count: usize,
    head: Head,
    seeds: Option<usize>,
    episodes: Option<usize>,
) -> Result<EnsembleBench, Box<dyn std::error::Error>> {
    let exp = Experiment::load(experiment)?;
    let cells = PaperCells::new(&exp)?;
    let names: Vec<String> = exp
        .grid
        .vocabularies
        .iter()
        .filter(|n| n.starts_with('E'))
        .take(count)
        .cloned()
        .collect();
    if names.len() < count || count == 0 {
        return Err(format!(
            "{} has {} sampled vocabularies (E…); asked for {count}",
            experiment.display(),
            names.len()
        )
        .into());
    }
    let vocabularies: Vec<&Vocabulary> = names
        .iter()
        .map(|n| cells.vocabulary_named(n).expect("listed"))
        .collect();
    let mut params = cells.learning_params().clone();
    if let Some(s) = seeds {
        params.seeds = s;
    }
    if let Some(e) = episodes {
        params.episodes = e;
    }
    let settings = cells.settings().clone();
    let (model, half) = cell::load_models(&exp.mjcf, head, Ground::FLAT, settings.sensitivity)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(exp.jobs)
        .build()?;
    let result: Result<EnsembleBench, SendError> = pool.install(|| {
        let knockdowns = || {
            let t = Instant::now();
            let prepared =
                cell::initial_states_and_bank(&model, &exp.gait, &settings, exp.seed, true)?;
            Ok::<_, crate::mujoco::Error>((prepared, t.elapsed().as_secs_f64()))
        };
        // One vocabulary's flat cell through `store`: (result JSON, mj_step calls, wall).
        let run_cell = |v: &Vocabulary,
                        prepared: &cell::Prepared,
                        store: &TransitionStore|
         -> Result<(String, u64, f64), SendError> {
            let t = Instant::now();
            let sim = Simulation {
                gait: &exp.gait,
                settings: &settings,
                store,
                stop: crate::primitives::Stop::NEVER,
            };
            let (doc, searched) =
                cell::search_cell(v, &model, half.as_ref(), &prepared.states, &sim, |_| {})?;
            let bank = prepared.bank.as_ref().expect("asked for a bank");
            let task = cell::learning_task(
                v,
                &model,
                &exp.gait,
                &settings,
                bank,
                &prepared.states,
                crate::primitives::Stop::NEVER,
            );
            let id = CellId::new(v.name().to_owned(), head, Ground::FLAT);
            let params = LearningParams {
                seed: cell_seed(exp.seed, &id),
                ..params.clone()
            };
            let (learned, steps) = learning::learn_counted(&task, &params, v.name(), Some(store))?;
            let simulated =
                searched.total() + steps.training_simulated + steps.evaluation_simulated;
            let json = serde_json::to_string(&(doc, learned))?;
            Ok((json, simulated, t.elapsed().as_secs_f64()))
        };
        let (prepared, knockdown_wall_s) = knockdowns()?;
        let knockdown_steps = PhaseSteps::knockdowns(prepared.simulated).total();
        let shared = learning::observing_store(&params.state, TransitionStore::DEFAULT_BUDGET);
        let mut costs = Vec::new();
        for v in &vocabularies {
            let (shared_json, shared_steps, shared_wall_s) = run_cell(v, &prepared, &shared)?;
            // Alone: its own knockdowns (the same trials, simulated again) and store.
            let (own, own_knockdown_s) = knockdowns()?;
            let lone = learning::observing_store(&params.state, TransitionStore::DEFAULT_BUDGET);
            let (lone_json, cell_steps, cell_wall_s) = run_cell(v, &own, &lone)?;
            costs.push(VocabularyCost {
                vocabulary: v.name().to_owned(),
                shared_steps,
                lone_steps: PhaseSteps::knockdowns(own.simulated).total() + cell_steps,
                shared_wall_s,
                lone_wall_s: own_knockdown_s + cell_wall_s,
                identical: shared_json == lone_json,
            });
        }
        let sum = |f: &dyn Fn(&VocabularyCost) -> f64| costs.iter().map(f).sum::<f64>();
        let tenth = (count / 10).max(1);
        let last = &costs[count - tenth..];
        let mean_ratio = |f: &dyn Fn(&VocabularyCost) -> f64| {
            last.iter().map(f).sum::<f64>() / last.len() as f64
        };
        let k = costs.last().expect("count > 0");
        let marginal_step_ratio = k.shared_steps as f64 / k.lone_steps as f64;
        Ok(EnsembleBench {
            experiment: exp.name.clone(),
            head,
            ground: Ground::FLAT.name(),
            count,
            learning_seeds: params.seeds,
            learning_episodes: params.episodes,
            jobs: exp.jobs,
            knockdown_steps,
            knockdown_wall_s,
            step_ratio: (knockdown_steps as f64 + sum(&|c| c.shared_steps as f64))
                / sum(&|c| c.lone_steps as f64),
            wall_ratio: (knockdown_wall_s + sum(&|c| c.shared_wall_s)) / sum(&|c| c.lone_wall_s),
            marginal_step_ratio,
            marginal_wall_ratio: k.shared_wall_s / k.lone_wall_s,
            marginal_step_ratio_last_tenth: mean_ratio(&|c| {
                c.shared_steps as f64 / c.lone_steps as f64
            }),
            marginal_wall_ratio_last_tenth: mean_ratio(&|c| c.shared_wall_s / c.lone_wall_s),
            target: 0.5,
            met: marginal_step_ratio <= 0.5,
            identical: costs.iter().all(|c| c.identical),
            vocabularies: costs,
            store: shared.stats(),
            peak_rss_bytes: super::peak_rss_bytes(),
        })
    });
    result.map_err(|e| e as Box<dyn std::error::Error>)
}

/// An error that can leave the pool's threads.
type SendError = Box<dyn std::error::Error + Send + Sync>;
