//! What Table 2 and the Section 5 claims read of a grid, whichever form its cells come in: the
//! full records of `cells/` ([`GridResults`]) or sealed compact lines (a committed ensemble or
//! multiverse variant). One view, so that the grid report and the physics multiverse judge the
//! claims by the same code.

use std::collections::{BTreeMap, BTreeSet};

use super::GridResults;
use super::table2::LearningValue;
use crate::diversity::Sequence;
use crate::experiment::CellId;
use crate::experiment::results::{RecordedAxes, Status};
use crate::paper::compact::{CompactCell, CompactLearning};
use crate::primitives::Vocabularies;
use crate::robot::{Ground, Head, Posture};
use crate::robustness::Tally;

/// One ok cell as Table 2 and the claims read it.
#[derive(Debug, Clone, PartialEq)]
pub struct CellFacts {
    pub vocabulary: String,
    pub co: f64,
    pub flx: f64,
    pub bdi: f64,
    /// Per initial position: whether the head reaches it here, and its solutions in search
    /// order.
    pub positions: BTreeMap<Posture, (bool, Vec<Sequence>)>,
    /// Slope cells: the flat solutions replayed here.
    pub robustness: Option<Tally>,
    /// Flat cells with learning.
    pub learning: Option<LearningValue>,
}

/// A grid's axes, its vocabularies' definitions and its ok cells.
#[derive(Debug, Clone)]
pub struct GridFacts {
    pub vocabularies: Vec<String>,
    pub heads: Vec<Head>,
    pub grounds: Vec<Ground>,
    pub definitions: Vocabularies,
    cells: BTreeMap<String, CellFacts>,
}

impl GridFacts {
    /// The facts of a grid's full records.
    pub fn of(results: &GridResults) -> GridFacts {
        let mut cells = BTreeMap::new();
        for v in &results.vocabularies {
            for &head in &results.heads {
                for ground in &results.grounds {
                    let Some(c) = results.cell(v, head, ground) else {
                        continue;
                    };
                    let cell = &c.cell;
                    let facts = CellFacts {
                        vocabulary: v.clone(),
                        co: cell.co,
                        flx: cell.flx,
                        bdi: cell.bdi,
                        positions: cell
                            .initial_positions
                            .iter()
                            .map(|(p, r)| (*p, (r.reachable, r.solutions.clone())))
                            .collect(),
                        robustness: cell.robustness,
                        learning: c.learning.as_ref().map(LearningValue::of_result),
                    };
                    let key = CellId::new(v.clone(), head, *ground).key();
                    cells.insert(key, facts);
                }
            }
        }
        GridFacts {
            vocabularies: results.vocabularies.clone(),
            heads: results.heads.clone(),
            grounds: results.grounds.clone(),
            definitions: results.definitions.clone(),
            cells,
        }
    }

