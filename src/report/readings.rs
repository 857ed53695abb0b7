//! Every defensible reading of the emergent columns side by side (a multiverse of the choices
//! the paper leaves open), each ranked and compared with the paper's Table 2 like the headline.
//!
//! The headline reading of each family is the one docs/indices.md and docs/report.md fixed
//! before any Table 2 was computed; the others are shown beside it and never replace it, so
//! nothing here is chosen by agreement. Everything is computed from the cells alone, without
//! simulating. Definitions and worked examples: docs/indices.md ("Other readings") and
//! docs/report.md ("Other readings").

use std::collections::{BTreeMap, BTreeSet};

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::GridResults;
use super::claims::WITHIN_EPISODES;
use super::stats::{quantile, ranks_by, spearman};
use super::table2::{BOOTSTRAP_SEED, COLUMNS, LearningValue, Table2, head_letter};
use crate::diversity::{
    self, BdiReading, EqualSteps, Grouping, LoneMember, Sequence, SolutionCount, Weights,
};
use crate::primitives::{Level, Vocabulary};
use crate::robot::knockdown::FallReflex;
use crate::robot::{Ground, Head, Posture};
use crate::robustness::Tally;

/// The chance baseline's permutations of each emergent column.
pub const CHANCE_PERMUTATIONS: usize = 100_000;
/// Its generator: the report's seed on its own stream, so it never shares draws with the
/// bootstrap.
pub const CHANCE_STREAM: u64 = 3;

/// The columns Co and Flx: equal to the paper's by construction of the vocabularies.
pub const BY_CONSTRUCTION: [&str; 2] = ["Co", "Flx"];

/// One reading of one column family: its ranks and ρ against the paper, per head.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reading {
    pub id: String,
    /// The reading the report's Table 2 uses.
    pub headline: bool,
    pub definition: String,
    /// Per vocabulary and column, the value ranked (`None`: none; ranked last, or as the
    /// headline ranks a missing robustness value: 0).
    pub values: BTreeMap<String, BTreeMap<String, Option<f64>>>,
    pub ranks: BTreeMap<String, BTreeMap<String, usize>>,
    /// Per column, our ranks against the paper's over the vocabularies both rank.
    pub spearman: BTreeMap<String, Option<f64>>,
    /// The mean of the defined per-column ρ.
    pub mean_spearman: Option<f64>,
}

/// The readings of one column family (BDI, LP or Rob).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Family {
    pub family: String,
    pub columns: Vec<String>,
    pub readings: Vec<Reading>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Count {
    pub equal: usize,
    pub compared: usize,
}

/// Equal emergent ranks when each of our emergent columns is a random reordering of itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chance {
    pub permutations: usize,
    pub seed: u64,
    pub stream: u64,
    /// Mean over the permutations, and the exact expectation it estimates.
    pub mean: f64,
    pub exact_mean: f64,
    pub p95: f64,
    pub max: usize,
    /// Share of permutations with at least as many equal ranks as ours.
    pub share_at_least_ours: f64,
}

/// Equal ranks split into the columns that agree by construction and the emergent ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Agreement {
    pub by_construction: Count,
    pub emergent: Count,
    /// `None` when no emergent column is compared.
    pub chance: Option<Chance>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Readings {
    pub families: Vec<Family>,
    pub agreement: Agreement,
}

/// Lower is better: the first element ranks, the second breaks its ties.
type Key = (f64, f64);

/// A reading's per-(vocabulary, head) values before ranking: (shown value, rank key).
type Scores = BTreeMap<(String, Head), Option<(f64, Key)>>;

/// Builds every family's readings and the agreement split for a built Table 2.
pub fn readings(results: &GridResults, table: &Table2) -> Readings {
    let families = vec![
        family(results, "BDI", bdi_readings(results)),
        family(results, "LP", lp_readings(results, table)),
        family(results, "Rob", rob_readings(results)),
    ];
    Readings {
        families,
        agreement: agreement(table),
    }
}

fn family(results: &GridResults, name: &str, specs: Vec<(&str, String, Scores)>) -> Family {
    let columns: Vec<String> = results
        .heads
        .iter()
        .map(|h| format!("{name}_{}", head_letter(*h)))
        .collect();
    let readings = specs
        .into_iter()
        .enumerate()
        .map(|(i, (id, definition, scores))| ranked(results, name, id, i == 0, definition, &scores))
        .collect();
    Family {
        family: name.to_owned(),
        columns,
        readings,
    }
}

