//! The paper's compact result: what the ensemble report reads of a cell (Co, Flx, BDI, the
//! positions' solutions, robustness, learning in short), carried in the runner's compact line
//! ([`crate::experiment::results::compact::CompactLine`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::PaperCellResult;
use crate::experiment::results::compact::{COMPACT_FORMAT, CompactLine};
use crate::experiment::results::{CellRecord, Status};
use crate::robot::Posture;
use crate::robustness::Tally;

/// A compact line of a paper cell.
pub type CompactCell = CompactLine<CompactResult>;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactResult {
    pub co: f64,
    pub flx: f64,
    pub bdi: f64,
    pub bdi_per_position: BTreeMap<Posture, f64>,
    pub positions: BTreeMap<Posture, CompactPosition>,
    /// Slope cells: the flat solutions replayed here and how many still succeed.
    pub robustness: Option<Tally>,
    /// Flat cells with learning.
    pub learning: Option<CompactLearning>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactPosition {
    pub reachable: bool,
    pub tried: u64,
    /// Solutions as primitive names, in search order (as in the full record).
    pub solutions: Vec<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactLearning {
    /// Training episodes per seed.
    pub episodes: usize,
    /// One per learning seed, by seed index.
    pub runs: Vec<CompactRun>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactRun {
    pub seed_index: usize,
    /// Training episodes before the first greedy evaluation with 100% success; `None`: never.
    pub episodes_to_full_success: Option<usize>,
    /// Training episodes that succeeded (ε-greedy), of `trained`.
    pub successes: usize,
    pub trained: usize,
}

impl CompactRun {
    /// The training success rate (Table 2's tie-breaker).
    pub fn success_rate(&self) -> f64 {
        self.successes as f64 / self.trained.max(1) as f64
    }
}

/// The compact form of a full record. Errors when an ok record does not hold a paper cell.
pub fn compact_cell(record: &CellRecord) -> Result<CompactCell, String> {
    let result = if record.status == Status::Ok {
        let full: PaperCellResult = serde_json::from_value(record.result.clone())
            .map_err(|e| format!("{}: not a paper cell: {e}", record.cell.key()))?;
        let cell = &full.cell;
        Some(CompactResult {
            co: cell.co,
            flx: cell.flx,
            bdi: cell.bdi,
            bdi_per_position: cell.bdi_per_position.clone(),
            positions: cell
                .initial_positions
                .iter()
                .map(|(p, r)| {
                    let compact = CompactPosition {
                        reachable: r.reachable,
                        tried: r.tried,
                        solutions: r.solutions.clone(),
                    };
                    (*p, compact)
                })
                .collect(),
            robustness: cell.robustness,
            learning: full.learning.as_ref().map(|l| CompactLearning {
                episodes: l.episodes,
                runs: l
                    .runs
                    .iter()
                    .map(|r| CompactRun {
                        seed_index: r.seed_index,
                        episodes_to_full_success: r.episodes_to_full_success,
                        successes: r.success.iter().filter(|s| **s).count(),
                        trained: r.success.len(),
                    })
                    .collect(),
            }),
        })
    } else {
        None
    };
    Ok(CompactCell {
        format: COMPACT_FORMAT.to_owned(),
        cell: record.cell.clone(),
        config_hash: record.config_hash.clone(),
        seed: record.seed,
        status: record.status,
        reason: record.reason.clone(),
        result,
    })
}
