//! The plan: which cells an experiment has (vocabulary × head × ground in file order), each
//! cell's seed, prerequisite, cost estimate and critical-path priority; [`shard`] divides it
//! among machines. A plan depends on the experiment and the cell computer's answers alone.

pub mod shard;

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::config::{Experiment, GridAxes};
use crate::robot::{Ground, Head};

/// One cell of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellId {
    pub vocabulary: String,
    pub head: Head,
    pub ground: Ground,
}

impl CellId {
    pub fn new(vocabulary: impl Into<String>, head: Head, ground: Ground) -> CellId {
        CellId {
            vocabulary: vocabulary.into(),
            head,
            ground,
        }
    }

    /// `<vocabulary>_<head>_<ground>`: file names and display. Unique because head and ground
    /// names contain no `_`.
    pub fn key(&self) -> String {
        format!("{}_{}_{}", self.vocabulary, self.head, self.ground)
    }

    /// The flat-ground cell of the same (vocabulary, head).
    pub fn flat(&self) -> CellId {
        CellId::new(self.vocabulary.clone(), self.head, Ground::FLAT)
    }
}

impl fmt::Display for CellId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.key())
    }
}

/// The cell's seed: a function of the experiment seed and the cell's identity only.
pub fn cell_seed(experiment_seed: u64, cell: &CellId) -> u64 {
    let mut h = Sha256::new();
    h.update(b"minidog cell seed v1\0");
    h.update(experiment_seed.to_le_bytes());
    for part in [
        cell.vocabulary.as_str(),
        cell.head.name(),
        &cell.ground.name(),
    ] {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part.as_bytes());
    }
    let d = h.finalize();
    u64::from_le_bytes(d[..8].try_into().expect("8 bytes"))
}

/// A sub-seed of a cell seed for an independent stream (e.g. learning run `i`).
pub fn sub_seed(seed: u64, stream: u64) -> u64 {
    crate::robot::knockdown::trial_seed(seed, stream)
}

/// What a cell is expected to cost, for scheduling (costliest first) and `runner check`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CellEstimate {
    /// Separate simulations (sequences, episodes) the cell runs; 0 if unknown.
    pub simulations: u64,
    /// Simulated time the cell covers, s; 0 if unknown (then every cell counts the same).
    pub sim_seconds: f64,
    /// mj_step calls the cell is expected to simulate, per phase (name, steps), shared work
    /// spread over the cells that share it; all 0 if the computer has no step model.
    pub phases: [(&'static str, u64); 8],
}

impl CellEstimate {
    /// Expected mj_step calls in all.
    pub fn steps(&self) -> u64 {
        self.phases.iter().map(|(_, n)| n).sum()
    }
}

/// A cell with what the scheduler needs to know about it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedCell {
    pub id: CellId,
    pub seed: u64,
    /// Index (in [`Plan::cells`]) of the cell this one needs.
    pub prerequisite: Option<usize>,
    pub estimate: CellEstimate,
    /// Own cost plus the costliest chain of cells waiting on this one.
    pub priority: f64,
    /// The computer's [`CellComputer::shared_work`] key: cells with the same key share work
    /// (the paper's: a (head, ground)'s knockdown trials), which the two-stage partition keeps
    /// on as few shards as possible ([`shard::deal`]).
    pub shared_work: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// In grid order: vocabularies, then heads, then grounds, each in file order.
    pub cells: Vec<PlannedCell>,
}

impl Plan {
    pub fn ids(&self) -> Vec<CellId> {
        self.cells.iter().map(|c| c.id.clone()).collect()
    }
    pub fn simulations(&self) -> u64 {
        self.cells.iter().map(|c| c.estimate.simulations).sum()
    }
    pub fn sim_seconds(&self) -> f64 {
        self.cells.iter().map(|c| c.estimate.sim_seconds).sum()
    }
}