fn ranked(
    results: &GridResults,
    family: &str,
    id: &str,
    headline: bool,
    definition: String,
    scores: &Scores,
) -> Reading {
    let paper = super::table2::paper_ranks();
    let mut values: BTreeMap<String, BTreeMap<String, Option<f64>>> = BTreeMap::new();
    let mut ranks: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    let mut rho = BTreeMap::new();
    for &head in &results.heads {
        let column = format!("{family}_{}", head_letter(head));
        let present: Vec<(String, Option<(f64, Key)>)> = results
            .vocabularies
            .iter()
            .filter_map(|v| scores.get(&(v.clone(), head)).map(|s| (v.clone(), *s)))
            .collect();
        if present.is_empty() {
            continue;
        }
        let keys: Vec<Option<Key>> = present.iter().map(|(_, s)| s.map(|s| s.1)).collect();
        let r = ranks_by(&keys, |a, b| a < b);
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for ((v, s), rank) in present.iter().zip(r) {
            values
                .entry(v.clone())
                .or_default()
                .insert(column.clone(), s.map(|s| s.0));
            ranks
                .entry(v.clone())
                .or_default()
                .insert(column.clone(), rank);
            if let Some(p) = paper.get(v).and_then(|p| p.get(&column)) {
                x.push(rank as f64);
                y.push(*p as f64);
            }
        }
        rho.insert(column, spearman(&x, &y));
    }
    let defined: Vec<f64> = rho.values().flatten().copied().collect();
    let mean_spearman =
        (!defined.is_empty()).then(|| defined.iter().sum::<f64>() / defined.len() as f64);
    Reading {
        id: id.to_owned(),
        headline,
        definition,
        values,
        ranks,
        spearman: rho,
        mean_spearman,
    }
}

/// How one BDI reading turns a cell's solution lists into a number.
#[derive(Debug, Clone, Copy)]
enum BdiRule {
    /// Per position under the reading, summed over the positions (the headline's shape).
    Summed(BdiReading),
    /// Every position's solutions in one list, one BDI.
    Pooled,
    /// The headline's per-position BDI, averaged over the reachable positions.
    MeanOverReachable,
    /// Sequences commanding the same targets step by step counted once, then the headline.
    PhysicallyOnce,
    /// Eqs. 6–7 with N the average number of legal sequences per (vocabulary, reachable
    /// position) of the head's compared vocabularies.
    AdaptiveAverageN,
}

/// The BDI readings, the headline first.
const BDI_RULES: [(&str, &str, BdiRule); 11] = [
    (
        "per_position_sum",
        "per initial position, summed (docs/indices.md, \"Choices\")",
        BdiRule::Summed(BdiReading::HEADLINE),
    ),
    (
        "pooled_over_positions",
        "the solutions of every reachable position in one list (a sequence valid from two \
         positions once), one BDI",
        BdiRule::Pooled,
    ),
    (
        "mean_over_reachable",
        "per initial position, averaged over the reachable positions",
        BdiRule::MeanOverReachable,
    ),
    (
        "single_member_groups",
        "a first or last primitive shared by nobody else still makes a group",
        BdiRule::Summed(BdiReading {
            grouping: Grouping::FirstOrLastWithSingles,
            ..BdiReading::HEADLINE
        }),
    ),
    (
        "n_raw",
        "n of Eq. 4 = the solutions as listed, before step 1",
        BdiRule::Summed(BdiReading {
            n: SolutionCount::Raw,
            ..BdiReading::HEADLINE
        }),
    ),
    (
        "lone_member_all_equal",
        "a subgroup's lone member has n_equal = l",
        BdiRule::Summed(BdiReading {
            lone_member: LoneMember::AllSteps,
            ..BdiReading::HEADLINE
        }),
    ),
    (
        "lone_member_none_equal",
        "a subgroup's lone member has n_equal = 0",
        BdiRule::Summed(BdiReading {
            lone_member: LoneMember::NoStep,
            ..BdiReading::HEADLINE
        }),
    ),
    (
        "n_equal_pairwise",
        "n_equal = the mean over member pairs of the steps the pair agrees on",
        BdiRule::Summed(BdiReading {
            equal_steps: EqualSteps::MeanPairwise,
            ..BdiReading::HEADLINE
        }),
    ),
    (
        "every_prefix_suffix",
        "groups by every shared prefix and every shared suffix, of any length",
        BdiRule::Summed(BdiReading {
            grouping: Grouping::EveryPrefixOrSuffix,
            ..BdiReading::HEADLINE
        }),
    ),
    (
        "physically_identical_once",
        "sequences commanding the same motor targets step by step (Don't-Care resolved from \
         the fall reflex's targets) counted once",
        BdiRule::PhysicallyOnce,
    ),
    (
        "adaptive_weights_average_n",
        "Eqs. 6-7 as printed, N = the mean number of legal sequences per (vocabulary, \
         reachable position) of the head",
        BdiRule::AdaptiveAverageN,
    ),
];

