//! One vocabulary of the ensemble as the report sees it (docs/ensemble.md §4, "Data and common
//! definitions"): its indices, and per head the flat cell's BDI, learning runs and solutions and
//! the slopes' robustness.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use crate::diversity::Sequence;
use crate::experiment::CellId;
use crate::experiment::results::Status;
use crate::paper::compact::{CompactCell, CompactRun};
use crate::primitives::Vocabulary;
use crate::primitives::grammar;
use crate::primitives::indices::{Ratio, vocabulary_co, vocabulary_flx};
use crate::report::table2::head_letter;
use crate::robot::{Ground, Head, Posture};
use crate::robustness::{Tally, stability};

/// A learner "learns within 100 episodes" when at least half of its seeds reach full greedy
/// success within this many training episodes (docs/ensemble.md §4).
pub const LEARNS_WITHIN: usize = 100;

/// One head's data of a vocabulary.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadData {
    pub head: Head,
    pub bdi: f64,
    /// Training episodes per learning seed.
    pub episodes: usize,
    /// The flat cell's learning runs, by seed index.
    pub runs: Vec<CompactRun>,
    /// The flat solutions replayed on the slopes, over every slope ground; `None` without flat
    /// solutions (nothing to replay).
    pub rob: Option<Tally>,
    /// The flat cell's solutions per reachable initial position.
    pub solutions: BTreeMap<Posture, Vec<Sequence>>,
}

impl HeadData {
    /// The runs of the seeds picked (with repetition), or every run.
    fn picked<'a>(
        &'a self,
        picks: Option<&'a [usize]>,
    ) -> Box<dyn Iterator<Item = &'a CompactRun> + 'a> {
        match picks {
            Some(p) => Box::new(p.iter().map(|&i| &self.runs[i])),
            None => Box::new(self.runs.iter()),
        }
    }

    /// A seed's episodes to full success, `episodes + 1` when it never got there.
    fn episodes_of(&self, run: &CompactRun) -> f64 {
        run.episodes_to_full_success
            .map_or((self.episodes + 1) as f64, |e| e as f64)
    }

    /// Mean episodes to full success over the seeds picked (all with `None`).
    pub fn mean_episodes(&self, picks: Option<&[usize]>) -> f64 {
        let (sum, n) = self
            .picked(picks)
            .fold((0.0, 0usize), |(s, n), r| (s + self.episodes_of(r), n + 1));
        sum / n.max(1) as f64
    }

    /// Median episodes to full success (a never-solving seed counts `episodes + 1`).
    pub fn median_episodes(&self) -> f64 {
        let e: Vec<f64> = self.runs.iter().map(|r| self.episodes_of(r)).collect();
        crate::report::stats::quantile(&e, 0.5).unwrap_or(f64::NAN)
    }

    /// Mean training success rate over the seeds picked.
    pub fn success_rate(&self, picks: Option<&[usize]>) -> f64 {
        let (sum, n) = self
            .picked(picks)
            .fold((0.0, 0usize), |(s, n), r| (s + r.success_rate(), n + 1));
        sum / n.max(1) as f64
    }

    /// Table 2's learning key: (mean episodes, −mean success rate), smaller is better.
    pub fn lp_key(&self, picks: Option<&[usize]>) -> (f64, f64) {
        (self.mean_episodes(picks), -self.success_rate(picks))
    }

    /// At least half of the seeds picked reach full success within [`LEARNS_WITHIN`] episodes.
    pub fn learns100(&self, picks: Option<&[usize]>) -> bool {
        let (hit, n) = self.picked(picks).fold((0usize, 0usize), |(h, n), r| {
            let within = r
                .episodes_to_full_success
                .is_some_and(|e| e <= LEARNS_WITHIN);
            (h + usize::from(within), n + 1)
        });
        n > 0 && 2 * hit >= n
    }

    /// Robustness share; `None` without flat solutions.
    pub fn rob_share(&self) -> Option<f64> {
        self.rob.and_then(|t| t.share())
    }
}

/// One complete vocabulary.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: String,
    /// Drawn from the sampling distribution (E0001, …); V1–V6 are not.
    pub sampled: bool,
    pub size: usize,
    pub co: Ratio,
    pub flx: Ratio,
    /// Flx stratum F0–F4 (docs/ensemble.md §1); `None` above Flx 1/2 (not in the grammar).
    pub stratum: Option<usize>,
    /// Per primitive name: its Flx (a "Flx > 0 primitive" has a Don't-Care).
    pub primitive_flx: BTreeMap<String, Ratio>,
    /// Per head, in the grid's head order.
    pub heads: Vec<HeadData>,
}