/// The cells of an experiment, in grid order.
pub fn cells(exp: &Experiment) -> Vec<CellId> {
    grid_cells(&exp.grid)
}

/// The cells of a grid, in grid order: vocabularies, then heads, then grounds.
pub fn grid_cells(g: &GridAxes) -> Vec<CellId> {
    g.vocabularies
        .iter()
        .flat_map(|v| {
            g.heads.iter().flat_map(move |&h| {
                g.grounds
                    .iter()
                    .map(move |&gr| CellId::new(v.clone(), h, gr))
            })
        })
        .collect()
}

/// What a plan asks of the cell computer about each cell (the computer's answers; see
/// `CellComputer` in [`super::computer`]).
pub trait PlanInputs {
    /// The cell whose record this cell needs, if any.
    fn prerequisite(&self, cell: &CellId) -> Option<CellId>;
    fn estimate(&self, cell: &CellId, experiment: &Experiment) -> CellEstimate;
    /// Cells with the same key share work.
    fn shared_work(&self, cell: &CellId) -> Option<String>;
}

/// Why an experiment has no plan: the experiment file and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct PlanError {
    pub file: PathBuf,
    pub message: String,
}

/// Cells with their seeds, prerequisites, estimates and priorities.
pub fn build(exp: &Experiment, computer: &dyn PlanInputs) -> Result<Plan, PlanError> {
    let ids = cells(exp);
    let index: BTreeMap<String, usize> =
        ids.iter().enumerate().map(|(i, c)| (c.key(), i)).collect();
    let mut prerequisite = Vec::with_capacity(ids.len());
    for id in &ids {
        prerequisite.push(match computer.prerequisite(id) {
            None => None,
            Some(p) => Some(*index.get(&p.key()).ok_or_else(|| PlanError {
                file: exp.file.clone(),
                message: format!(
                    "cell {id} needs cell {p} (slope cells replay the flat cell's solutions), \
                     which is not in the grid; add {} to grid.grounds",
                    p.ground
                ),
            })?),
        });
    }
    let estimates: Vec<CellEstimate> = ids.iter().map(|c| computer.estimate(c, exp)).collect();
    let known = estimates.iter().any(|e| e.sim_seconds > 0.0);
    let cost = |i: usize| if known { estimates[i].sim_seconds } else { 1.0 };
    // Priority = own cost + the costliest dependent's priority (chains are short; any cycle is
    // reported rather than looped on).
    let mut dependents = vec![Vec::new(); ids.len()];
    for (i, p) in prerequisite.iter().enumerate() {
        if let Some(p) = p {
            dependents[*p].push(i);
        }
    }
    let mut priority: Vec<Option<f64>> = vec![None; ids.len()];
    fn prio(
        i: usize,
        depth: usize,
        dependents: &[Vec<usize>],
        cost: &dyn Fn(usize) -> f64,
        memo: &mut [Option<f64>],
    ) -> Option<f64> {
        if depth > dependents.len() {
            return None;
        }
        if let Some(p) = memo[i] {
            return Some(p);
        }
        let mut best: f64 = 0.0;
        for &j in &dependents[i] {
            best = best.max(prio(j, depth + 1, dependents, cost, memo)?);
        }
        let p = cost(i) + best;
        memo[i] = Some(p);
        Some(p)
    }
    for (i, id) in ids.iter().enumerate() {
        if prio(i, 0, &dependents, &cost, &mut priority).is_none() {
            return Err(PlanError {
                file: exp.file.clone(),
                message: format!("cell {id} depends on itself through its prerequisites"),
            });
        }
    }
    Ok(Plan {
        cells: ids
            .into_iter()
            .enumerate()
            .map(|(i, id)| PlannedCell {
                seed: cell_seed(exp.seed, &id),
                prerequisite: prerequisite[i],
                estimate: estimates[i],
                priority: priority[i].expect("computed above"),
                shared_work: computer.shared_work(&id),
                id,
            })
            .collect(),
    })
}