/// A sequence as the motors see it: the levels commanded after each primitive, Don't-Care
/// resolved from the previous step, starting from `start` (a name not in the vocabulary
/// stands for itself).
pub fn commanded_levels(
    sequence: &Sequence,
    vocabulary: Option<&Vocabulary>,
    start: [Level; 6],
) -> Vec<Result<[Level; 6], String>> {
    let mut current = start;
    sequence
        .iter()
        .map(|name| match vocabulary.and_then(|v| v.get(name)) {
            Some(p) => {
                current = p.apply_levels(current);
                Ok(current)
            }
            None => Err(name.clone()),
        })
        .collect()
}

/// The first of each group of physically identical sequences, in search order.
pub fn physically_distinct(
    solutions: &[Sequence],
    vocabulary: Option<&Vocabulary>,
    start: [Level; 6],
) -> Vec<Sequence> {
    let mut seen = BTreeSet::new();
    solutions
        .iter()
        .filter(|s| {
            let signature: Vec<String> = commanded_levels(s, vocabulary, start)
                .into_iter()
                .map(|l| match l {
                    Ok(levels) => levels.iter().map(|l| l.symbol()).collect(),
                    Err(name) => format!("?{name}"),
                })
                .collect();
            seen.insert(signature)
        })
        .cloned()
        .collect()
}

/// The levels the motors hold when a stand-up sequence starts: mid after the `mid` reflex; the
/// gait's held targets (unknown here, the same for every sequence) after `hold_gait`.
fn start_levels(results: &GridResults) -> [Level; 6] {
    let reflex = results.experiment.config["knockdown"]
        .get("reflex")
        .and_then(|r| serde_json::from_value::<FallReflex>(r.clone()).ok())
        .unwrap_or(FallReflex::Mid);
    match reflex {
        FallReflex::Mid => [Level::Mid; 6],
        FallReflex::HoldGait => [Level::DontCare; 6],
    }
}

/// BDI of one cell's lists under one rule; `average_n` only for the adaptive rule.
pub fn cell_bdi_under(
    lists: &BTreeMap<Posture, Vec<Sequence>>,
    rule_id: &str,
    vocabulary: Option<&Vocabulary>,
    start: [Level; 6],
    average_n: f64,
) -> Option<f64> {
    let rule = BDI_RULES.iter().find(|(id, ..)| *id == rule_id)?.2;
    let sum = |reading: &BdiReading, transform: &dyn Fn(&[Sequence]) -> Vec<Sequence>| {
        lists
            .values()
            .map(|l| {
                diversity::bdi_read(&transform(l), reading)
                    .map(|b| b.bdi)
                    .unwrap_or(f64::NAN)
            })
            .sum::<f64>()
    };
    let same = |l: &[Sequence]| l.to_vec();
    Some(match rule {
        BdiRule::Summed(reading) => sum(&reading, &same),
        BdiRule::Pooled => {
            let all: Vec<Sequence> = lists.values().flatten().cloned().collect();
            diversity::bdi_read(&all, &BdiReading::HEADLINE)
                .map(|b| b.bdi)
                .unwrap_or(f64::NAN)
        }
        BdiRule::MeanOverReachable => {
            if lists.is_empty() {
                return None;
            }
            sum(&BdiReading::HEADLINE, &same) / lists.len() as f64
        }
        BdiRule::PhysicallyOnce => sum(&BdiReading::HEADLINE, &|l| {
            physically_distinct(l, vocabulary, start)
        }),
        BdiRule::AdaptiveAverageN => sum(
            &BdiReading {
                weights: Weights::Adaptive {
                    threshold: average_n,
                },
                ..BdiReading::HEADLINE
            },
            &same,
        ),
    })
}