    /// The facts of compact lines (those of the grid's cells that are ok and of `hash`).
    pub fn from_compact<'a>(
        axes: &RecordedAxes,
        definitions: &Vocabularies,
        hash: &str,
        lines: impl IntoIterator<Item = &'a CompactCell>,
    ) -> GridFacts {
        let mut cells = BTreeMap::new();
        for line in lines {
            let Some(r) = line.result.as_ref().filter(|_| {
                line.status == Status::Ok
                    && line.config_hash == hash
                    && axes.vocabularies.contains(&line.cell.vocabulary)
            }) else {
                continue;
            };
            let facts = CellFacts {
                vocabulary: line.cell.vocabulary.clone(),
                co: r.co,
                flx: r.flx,
                bdi: r.bdi,
                positions: r
                    .positions
                    .iter()
                    .map(|(p, c)| (*p, (c.reachable, c.solutions.clone())))
                    .collect(),
                robustness: r.robustness,
                learning: r.learning.as_ref().map(LearningValue::of_compact),
            };
            cells.insert(line.cell.key(), facts);
        }
        GridFacts {
            vocabularies: axes.vocabularies.clone(),
            heads: axes.heads.clone(),
            grounds: axes.grounds.clone(),
            definitions: definitions.clone(),
            cells,
        }
    }

    pub fn cell(&self, vocabulary: &str, head: Head, ground: &Ground) -> Option<&CellFacts> {
        self.cells
            .get(&CellId::new(vocabulary.to_owned(), head, *ground).key())
    }

    pub fn flat_cell(&self, vocabulary: &str, head: Head) -> Option<&CellFacts> {
        self.cell(vocabulary, head, &Ground::FLAT)
    }

    /// Every ok cell of a vocabulary.
    pub fn cells_of<'a>(&'a self, vocabulary: &'a str) -> impl Iterator<Item = &'a CellFacts> {
        self.cells
            .values()
            .filter(move |c| c.vocabulary == vocabulary)
    }

    /// The flat cell's solution lists, per reachable initial position.
    pub fn flat_solutions(
        &self,
        vocabulary: &str,
        head: Head,
    ) -> Option<BTreeMap<Posture, Vec<Sequence>>> {
        let cell = self.flat_cell(vocabulary, head)?;
        Some(
            cell.positions
                .iter()
                .filter(|(_, (reachable, _))| *reachable)
                .map(|(p, (_, solutions))| (*p, solutions.clone()))
                .collect(),
        )
    }

    /// The positions a head reaches on flat ground (the same for every vocabulary: the first
    /// vocabulary with a flat cell tells).
    pub fn reachable(&self, head: Head) -> Option<BTreeSet<Posture>> {
        self.vocabularies.iter().find_map(|v| {
            self.flat_cell(v, head).map(|c| {
                c.positions
                    .iter()
                    .filter(|(_, (reachable, _))| *reachable)
                    .map(|(p, _)| *p)
                    .collect()
            })
        })
    }
}

impl LearningValue {
    /// From a full record's learning result.
    pub fn of_result(l: &crate::learning::LearningResult) -> LearningValue {
        LearningValue {
            mean_episodes_to_full_success: l.mean_episodes_to_full_success,
            auc: l.auc,
            seeds_full_success: l
                .episodes_to_full_success
                .iter()
                .filter(|e| e.is_some())
                .count(),
            seeds: l.seeds,
            per_seed: l
                .runs
                .iter()
                .map(|r| {
                    let rate = r.success.iter().filter(|s| **s).count() as f64
                        / r.success.len().max(1) as f64;
                    (r.episodes_to_full_success, rate)
                })
                .collect(),
            episodes: l.episodes,
        }
    }

    /// From a compact line's learning. The mean episodes are computed as the learner computes
    /// them (bit for bit); the AUC, the mean of the success curve, as the mean of the seeds'
    /// training success rates — the same number, summed in another order, so it may differ from
    /// the full record's in the last bits.
    pub fn of_compact(l: &CompactLearning) -> LearningValue {
        let seeds = l.runs.len();
        let never = l.episodes + 1;
        let mean_episodes_to_full_success = l
            .runs
            .iter()
            .map(|r| r.episodes_to_full_success.unwrap_or(never) as f64)
            .sum::<f64>()
            / seeds as f64;
        let per_seed: Vec<(Option<usize>, f64)> = l
            .runs
            .iter()
            .map(|r| (r.episodes_to_full_success, r.success_rate()))
            .collect();
        let auc = if l.episodes == 0 || seeds == 0 {
            0.0
        } else {
            per_seed.iter().map(|(_, rate)| rate).sum::<f64>() / seeds as f64
        };
        LearningValue {
            mean_episodes_to_full_success,
            auc,
            seeds_full_success: l
                .runs
                .iter()
                .filter(|r| r.episodes_to_full_success.is_some())
                .count(),
            seeds,
            per_seed,
            episodes: l.episodes,
        }
    }
}