impl Unit {
    /// A vocabulary from its cells; `Err(why)` unless every cell of the grid is there and ok.
    pub fn from_cells(
        definition: &Vocabulary,
        heads: &[Head],
        grounds: &[Ground],
        cells: &BTreeMap<String, CompactCell>,
        config_hash: &str,
    ) -> Result<Unit, String> {
        let name = definition.name();
        let mut missing = 0;
        let mut not_ok = Vec::new();
        for &head in heads {
            for ground in grounds {
                let key = CellId::new(name.to_owned(), head, *ground).key();
                match cells.get(&key) {
                    None => missing += 1,
                    Some(c) if c.config_hash != config_hash => {
                        not_ok.push(format!("{key}: foreign"))
                    }
                    Some(c) if c.status != Status::Ok || c.result.is_none() => {
                        not_ok.push(format!("{key}: {}", c.status.name()))
                    }
                    Some(_) => {}
                }
            }
        }
        if missing > 0 || !not_ok.is_empty() {
            let mut why = Vec::new();
            if missing > 0 {
                why.push(format!(
                    "{missing} of {} cells missing",
                    heads.len() * grounds.len()
                ));
            }
            why.extend(not_ok);
            return Err(why.join("; "));
        }
        let result = |head: Head, ground: &Ground| {
            let key = CellId::new(name.to_owned(), head, *ground).key();
            cells[&key].result.as_ref().expect("checked above")
        };
        let mut head_data = Vec::new();
        for &head in heads {
            let flat = result(head, &Ground::FLAT);
            let (episodes, runs) = flat
                .learning
                .as_ref()
                .map_or((0, Vec::new()), |l| (l.episodes, l.runs.clone()));
            let mut rob = Tally::default();
            for ground in grounds.iter().filter(|g| !g.is_flat()) {
                if let Some(t) = result(head, ground).robustness {
                    rob.merge(t);
                }
            }
            head_data.push(HeadData {
                head,
                bdi: flat.bdi,
                episodes,
                runs,
                rob: (rob.tried > 0).then_some(rob),
                solutions: flat
                    .positions
                    .iter()
                    .filter(|(_, p)| p.reachable)
                    .map(|(posture, p)| (*posture, p.solutions.clone()))
                    .collect(),
            });
        }
        let flx = vocabulary_flx(definition);
        Ok(Unit {
            name: name.to_owned(),
            sampled: crate::experiment::results::compact::is_sampled_name(name),
            size: definition.primitives().len(),
            co: vocabulary_co(definition),
            flx,
            stratum: grammar::stratum_of(flx),
            primitive_flx: definition
                .primitives()
                .iter()
                .map(|p| (p.name.clone(), crate::primitives::indices::flx(&p.motors)))
                .collect(),
            heads: head_data,
        })
    }

    pub fn head(&self, head: Head) -> Option<&HeadData> {
        self.heads.iter().find(|h| h.head == head)
    }

    /// Stability classes of the flat solutions over the heads (`robustness::stability`).
    pub fn stability(&self) -> BTreeMap<Sequence, crate::robustness::Stability> {
        let mut solutions = BTreeMap::new();
        for h in &self.heads {
            for (posture, s) in &h.solutions {
                solutions.insert((h.head, *posture), s.clone());
            }
        }
        stability(&solutions)
    }
}

/// Table 2's columns and which way is better.
pub fn better() -> BTreeMap<String, &'static str> {
    let mut b = BTreeMap::new();
    for head in Head::ALL {
        let l = head_letter(head);
        b.insert(format!("LP_{l}"), "lower");
        b.insert(format!("BDI_{l}"), "higher");
        b.insert(format!("Rob_{l}"), "higher");
    }
    b
}

/// A stability class's count and the Flx of the primitives in its sequences.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityClass {
    pub sequences: usize,
    /// Mean Flx of the steps of those sequences (each step a primitive); `None` when empty.
    pub step_flx: Option<f64>,
    /// Share of those steps that are primitives with a Don't-Care.
    pub dont_care_step_share: Option<f64>,
}

/// One head's emergent values beside Table 2's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadRow {
    pub bdi: f64,
    pub lp_mean_episodes: f64,
    pub lp_median_episodes: f64,
    pub lp_success_rate: f64,
    pub seeds: usize,
    pub seeds_full_success: usize,
    pub learns_within_100: bool,
    pub rob_succeeded: Option<u64>,
    pub rob_tried: Option<u64>,
    pub rob: Option<f64>,
}