fn bdi_readings(results: &GridResults) -> Vec<(&'static str, String, Scores)> {
    let start = start_levels(results);
    let lists: BTreeMap<(String, Head), BTreeMap<Posture, Vec<Sequence>>> = results
        .vocabularies
        .iter()
        .flat_map(|v| results.heads.iter().map(move |h| (v, *h)))
        .filter_map(|(v, h)| results.flat_solutions(v, h).map(|l| ((v.clone(), h), l)))
        .collect();
    // N per head: legal sequences per (vocabulary, reachable position).
    let average_n: BTreeMap<Head, f64> = results
        .heads
        .iter()
        .map(|&h| {
            let counts: Vec<usize> = lists
                .iter()
                .filter(|((_, head), _)| *head == h)
                .flat_map(|(_, l)| l.values().map(|s| diversity::legal(s).len()))
                .collect();
            let n = counts.iter().sum::<usize>() as f64 / counts.len().max(1) as f64;
            (h, n)
        })
        .collect();
    BDI_RULES
        .iter()
        .map(|(id, definition, _)| {
            let scores = lists
                .iter()
                .map(|((v, h), l)| {
                    let value = if *id == "per_position_sum" {
                        results.flat_cell(v, *h).map(|c| c.cell.bdi)
                    } else {
                        cell_bdi_under(l, id, results.definitions.get(v), start, average_n[h])
                    };
                    ((v.clone(), *h), value.map(|b| (b, (-b, 0.0))))
                })
                .collect();
            let definition = if *id == "adaptive_weights_average_n" {
                let ns: Vec<String> = average_n
                    .iter()
                    .map(|(h, n)| format!("{} {n:.2}", head_letter(*h)))
                    .collect();
                format!("{definition} (N: {})", ns.join(", "))
            } else {
                (*definition).to_owned()
            };
            (*id, definition, scores)
        })
        .collect()
}

/// Episodes to full success per seed, a seed that never got there counting `episodes + 1`.
fn per_seed_episodes(lp: &LearningValue) -> Vec<f64> {
    let never = (lp.episodes + 1) as f64;
    lp.per_seed
        .iter()
        .map(|(e, _)| e.map_or(never, |e| e as f64))
        .collect()
}

/// The median of the per-seed episodes (`episodes + 1` for never).
pub fn median_episodes(lp: &LearningValue) -> Option<f64> {
    let mut x = per_seed_episodes(lp);
    if x.is_empty() {
        return None;
    }
    x.sort_by(f64::total_cmp);
    let m = x.len() / 2;
    Some(if x.len() % 2 == 1 {
        x[m]
    } else {
        (x[m - 1] + x[m]) / 2.0
    })
}

/// The share of seeds whose greedy policy solved every position within `within` episodes.
pub fn share_within(lp: &LearningValue, within: usize) -> Option<f64> {
    (!lp.per_seed.is_empty()).then(|| lp.seeds_within(within) as f64 / lp.per_seed.len() as f64)
}

/// (id, definition, value and rank key of a (vocabulary, head)'s learning).
type LpRule = (
    &'static str,
    &'static str,
    fn(&LearningValue) -> Option<(f64, Key)>,
);

const LP_RULES: [LpRule; 4] = [
    (
        "mean_episodes",
        "mean over seeds of the episodes to full greedy success, never = episodes + 1, ties \
         by the larger training AUC (docs/report.md)",
        |lp| {
            Some((
                lp.mean_episodes_to_full_success,
                (lp.mean_episodes_to_full_success, -lp.auc),
            ))
        },
    ),
    (
        "median_episodes",
        "median over seeds of the episodes to full greedy success, never = episodes + 1, ties \
         by the larger training AUC",
        |lp| median_episodes(lp).map(|m| (m, (m, -lp.auc))),
    ),
    (
        "training_auc",
        "training success AUC (mean over seeds of the share of successful training episodes), \
         larger is better",
        |lp| Some((lp.auc, (-lp.auc, 0.0))),
    ),
    (
        "share_within_100",
        "share of seeds at 100% greedy success within 100 episodes, larger is better",
        |lp| share_within(lp, WITHIN_EPISODES).map(|s| (s, (-s, 0.0))),
    ),
];

fn lp_readings(results: &GridResults, table: &Table2) -> Vec<(&'static str, String, Scores)> {
    LP_RULES
        .iter()
        .map(|(id, definition, rule)| {
            let mut scores = Scores::new();
            for v in &results.vocabularies {
                for &h in &results.heads {
                    if let Some(lp) = table.values.get(v).and_then(|r| r.lp.get(head_letter(h))) {
                        scores.insert((v.clone(), h), rule(lp));
                    }
                }
            }
            (*id, (*definition).to_owned(), scores)
        })
        .collect()
}