/// Item 1 of the report: one vocabulary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VocabularyRow {
    pub name: String,
    pub sampled: bool,
    pub size: usize,
    pub co: f64,
    pub co_exact: String,
    pub flx: f64,
    pub flx_exact: String,
    pub stratum: Option<String>,
    /// Table 2's nine emergent columns on the scale Table 2 ranks them (LP: mean episodes to
    /// full success, ties by success rate in `heads`; Rob: `null` without flat solutions).
    pub values: BTreeMap<String, Option<f64>>,
    pub heads: BTreeMap<String, HeadRow>,
    pub position_stable: StabilityClass,
    pub form_stable: StabilityClass,
    pub form_and_position_stable: StabilityClass,
}

impl Unit {
    /// A primitive's Flx by name (0 for a name not in the vocabulary, which a cell of this
    /// vocabulary cannot hold).
    pub fn flx_of(&self, primitive: &str) -> Ratio {
        self.primitive_flx
            .get(primitive)
            .copied()
            .unwrap_or(Ratio::ZERO)
    }

    /// Whether a primitive has a Don't-Care.
    pub fn has_dont_care(&self, primitive: &str) -> bool {
        self.flx_of(primitive) > Ratio::ZERO
    }
}

fn class(unit: &Unit, sequences: &[&Sequence]) -> StabilityClass {
    let steps: Vec<&String> = sequences.iter().flat_map(|s| s.iter()).collect();
    let n = steps.len() as f64;
    StabilityClass {
        sequences: sequences.len(),
        step_flx: (!steps.is_empty())
            .then(|| steps.iter().map(|p| unit.flx_of(p).value()).sum::<f64>() / n),
        dont_care_step_share: (!steps.is_empty())
            .then(|| steps.iter().filter(|p| unit.has_dont_care(p)).count() as f64 / n),
    }
}

impl VocabularyRow {
    pub fn of(unit: &Unit, heads: &[Head]) -> VocabularyRow {
        let mut values = BTreeMap::new();
        let mut head_rows = BTreeMap::new();
        for &head in heads {
            let l = head_letter(head);
            let Some(h) = unit.head(head) else { continue };
            values.insert(format!("LP_{l}"), Some(h.mean_episodes(None)));
            values.insert(format!("BDI_{l}"), Some(h.bdi));
            values.insert(format!("Rob_{l}"), h.rob_share());
            head_rows.insert(
                l.to_owned(),
                HeadRow {
                    bdi: h.bdi,
                    lp_mean_episodes: h.mean_episodes(None),
                    lp_median_episodes: h.median_episodes(),
                    lp_success_rate: h.success_rate(None),
                    seeds: h.runs.len(),
                    seeds_full_success: h
                        .runs
                        .iter()
                        .filter(|r| r.episodes_to_full_success.is_some())
                        .count(),
                    learns_within_100: h.learns100(None),
                    rob_succeeded: h.rob.map(|t| t.succeeded),
                    rob_tried: h.rob.map(|t| t.tried),
                    rob: h.rob_share(),
                },
            );
        }
        let st = unit.stability();
        let pick = |f: fn(&crate::robustness::Stability) -> bool| -> Vec<&Sequence> {
            st.iter().filter(|(_, s)| f(s)).map(|(q, _)| q).collect()
        };
        VocabularyRow {
            name: unit.name.clone(),
            sampled: unit.sampled,
            size: unit.size,
            co: unit.co.value(),
            co_exact: format!("{}/{}", unit.co.num(), unit.co.den()),
            flx: unit.flx.value(),
            flx_exact: format!("{}/{}", unit.flx.num(), unit.flx.den()),
            stratum: unit.stratum.map(|s| format!("F{s}")),
            values,
            heads: head_rows,
            position_stable: class(unit, &pick(|s| s.position_stable)),
            form_stable: class(unit, &pick(|s| s.form_stable)),
            form_and_position_stable: class(unit, &pick(|s| s.form_and_position_stable)),
        }
    }
}

/// Steps of the sequences of one stability class: (Don't-Care primitives among them, all).
pub fn dont_care_steps(unit: &Unit, sequences: &BTreeSet<&Sequence>) -> (usize, usize) {
    let steps = sequences.iter().flat_map(|s| s.iter());
    steps.fold((0, 0), |(dc, n), name| {
        (dc + usize::from(unit.has_dont_care(name)), n + 1)
    })
}