/// A slope cell's replays: per position, (flat solutions tried, those that succeeded).
pub type SlopeCell<'a> = BTreeMap<Posture, (u64, &'a [Sequence])>;

/// The robustness readings of one (vocabulary, head), in `ROB_RULES` order, from its flat
/// solution lists and its slope cells; `None` without slope cells.
pub fn rob_values(
    flat: &BTreeMap<Posture, Vec<Sequence>>,
    slopes: &[(Ground, SlopeCell<'_>)],
) -> [Option<f64>; 6] {
    if slopes.is_empty() {
        return [None; 6];
    }
    let legal_flat: BTreeMap<Posture, BTreeSet<Sequence>> = flat
        .iter()
        .map(|(p, l)| (*p, diversity::legal(l).into_iter().collect()))
        .collect();
    let (mut all, mut legal) = (Tally::default(), Tally::default());
    let (mut d22, mut d30) = (Tally::default(), Tally::default());
    let mut per_slope = Vec::new();
    for (ground, cell) in slopes {
        let mut t = Tally::default();
        for (p, (tried, ok)) in cell {
            t.tried += tried;
            t.succeeded += ok.len() as u64;
            if let Some(l) = legal_flat.get(p).filter(|_| *tried > 0) {
                legal.tried += l.len() as u64;
                legal.succeeded += ok.iter().filter(|s| l.contains(*s)).count() as u64;
            }
        }
        all.merge(t);
        if ground.slope_deg < 26.0 {
            &mut d22
        } else {
            &mut d30
        }
        .merge(t);
        per_slope.extend(t.share());
    }
    let mean_over_slopes =
        (!per_slope.is_empty()).then(|| per_slope.iter().sum::<f64>() / per_slope.len() as f64);
    [
        Some(all.share().unwrap_or(0.0)),
        Some(mean_over_slopes.unwrap_or(0.0)),
        Some(legal.share().unwrap_or(0.0)),
        Some(all.succeeded as f64),
        Some(d22.share().unwrap_or(0.0)),
        Some(d30.share().unwrap_or(0.0)),
    ]
}

const ROB_RULES: [(&str, &str); 6] = [
    (
        "pooled_share",
        "succeeded / tried over every (flat solution, slope) pair; none to replay = 0 \
         (docs/report.md)",
    ),
    (
        "mean_over_slopes",
        "the mean over the slopes of each slope's succeeded / tried",
    ),
    (
        "legal_only_share",
        "as the headline, over step-1-legal flat solutions only",
    ),
    (
        "surviving_pairs",
        "the number of (flat solution, slope) pairs that still succeed",
    ),
    (
        "share_22_5",
        "as the headline, on the four 22.5° slopes only",
    ),
    ("share_30", "as the headline, on the four 30° slopes only"),
];

fn rob_readings(results: &GridResults) -> Vec<(&'static str, String, Scores)> {
    let slopes: Vec<Ground> = results
        .grounds
        .iter()
        .filter(|g| !g.is_flat())
        .copied()
        .collect();
    let mut per_pair: BTreeMap<(String, Head), [Option<f64>; 6]> = BTreeMap::new();
    for v in &results.vocabularies {
        for &h in &results.heads {
            let Some(flat) = results.flat_solutions(v, h) else {
                continue;
            };
            let cells: Vec<(Ground, SlopeCell<'_>)> = slopes
                .iter()
                .filter_map(|g| {
                    let c = results.cell(v, h, g)?;
                    c.cell.robustness?;
                    let by_position = c
                        .cell
                        .initial_positions
                        .iter()
                        .map(|(p, r)| (*p, (r.tried, r.solutions.as_slice())))
                        .collect();
                    Some((*g, by_position))
                })
                .collect();
            if cells.is_empty() {
                continue;
            }
            per_pair.insert((v.clone(), h), rob_values(&flat, &cells));
        }
    }
    ROB_RULES
        .iter()
        .enumerate()
        .map(|(i, (id, definition))| {
            let scores = per_pair
                .iter()
                .map(|(k, values)| (k.clone(), values[i].map(|x| (x, (-x, 0.0)))))
                .collect();
            (*id, (*definition).to_owned(), scores)
        })
        .collect()
}

/// Equal ranks by construction (Co, Flx) and emergent, with the chance baseline.
pub fn agreement(table: &Table2) -> Agreement {
    let mut by_construction = Count {
        equal: 0,
        compared: 0,
    };
    let mut emergent = by_construction;
    // Per emergent column: (our ranks, the paper's) over the vocabularies both rank.
    let mut columns: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    for name in COLUMNS {
        let (mut ours, mut paper) = (Vec::new(), Vec::new());
        for (v, row) in &table.ours {
            if let (Some(a), Some(b)) =
                (row.get(name), table.paper.get(v).and_then(|p| p.get(name)))
            {
                ours.push(*a);
                paper.push(*b);
            }
        }
        let equal = ours.iter().zip(&paper).filter(|(a, b)| a == b).count();
        let count = if BY_CONSTRUCTION.contains(&name) {
            &mut by_construction
        } else {
            columns.push((ours.clone(), paper));
            &mut emergent
        };
        count.equal += equal;
        count.compared += ours.len();
    }
    let chance = (emergent.compared > 0).then(|| chance(&columns, emergent.equal));
    Agreement {
        by_construction,
        emergent,
        chance,
    }
}

/// Equal ranks when each column's ranks are shuffled among its vocabularies.
fn chance(columns: &[(Vec<usize>, Vec<usize>)], ours: usize) -> Chance {
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    rng.set_stream(CHANCE_STREAM);
    let mut counts = Vec::with_capacity(CHANCE_PERMUTATIONS);
    let mut shuffled: Vec<Vec<usize>> = columns.iter().map(|(o, _)| o.clone()).collect();
    for _ in 0..CHANCE_PERMUTATIONS {
        let mut equal = 0;
        for (s, (_, paper)) in shuffled.iter_mut().zip(columns) {
            s.shuffle(&mut rng);
            equal += s.iter().zip(paper).filter(|(a, b)| a == b).count();
        }
        counts.push(equal);
    }
    // A uniform permutation puts each of our ranks at each row with probability 1/n.
    let exact_mean = columns
        .iter()
        .map(|(o, p)| {
            let hits = o
                .iter()
                .map(|a| p.iter().filter(|b| *b == a).count())
                .sum::<usize>();
            hits as f64 / o.len().max(1) as f64
        })
        .sum();
    let as_f64: Vec<f64> = counts.iter().map(|&c| c as f64).collect();
    Chance {
        permutations: CHANCE_PERMUTATIONS,
        seed: BOOTSTRAP_SEED,
        stream: CHANCE_STREAM,
        mean: as_f64.iter().sum::<f64>() / as_f64.len() as f64,
        exact_mean,
        p95: quantile(&as_f64, 0.95).unwrap_or(f64::NAN),
        max: counts.iter().copied().max().unwrap_or(0),
        share_at_least_ours: counts.iter().filter(|&&c| c >= ours).count() as f64
            / counts.len() as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diversity::{close, seqs};
    use crate::primitives::NamedPrimitive;

    fn one_position(text: &str) -> BTreeMap<Posture, Vec<Sequence>> {
        BTreeMap::from([(Posture::Left, seqs(text))])
    }

    fn vocabulary() -> Vocabulary {
        let p = |name: &str, motors: &str| NamedPrimitive {
            name: name.into(),
            motors: motors.parse().unwrap(),
        };
        Vocabulary::new(
            "T",
            vec![
                p("up", "++++00"),
                p("up_x", "++++xx"),
                p("down", "----00"),
                p("stand", "000000"),
            ],
        )
        .unwrap()
    }

    /// docs/indices.md, "Other readings", examples 9–13.
    #[test]
    fn bdi_readings_worked_examples() {
        let mid = [Level::Mid; 6];
        let v = vocabulary();
        let cases: [(&str, &str, f64); 11] = [
            ("A B / A C / C A C / A D E", "per_position_sum", 5.0 / 3.0),
            ("A B / A C / C A C / A D E", "n_raw", 2.0),
            (
                "A B / A C / C A C / A D E",
                "single_member_groups",
                7.0 / 3.0,
            ),
            ("A B / A C / C A C / A D E", "lone_member_all_equal", 1.0),
            ("A B / A C / C A C / A D E", "lone_member_none_equal", 2.0),
            ("A B C / A B D / A E D", "per_position_sum", 11.0 / 6.0),
            ("A B C / A B D / A E D", "n_equal_pairwise", 1.5),
            ("A B C / A B D / A E D", "every_prefix_suffix", 16.0 / 9.0),
            (
                "up stand / up_x stand / down stand",
                "per_position_sum",
                1.5,
            ),
            (
                "up stand / up_x stand / down stand",
                "physically_identical_once",
                1.0,
            ),
            (
                "up stand / up_x stand / down stand",
                "mean_over_reachable",
                1.5,
            ),
        ];
        for (text, id, want) in cases {
            let got = cell_bdi_under(&one_position(text), id, Some(&v), mid, 0.0).unwrap();
            assert!(close(got, want), "{id} on {text}: {got} ≠ {want}");
        }
        // Example 12: the cell of example 8.
        let cell = BTreeMap::from([
            (Posture::Head, seqs("A B")),
            (Posture::Left, seqs("A B / C A B / D C A B / C B")),
            (Posture::Right, Vec::new()),
            (Posture::Back, seqs("A B / A C / D C / E F")),
        ]);
        let under = |id| cell_bdi_under(&cell, id, None, mid, 0.0).unwrap();
        assert!(close(under("per_position_sum"), 5.0));
        assert!(close(under("mean_over_reachable"), 1.25));
        assert!(close(under("pooled_over_positions"), 4.0));
        // Example 13: N = 3 from 4 and 2 legal sequences.
        let w = Weights::Adaptive { threshold: 3.0 };
        let (x_nonmbr, x_mbr) = w.at(4);
        let x = cell_bdi_under(
            &one_position("A B / A C / D C / E F"),
            "adaptive_weights_average_n",
            None,
            mid,
            3.0,
        )
        .unwrap();
        assert!(close(x, 4.0 * (x_nonmbr / 2.0 + x_mbr / 4.0)) && (x - 2.814).abs() < 1e-3);
        let y = cell_bdi_under(
            &one_position("A B / C D"),
            "adaptive_weights_average_n",
            None,
            mid,
            3.0,
        )
        .unwrap();
        assert!(
            close(y, 2.0 * (1.0 + (8.0 / std::f64::consts::PI).cos())) && (y - 0.344).abs() < 1e-3
        );
        assert_eq!(
            cell_bdi_under(&cell, "no_such_reading", None, mid, 0.0),
            None
        );
    }

    #[test]
    fn physical_identity_resolves_dont_care_from_the_previous_step() {
        let v = vocabulary();
        let mid = [Level::Mid; 6];
        // After `down`, `up_x` keeps down's last two motors (00): the same as `up`.
        let kept = physically_distinct(&seqs("down up stand / down up_x stand"), Some(&v), mid);
        assert_eq!(kept, seqs("down up stand"));
        // From unknown held targets, `up_x` leaves them unknown: not `up`.
        let held = [Level::DontCare; 6];
        let kept = physically_distinct(&seqs("up stand / up_x stand"), Some(&v), held);
        assert_eq!(kept.len(), 2);
        // A name the vocabulary lacks stands for itself.
        let kept = physically_distinct(&seqs("Q stand / Q stand / R stand"), Some(&v), mid);
        assert_eq!(kept, seqs("Q stand / R stand"));
    }

    fn learning(seeds: &[Option<usize>]) -> LearningValue {
        let never = 151.0;
        let mean = seeds
            .iter()
            .map(|e| e.map_or(never, |e| e as f64))
            .sum::<f64>()
            / seeds.len() as f64;
        LearningValue {
            mean_episodes_to_full_success: mean,
            auc: 0.5,
            seeds_full_success: seeds.iter().flatten().count(),
            seeds: seeds.len(),
            per_seed: seeds.iter().map(|e| (*e, 0.5)).collect(),
            episodes: 150,
        }
    }

    /// docs/report.md, "Other readings": seeds 10, 20, never, 40 of 150 episodes.
    #[test]
    fn learning_readings_worked_example() {
        let lp = learning(&[Some(10), Some(20), None, Some(40)]);
        assert!(close(lp.mean_episodes_to_full_success, 55.25));
        assert_eq!(median_episodes(&lp), Some(30.0));
        assert_eq!(share_within(&lp, WITHIN_EPISODES), Some(0.75));
        assert_eq!(
            median_episodes(&learning(&[Some(7), None, Some(3)])),
            Some(7.0)
        );
        assert_eq!(share_within(&learning(&[]), WITHIN_EPISODES), None);
    }

    /// docs/report.md, "Other readings": Left `A B`, `C A B`; Back `D`; up22 and up30.
    #[test]
    fn robustness_readings_worked_example() {
        let flat = BTreeMap::from([
            (Posture::Left, seqs("A B / C A B")),
            (Posture::Back, seqs("D")),
        ]);
        let both = seqs("A B / C A B");
        let cab = seqs("C A B");
        let none: Vec<Sequence> = Vec::new();
        let up22: Ground = "up22".parse().unwrap();
        let up30: Ground = "up30".parse().unwrap();
        let slopes = vec![
            (
                up22,
                BTreeMap::from([
                    (Posture::Left, (2, both.as_slice())),
                    (Posture::Back, (1, none.as_slice())),
                ]),
            ),
            (
                up30,
                BTreeMap::from([
                    (Posture::Left, (2, cab.as_slice())),
                    (Posture::Back, (0, none.as_slice())),
                ]),
            ),
        ];
        let got = rob_values(&flat, &slopes);
        let want = [0.6, 7.0 / 12.0, 1.0 / 3.0, 3.0, 2.0 / 3.0, 0.5];
        for ((g, w), (id, _)) in got.iter().zip(want).zip(ROB_RULES) {
            assert!(close(g.unwrap(), w), "{id}: {g:?} ≠ {w}");
        }
        assert_eq!(rob_values(&flat, &[]), [None; 6]);
    }

    #[test]
    fn chance_baseline_matches_its_exact_expectation() {
        // Two columns of three: ours 1 2 3 against the paper's 1 2 3 (3 equal), and ours
        // 1 1 3 against 1 2 3 (2 equal). Shuffled, each of our ranks lands on each row with
        // probability 1/3: (1 + 1 + 1)/3 + (1 + 1 + 1)/3 = 2 expected.
        let columns = vec![
            (vec![1, 2, 3], vec![1, 2, 3]),
            (vec![1, 1, 3], vec![1, 2, 3]),
        ];
        let c = chance(&columns, 5);
        assert!(close(c.exact_mean, 2.0));
        assert!((c.mean - 2.0).abs() < 0.02, "{}", c.mean);
        assert_eq!(c.max, 5);
        // All 5: the first column unshuffled (1/6) and the second with 3 at row 3 (1/3).
        assert!(
            (c.share_at_least_ours - 1.0 / 18.0).abs() < 0.005,
            "{}",
            c.share_at_least_ours
        );
        assert_eq!(chance(&columns, 5), c, "seeded");
    }

    /// On the committed grid: the headline readings are exactly Table 2's ranks, BDI's
    /// recomputed from the solution lists equals the cells' stored BDI, and the split adds up.
    #[test]
    fn headline_readings_are_table_2_on_the_committed_grid() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("results/full_grid");
        let results = GridResults::load(&dir).unwrap();
        let table = super::super::table2::table2(&super::super::facts::GridFacts::of(&results));
        let r = readings(&results, &table);
        for f in &r.families {
            let headline: Vec<&Reading> = f.readings.iter().filter(|x| x.headline).collect();
            assert_eq!(headline.len(), 1, "{}", f.family);
            assert_eq!(f.readings[0].id, headline[0].id);
            for (v, row) in &headline[0].ranks {
                for (c, rank) in row {
                    assert_eq!(table.ours[v][c], *rank, "{} {v} {c}", f.family);
                }
            }
            for c in &f.columns {
                assert_eq!(headline[0].spearman[c], table.spearman[c], "{c}");
            }
        }
        let start = start_levels(&results);
        for v in &results.vocabularies {
            for &h in &results.heads {
                let lists = results.flat_solutions(v, h).unwrap();
                let again = cell_bdi_under(&lists, "per_position_sum", None, start, 0.0).unwrap();
                let stored = results.flat_cell(v, h).unwrap().cell.bdi;
                assert!(close(again, stored), "{v} {h}: {again} ≠ {stored}");
                // Ranks equal within a head, so the mean over reachable positions is the
                // headline divided by a constant.
                let mean = cell_bdi_under(&lists, "mean_over_reachable", None, start, 0.0).unwrap();
                assert!(close(mean * lists.len() as f64, stored));
            }
        }
        let a = &r.agreement;
        assert_eq!(
            (
                a.by_construction.equal + a.emergent.equal,
                a.by_construction.compared + a.emergent.compared
            ),
            table.equal_ranks
        );
        assert_eq!(a.by_construction.compared, 12);
        assert_eq!(a.emergent.compared, 54);
    }
}
