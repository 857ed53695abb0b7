//! The paper's design rules as estimates with bootstrap intervals and pre-registered verdicts,
//! and the regression of the emergent columns on size, Co and Flx (docs/ensemble.md §4).
//!
//! Every statistic is a function of a [`Sample`]: the units as observed, or one bootstrap
//! replicate (units drawn with replacement, and for learning statistics the seeds of each drawn
//! (unit, head) drawn again). All statistics see the same replicates, so their intervals are
//! jointly consistent.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use nalgebra::{DMatrix, DVector};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use serde::Serialize;

use super::units::{HeadData, Unit, dont_care_steps};
use crate::diversity::Sequence;
use crate::primitives::grammar::uniform;
use crate::report::stats::{average_ranks, pearson, quantile, spearman};
use crate::report::table2::{BOOTSTRAP_SEED, head_letter};
use crate::robot::Head;

/// Bootstrap replicates (pre-registered).
pub const REPLICATES: usize = 2000;
/// A statistic undefined in more than this share of replicates is "unstable".
pub const MAX_DROPPED: f64 = 0.05;
/// The BDI threshold of the paper, on our scale.
pub const BDI_THRESHOLD: f64 = 10.0;
/// Rules with verdicts (for the Bonferroni sensitivity check).
pub const RULES: usize = 14;

/// One drawn unit: the unit and, per head (Head::ALL order), the learning seeds drawn
/// (`None`: all, as observed).
#[derive(Debug, Clone)]
pub struct Item<'a> {
    pub unit: &'a Unit,
    pub seeds: Option<[Vec<usize>; 3]>,
}

impl<'a> Item<'a> {
    fn h(&self, head: usize) -> (&'a HeadData, Option<&[usize]>) {
        let data = self
            .unit
            .head(Head::ALL[head])
            .expect("every unit has every head");
        (data, self.seeds.as_ref().map(|s| s[head].as_slice()))
    }

    pub fn bdi(&self, head: usize) -> f64 {
        self.h(head).0.bdi
    }

    pub fn lp_key(&self, head: usize) -> (f64, f64) {
        let (d, p) = self.h(head);
        d.lp_key(p)
    }

    pub fn episodes(&self, head: usize) -> f64 {
        let (d, p) = self.h(head);
        d.mean_episodes(p)
    }

    pub fn learns100(&self, head: usize) -> bool {
        let (d, p) = self.h(head);
        d.learns100(p)
    }

    pub fn rob(&self, head: usize) -> Option<f64> {
        self.h(head).0.rob_share()
    }

    pub fn flx(&self) -> f64 {
        self.unit.flx.value()
    }

    pub fn co(&self) -> f64 {
        self.unit.co.value()
    }
}

/// The units as observed or one replicate.
#[derive(Debug, Clone)]
pub struct Sample<'a> {
    pub items: Vec<Item<'a>>,
}

impl<'a> Sample<'a> {
    pub fn observed(units: &[&'a Unit]) -> Sample<'a> {
        Sample {
            items: units
                .iter()
                .map(|u| Item {
                    unit: u,
                    seeds: None,
                })
                .collect(),
        }
    }

    fn filter(&self, keep: impl Fn(&Item) -> bool) -> Sample<'a> {
        Sample {
            items: self.items.iter().filter(|i| keep(i)).cloned().collect(),
        }
    }
}

/// The replicates: drawn once, in order, from the report's generator (stream 0).
pub struct Bootstrap<'a> {
    pub replicates: Vec<Sample<'a>>,
}

impl<'a> Bootstrap<'a> {
    pub fn new(units: &[&'a Unit], replicates: usize) -> Bootstrap<'a> {
        let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
        rng.set_stream(0);
        let k = units.len() as u64;
        let mut out = Vec::with_capacity(replicates);
        for _ in 0..replicates {
            if k == 0 {
                out.push(Sample { items: Vec::new() });
                continue;
            }
            let drawn: Vec<usize> = (0..k).map(|_| uniform(&mut rng, k) as usize).collect();
            let items = drawn
                .into_iter()
                .map(|i| {
                    let unit = units[i];
                    let seeds = std::array::from_fn(|h| {
                        let n = unit.head(Head::ALL[h]).map_or(0, |d| d.runs.len()) as u64;
                        (0..n).map(|_| uniform(&mut rng, n) as usize).collect()
                    });
                    Item {
                        unit,
                        seeds: Some(seeds),
                    }
                })
                .collect();
            out.push(Sample { items });
        }
        Bootstrap { replicates: out }
    }
}

/// P(a > b) − P(a < b) over all pairs; `None` when a side is empty.
pub fn cliffs_delta(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    // Sorted b: for each x, #{y < x} − #{y > x} by two binary searches.
    let mut sorted = b.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut s: i64 = 0;
    for x in a {
        let below = sorted.partition_point(|y| y < x) as i64;
        let above = (sorted.len() - sorted.partition_point(|y| y <= x)) as i64;
        s += below - above;
    }
    Some(s as f64 / (a.len() * b.len()) as f64)
}

/// Learning goodness: the negated average rank of Table 2's learning key (higher is better).
pub fn lp_goodness(keys: &[(f64, f64)]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_by(|&a, &b| keys[b].partial_cmp(&keys[a]).expect("finite keys"));
    // Worst first: position = number of strictly worse keys for the first of a tie group.
    let mut out = vec![0.0; keys.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && keys[order[end]] == keys[order[start]] {
            end += 1;
        }
        let rank = start as f64 + (end - start - 1) as f64 / 2.0;
        for &i in &order[start..end] {
            out[i] = rank;
        }
        start = end;
    }
    out
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// A statistic: name and function of a sample.
type StatFn<'s> = Box<dyn Fn(&Sample) -> Option<f64> + Sync + 's>;

struct Stats<'s> {
    names: Vec<String>,
    fns: Vec<StatFn<'s>>,
    /// Statistics that are the mean of others in the same replicate (undefined if one is).
    means: Vec<(String, Vec<String>)>,
}

impl<'s> Stats<'s> {
    fn new() -> Stats<'s> {
        Stats {
            names: Vec::new(),
            fns: Vec::new(),
            means: Vec::new(),
        }
    }

    fn add(&mut self, name: impl Into<String>, f: impl Fn(&Sample) -> Option<f64> + Sync + 's) {
        self.names.push(name.into());
        self.fns.push(Box::new(f));
    }

    fn add_mean(&mut self, name: impl Into<String>, parts: Vec<String>) {
        self.means.push((name.into(), parts));
    }
}

/// An estimate with its percentile interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    pub estimate: Option<f64>,
    pub interval: Option<[f64; 2]>,
    /// Replicates in which the statistic was undefined.
    pub dropped: usize,
}

/// Every statistic on the observed sample (index 0) and on each replicate (1..).
struct Evaluated {
    names: Vec<String>,
    values: Vec<Vec<Option<f64>>>,
}

impl Evaluated {
    fn run(stats: &Stats, observed: &Sample, bootstrap: &Bootstrap) -> Evaluated {
        use rayon::prelude::*;
        let samples: Vec<&Sample> = std::iter::once(observed)
            .chain(bootstrap.replicates.iter())
            .collect();
        // Per sample, every statistic; replicates are independent, collected in order.
        let per_sample: Vec<Vec<Option<f64>>> = samples
            .par_iter()
            .map(|s| {
                stats
                    .fns
                    .iter()
                    .map(|f| f(s).filter(|v| v.is_finite()))
                    .collect()
            })
            .collect();
        let mut names = stats.names.clone();
        let mut values: Vec<Vec<Option<f64>>> = (0..names.len())
            .map(|i| per_sample.iter().map(|row| row[i]).collect())
            .collect();
        for (name, parts) in &stats.means {
            let idx: Vec<usize> = parts
                .iter()
                .map(|p| names.iter().position(|n| n == p).expect("part registered"))
                .collect();
            let derived = (0..samples.len())
                .map(|r| {
                    let v: Option<Vec<f64>> = idx.iter().map(|&i| values[i][r]).collect();
                    v.and_then(|v| mean(&v))
                })
                .collect();
            names.push(name.clone());
            values.push(derived);
        }
        Evaluated { names, values }
    }

    /// The defined values of a statistic over the replicates (not the observed sample).
    fn replicates(&self, name: &str) -> Vec<f64> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("statistic {name} registered"));
        self.values[i][1..].iter().flatten().copied().collect()
    }

    fn estimate(&self, name: &str, level: f64) -> Estimate {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("statistic {name} registered"));
        let all = &self.values[i];
        let replicates: Vec<f64> = all[1..].iter().flatten().copied().collect();
        let tail = (1.0 - level) / 2.0;
        let interval = match (
            quantile(&replicates, tail),
            quantile(&replicates, 1.0 - tail),
        ) {
            (Some(lo), Some(hi)) => Some([lo, hi]),
            _ => None,
        };
        Estimate {
            estimate: all[0],
            interval,
            dropped: all.len() - 1 - replicates.len(),
        }
    }
}

/// A rule's verdict, decided as docs/ensemble.md §4 "Verdicts" says.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// "supported", "contradicted" or "inconclusive".
    pub verdict: &'static str,
    /// "reversed" / "negligible" for contradicted; why, for inconclusive.
    pub qualifier: Option<String>,
}

/// Orients and decides. `interval` is [lo, hi] of the estimate.
pub fn decide(
    estimate: Option<f64>,
    interval: Option<[f64; 2]>,
    direction: f64,
    theta0: f64,
    min_effect: f64,
) -> Verdict {
    let inconclusive = |why: &str| Verdict {
        verdict: "inconclusive",
        qualifier: Some(why.to_owned()),
    };
    let (Some(e), Some([lo, hi])) = (estimate, interval) else {
        return inconclusive("no estimate");
    };
    let theta = direction * (e - theta0);
    let (a, b) = (direction * (lo - theta0), direction * (hi - theta0));
    let (lo, hi) = (a.min(b), a.max(b));
    let supported = lo > 0.0 && theta >= min_effect;
    let contradicted = hi < min_effect;
    match (supported, contradicted) {
        (true, false) => Verdict {
            verdict: "supported",
            qualifier: None,
        },
        (false, true) => Verdict {
            verdict: "contradicted",
            qualifier: Some(if hi < 0.0 { "reversed" } else { "negligible" }.to_owned()),
        },
        (true, true) => inconclusive("estimate outside its own interval"),
        (false, false) => inconclusive("interval spans the minimum effect"),
    }
}

/// One rule's result (ensemble.json `rules`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleResult {
    pub id: &'static str,
    pub claim: &'static str,
    pub statistic: &'static str,
    pub estimate: Option<f64>,
    pub interval: Option<[f64; 2]>,
    pub verdict: &'static str,
    pub qualifier: Option<String>,
    /// The paper's direction (+1 or −1), reference value and minimum effect.
    pub direction: i8,
    pub theta0: f64,
    pub min_effect: f64,
    /// Per head (O, V, R) where the statistic is a mean over heads.
    pub per_head: BTreeMap<String, Estimate>,
    pub dropped: usize,
    /// Preconditions: what was counted, and whether they hold.
    pub precondition: String,
    pub precondition_met: bool,
    /// Under Bonferroni intervals (quantiles 0.025/14 and 1 − 0.025/14).
    pub bonferroni_interval: Option<[f64; 2]>,
    pub bonferroni_verdict: &'static str,
    /// Minimum detectable effect at 80% power (amendment 2026-12-24; reported, no verdict).
    pub mde: Option<f64>,
    pub power: super::power::Power,
}

/// Reported beside the rules, without verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SideResults {
    /// ρ(Co, LP goodness) and ρ(Co, Rob) over all units, per head and pooled.
    pub co_learning_marginal: BTreeMap<String, Estimate>,
    pub co_robustness_marginal: BTreeMap<String, Estimate>,
    /// Over the ensemble: FPS sequences, and those containing a Don't-Care primitive.
    pub fps_sequences: usize,
    pub fps_sequences_with_dont_care: usize,
    /// Share of (v, h) pairs that learn within 100 episodes among BDI > 10.
    pub q_hi: Estimate,
    pub q_lo: Estimate,
    pub pairs_bdi_over_10: usize,
    pub pairs_bdi_at_most_10: usize,
    /// Per head: the BDI threshold separating learns-within-100 pairs best (largest Youden's
    /// J), J, and the threshold's percentile among the head's BDI values.
    pub youden: BTreeMap<String, Youden>,
    /// `round_within_original` with the vertical head in place of the original.
    pub round_within_vertical: Estimate,
    /// Reachable flat initial positions per head (the `positions` rules assume R 2, O 4).
    pub resting_positions: BTreeMap<String, usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Youden {
    pub threshold: Option<f64>,
    pub j: Option<f64>,
    pub percentile: Option<f64>,
}

/// A rule's fixed design (docs/ensemble.md §4 table).
struct Design {
    id: &'static str,
    claim: &'static str,
    statistic: &'static str,
    direction: f64,
    theta0: f64,
    min_effect: f64,
    per_head: bool,
}

const RANK: f64 = 0.2;
const SHARE: f64 = 0.1;
const EPISODES: f64 = 10.0;

const DESIGNS: [Design; RULES] = [
    Design {
        id: "flx_raises_bdi",
        claim: "Flx > 0 results in a higher BDI",
        statistic: "Cliff's delta of BDI, Flx > 0 against Flx = 0, mean over heads",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: true,
    },
    Design {
        id: "flx_bdi_rank",
        claim: "Flx > 0 results in a higher BDI (as a trend)",
        statistic: "Spearman rho(Flx, BDI), mean over heads",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: true,
    },
    Design {
        id: "bdi_predicts_learning",
        claim: "BDI supports learning",
        statistic: "Spearman rho(BDI, LP goodness), mean over heads; two-stage",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: true,
    },
    Design {
        id: "bdi_over_10_learns_within_100",
        claim: "BDI > 10 guarantees success in not more than 100 episodes",
        statistic: "share learning within 100 episodes, BDI > 10 minus BDI <= 10, (v, h) pairs; two-stage",
        direction: 1.0,
        theta0: 0.0,
        min_effect: SHARE,
        per_head: false,
    },
    Design {
        id: "bdi_predicts_learning_scale_free",
        claim: "BDI > 10 guarantees success in not more than 100 episodes (scale-free)",
        statistic: "Cliff's delta of BDI, pairs learning within 100 against the others, mean over heads; two-stage",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: true,
    },
    Design {
        id: "co_helps_learning",
        claim: "coherence helps learning",
        statistic: "Spearman rho(Co, LP goodness) within each (Flx stratum, head), mean of the 15; two-stage",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: true,
    },
    Design {
        id: "co_helps_robustness",
        claim: "coherence helps robustness",
        statistic: "Spearman rho(Co, Rob) within each (Flx stratum, head), mean of the 15",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: true,
    },
    Design {
        id: "positions_flx0",
        claim: "for Flx = 0 the round head (2 positions) learns faster than the original (4)",
        statistic: "mean over F0 of episodes(O) - episodes(R); two-stage",
        direction: 1.0,
        theta0: 0.0,
        min_effect: EPISODES,
        per_head: false,
    },
    Design {
        id: "positions_flx_high",
        claim: "for Flx >> 0 the reverse: the original learns faster than the round head",
        statistic: "mean over F3 and F4 of episodes(O) - episodes(R); two-stage",
        direction: -1.0,
        theta0: 0.0,
        min_effect: EPISODES,
        per_head: false,
    },
    Design {
        id: "flx_positions_interaction",
        claim: "the head effect on learning flips with Flx",
        statistic: "(mean over F0 of episodes(O) - episodes(R)) - (the same over F3 and F4); two-stage",
        direction: 1.0,
        theta0: 0.0,
        min_effect: EPISODES,
        per_head: false,
    },
    Design {
        id: "fps_use_flx0_primitives",
        claim: "form-and-position-stable sequences use only Flx = 0 primitives",
        statistic: "Don't-Care share of one-way-stable steps minus that of FPS steps, mean over vocabularies with Flx > 0 and both",
        direction: 1.0,
        theta0: 0.0,
        min_effect: SHARE,
        per_head: false,
    },
    Design {
        id: "original_more_robust_than_vertical",
        claim: "the original head performs equal or better on slopes than the vertical in most cases",
        statistic: "(#Rob_O > Rob_V - #Rob_O < Rob_V) / pairs",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: false,
    },
    Design {
        id: "round_more_robust_than_vertical",
        claim: "the round head performs equal or better on slopes than the vertical in most cases",
        statistic: "(#Rob_R > Rob_V - #Rob_R < Rob_V) / pairs",
        direction: 1.0,
        theta0: 0.0,
        min_effect: RANK,
        per_head: false,
    },
    Design {
        id: "round_within_original",
        claim: "round-head solutions are for the most part a subset of the original head's",
        statistic: "mean over vocabularies with a round solution of the share of its round solutions that are original solutions at the same position",
        direction: 1.0,
        theta0: 0.5,
        min_effect: SHARE,
        per_head: false,
    },
];

const O: usize = 0;
const V: usize = 1;
const R: usize = 2;

fn flx_bdi_delta(s: &Sample, h: usize) -> Option<f64> {
    let (pos, zero): (Vec<&Item>, Vec<&Item>) = s.items.iter().partition(|i| i.flx() > 0.0);
    cliffs_delta(
        &pos.iter().map(|i| i.bdi(h)).collect::<Vec<_>>(),
        &zero.iter().map(|i| i.bdi(h)).collect::<Vec<_>>(),
    )
}

fn rho_flx_bdi(s: &Sample, h: usize) -> Option<f64> {
    let x: Vec<f64> = s.items.iter().map(Item::flx).collect();
    let y: Vec<f64> = s.items.iter().map(|i| i.bdi(h)).collect();
    spearman(&x, &y)
}

fn goodness(s: &Sample, h: usize) -> Vec<f64> {
    lp_goodness(&s.items.iter().map(|i| i.lp_key(h)).collect::<Vec<_>>())
}

fn rho_bdi_lp(s: &Sample, h: usize) -> Option<f64> {
    let x: Vec<f64> = s.items.iter().map(|i| i.bdi(h)).collect();
    spearman(&x, &goodness(s, h))
}

/// (learning-within-100 pairs, pairs) among BDI > 10 and among BDI ≤ 10, all heads.
fn threshold_counts(s: &Sample) -> ((usize, usize), (usize, usize)) {
    let (mut hi, mut lo) = ((0, 0), (0, 0));
    for i in &s.items {
        for h in 0..3 {
            let side = if i.bdi(h) > BDI_THRESHOLD {
                &mut hi
            } else {
                &mut lo
            };
            side.0 += usize::from(i.learns100(h));
            side.1 += 1;
        }
    }
    (hi, lo)
}

fn share((k, n): (usize, usize)) -> Option<f64> {
    (n > 0).then(|| k as f64 / n as f64)
}

fn threshold_difference(s: &Sample) -> Option<f64> {
    let (hi, lo) = threshold_counts(s);
    Some(share(hi)? - share(lo)?)
}

fn scale_free_delta(s: &Sample, h: usize) -> Option<f64> {
    let (yes, no): (Vec<&Item>, Vec<&Item>) = s.items.iter().partition(|i| i.learns100(h));
    cliffs_delta(
        &yes.iter().map(|i| i.bdi(h)).collect::<Vec<_>>(),
        &no.iter().map(|i| i.bdi(h)).collect::<Vec<_>>(),
    )
}

/// ρ(Co, Y) within each Flx stratum, mean over the five; Y per item (None: left out).
fn within_strata(s: &Sample, h: usize, robustness: bool) -> Option<f64> {
    let mut rhos = Vec::new();
    for stratum in 0..5 {
        let sub = s.filter(|i| i.unit.stratum == Some(stratum));
        let sub = if robustness {
            sub.filter(|i| i.rob(h).is_some())
        } else {
            sub
        };
        let co: Vec<f64> = sub.items.iter().map(Item::co).collect();
        let y: Vec<f64> = if robustness {
            sub.items
                .iter()
                .map(|i| i.rob(h).expect("filtered"))
                .collect()
        } else {
            goodness(&sub, h)
        };
        rhos.push(spearman(&co, &y)?);
    }
    mean(&rhos)
}

fn head_gap(s: &Sample, keep: impl Fn(&Item) -> bool) -> Option<f64> {
    let gaps: Vec<f64> = s
        .items
        .iter()
        .filter(|i| keep(i))
        .map(|i| i.episodes(O) - i.episodes(R))
        .collect();
    mean(&gaps)
}

fn is_f0(i: &Item) -> bool {
    i.unit.stratum == Some(0)
}

fn is_high(i: &Item) -> bool {
    matches!(i.unit.stratum, Some(3 | 4))
}

/// Per unit: (Don't-Care share of one-way-stable steps) − (that of FPS steps), where both
/// classes exist and Flx > 0.
pub fn fps_difference(unit: &Unit) -> Option<f64> {
    if unit.flx.value() <= 0.0 {
        return None;
    }
    let st = unit.stability();
    let fps: BTreeSet<&Sequence> = st
        .iter()
        .filter(|(_, s)| s.form_and_position_stable)
        .map(|(q, _)| q)
        .collect();
    let one_way: BTreeSet<&Sequence> = st
        .iter()
        .filter(|(_, s)| (s.position_stable || s.form_stable) && !s.form_and_position_stable)
        .map(|(q, _)| q)
        .collect();
    if fps.is_empty() || one_way.is_empty() {
        return None;
    }
    let share = |set: &BTreeSet<&Sequence>| {
        let (dc, n) = dont_care_steps(unit, set);
        dc as f64 / n.max(1) as f64
    };
    Some(share(&one_way) - share(&fps))
}

fn sign_statistic(s: &Sample, a: usize, b: usize) -> Option<f64> {
    let (mut plus, mut minus, mut n) = (0i64, 0i64, 0usize);
    for i in &s.items {
        if let (Some(x), Some(y)) = (i.rob(a), i.rob(b)) {
            plus += i64::from(x > y);
            minus += i64::from(x < y);
            n += 1;
        }
    }
    (n > 0).then(|| (plus - minus) as f64 / n as f64)
}

/// Share of the unit's round solutions (position, sequence) that are `other`'s solutions at
/// the same position; `None` without round solutions.
pub fn within_share(unit: &Unit, inner: Head, outer: Head) -> Option<f64> {
    let (a, b) = (unit.head(inner)?, unit.head(outer)?);
    let (mut inside, mut total) = (0usize, 0usize);
    for (posture, seqs) in &a.solutions {
        let outer_set: BTreeSet<&Sequence> = b
            .solutions
            .get(posture)
            .map_or_else(BTreeSet::new, |s| s.iter().collect());
        for q in seqs {
            total += 1;
            inside += usize::from(outer_set.contains(q));
        }
    }
    (total > 0).then(|| inside as f64 / total as f64)
}

/// Per unit, what the solution-set rules need, computed once (not per replicate).
struct Derived {
    fps: Option<f64>,
    within_original: Option<f64>,
    within_vertical: Option<f64>,
}

/// The mean over the drawn units of a derived value (units without one left out).
fn mean_of(
    s: &Sample,
    derived: &HashMap<String, Derived>,
    value: fn(&Derived) -> Option<f64>,
) -> Option<f64> {
    let v: Vec<f64> = s
        .items
        .iter()
        .filter_map(|i| value(&derived[&i.unit.name]))
        .collect();
    mean(&v)
}

fn derive(units: &[&Unit]) -> HashMap<String, Derived> {
    units
        .iter()
        .map(|u| {
            let d = Derived {
                fps: fps_difference(u),
                within_original: within_share(u, Head::Round, Head::Original),
                within_vertical: within_share(u, Head::Round, Head::Vertical),
            };
            (u.name.clone(), d)
        })
        .collect()
}

fn letters() -> [&'static str; 3] {
    Head::ALL.map(head_letter)
}

/// Registers every statistic of the rules and side results.
fn register<'s>(
    stats: &mut Stats<'s>,
    scale_free_heads: Vec<usize>,
    derived: &'s HashMap<String, Derived>,
) {
    for h in 0..3 {
        let l = letters()[h];
        stats.add(format!("flx_raises_bdi/{l}"), move |s| flx_bdi_delta(s, h));
        stats.add(format!("flx_bdi_rank/{l}"), move |s| rho_flx_bdi(s, h));
        stats.add(format!("bdi_predicts_learning/{l}"), move |s| {
            rho_bdi_lp(s, h)
        });
        stats.add(format!("bdi_predicts_learning_scale_free/{l}"), move |s| {
            scale_free_delta(s, h)
        });
        stats.add(format!("co_helps_learning/{l}"), move |s| {
            within_strata(s, h, false)
        });
        stats.add(format!("co_helps_robustness/{l}"), move |s| {
            within_strata(s, h, true)
        });
        stats.add(format!("co_learning_marginal/{l}"), move |s| {
            let co: Vec<f64> = s.items.iter().map(Item::co).collect();
            spearman(&co, &goodness(s, h))
        });
        stats.add(format!("co_robustness_marginal/{l}"), move |s| {
            let sub = s.filter(|i| i.rob(h).is_some());
            let co: Vec<f64> = sub.items.iter().map(Item::co).collect();
            let rob: Vec<f64> = sub.items.iter().map(|i| i.rob(h).expect("kept")).collect();
            spearman(&co, &rob)
        });
    }
    for id in [
        "flx_raises_bdi",
        "flx_bdi_rank",
        "bdi_predicts_learning",
        "co_helps_learning",
        "co_helps_robustness",
        "co_learning_marginal",
        "co_robustness_marginal",
    ] {
        stats.add_mean(id, letters().map(|l| format!("{id}/{l}")).to_vec());
    }
    if scale_free_heads.is_empty() {
        stats.add("bdi_predicts_learning_scale_free", |_| None);
    } else {
        let parts = scale_free_heads
            .iter()
            .map(|&h| format!("bdi_predicts_learning_scale_free/{}", letters()[h]))
            .collect();
        stats.add_mean("bdi_predicts_learning_scale_free", parts);
    }
    stats.add("bdi_over_10_learns_within_100", threshold_difference);
    stats.add("q_hi", |s| share(threshold_counts(s).0));
    stats.add("q_lo", |s| share(threshold_counts(s).1));
    stats.add("positions_flx0", |s| head_gap(s, is_f0));
    stats.add("positions_flx_high", |s| head_gap(s, is_high));
    stats.add("flx_positions_interaction", |s| {
        Some(head_gap(s, is_f0)? - head_gap(s, is_high)?)
    });
    stats.add("fps_use_flx0_primitives", |s| {
        mean_of(s, derived, |d| d.fps)
    });
    stats.add("original_more_robust_than_vertical", |s| {
        sign_statistic(s, O, V)
    });
    stats.add("round_more_robust_than_vertical", |s| {
        sign_statistic(s, R, V)
    });
    stats.add("round_within_original", |s| {
        mean_of(s, derived, |d| d.within_original)
    });
    stats.add("round_within_vertical", |s| {
        mean_of(s, derived, |d| d.within_vertical)
    });
}

/// The preconditions on the observed units: (text, met).
fn precondition(id: &str, units: &[&Unit], positions_ok: bool) -> (String, bool) {
    let obs = Sample::observed(units);
    let count = |f: &dyn Fn(&Item) -> bool| obs.items.iter().filter(|i| f(i)).count();
    match id {
        "flx_raises_bdi" => {
            let (pos, zero) = (count(&|i| i.flx() > 0.0), count(&|i| i.flx() == 0.0));
            (
                format!("{zero} with Flx = 0, {pos} with Flx > 0 (>= 10 each)"),
                pos >= 10 && zero >= 10,
            )
        }
        "bdi_over_10_learns_within_100" => {
            let ((_, hi), (_, lo)) = threshold_counts(&obs);
            (
                format!("{hi} pairs with BDI > 10, {lo} with BDI <= 10 (>= 20 each)"),
                hi >= 20 && lo >= 20,
            )
        }
        "bdi_predicts_learning_scale_free" => {
            let heads = scale_free_heads(units);
            (
                format!(
                    "heads with >= 5 pairs in each group: {}",
                    heads
                        .iter()
                        .map(|&h| letters()[h])
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                !heads.is_empty(),
            )
        }
        "co_helps_learning" | "co_helps_robustness" => {
            // For robustness, the vocabularies with a Rob value for every head.
            let with_rob =
                |i: &Item| id == "co_helps_learning" || (0..3).all(|h| i.rob(h).is_some());
            let per: Vec<usize> = (0..5)
                .map(|s| count(&|i| i.unit.stratum == Some(s) && with_rob(i)))
                .collect();
            (
                format!("vocabularies per stratum F0-F4: {per:?} (>= 10 each)"),
                per.iter().all(|&n| n >= 10),
            )
        }
        "positions_flx0" | "positions_flx_high" | "flx_positions_interaction" => {
            let (f0, high) = (count(&is_f0), count(&is_high));
            let text = format!(
                "{f0} in F0, {high} in F3-F4 (>= 10 each); round 2 and original 4 resting \
                 positions: {}",
                if positions_ok { "yes" } else { "no" }
            );
            let met = positions_ok
                && match id {
                    "positions_flx0" => f0 >= 10,
                    "positions_flx_high" => high >= 10,
                    _ => f0 >= 10 && high >= 10,
                };
            (text, met)
        }
        "fps_use_flx0_primitives" => {
            let n = units.iter().filter(|u| fps_difference(u).is_some()).count();
            (
                format!("{n} vocabularies with Flx > 0 and both classes (>= 10)"),
                n >= 10,
            )
        }
        "original_more_robust_than_vertical" | "round_more_robust_than_vertical" => {
            let a = if id.starts_with("original") { O } else { R };
            let n = count(&|i| i.rob(a).is_some() && i.rob(V).is_some());
            (format!("{n} pairs with both values (>= 10)"), n >= 10)
        }
        "round_within_original" => {
            let n = units
                .iter()
                .filter(|u| within_share(u, Head::Round, Head::Original).is_some())
                .count();
            (
                format!("{n} vocabularies with a round solution (>= 10)"),
                n >= 10,
            )
        }
        _ => ("none".to_owned(), true),
    }
}

/// Heads with at least 5 pairs in each group of the scale-free rule (on the observed units).
fn scale_free_heads(units: &[&Unit]) -> Vec<usize> {
    let obs = Sample::observed(units);
    (0..3)
        .filter(|&h| {
            let yes = obs.items.iter().filter(|i| i.learns100(h)).count();
            yes >= 5 && obs.items.len() - yes >= 5
        })
        .collect()
}

fn resting_positions(units: &[&Unit]) -> BTreeMap<String, usize> {
    Head::ALL
        .iter()
        .filter_map(|&h| {
            let n = units.first()?.head(h)?.solutions.len();
            // Reachable positions are the same for every vocabulary (the knockdowns do not
            // depend on it); the first unit's flat cell stands for all.
            Some((head_letter(h).to_owned(), n))
        })
        .collect()
}

/// A unit's reachable flat positions per head, for every unit (to check they agree).
fn positions_agree(units: &[&Unit]) -> bool {
    let first = resting_positions(units);
    units.iter().all(|u| {
        Head::ALL
            .iter()
            .all(|&h| u.head(h).map(|d| d.solutions.len()) == first.get(head_letter(h)).copied())
    })
}

fn youden(units: &[&Unit], h: usize) -> Youden {
    let obs = Sample::observed(units);
    let points: Vec<(f64, bool)> = obs
        .items
        .iter()
        .map(|i| (i.bdi(h), i.learns100(h)))
        .collect();
    let pos = points.iter().filter(|p| p.1).count();
    let neg = points.len() - pos;
    if pos == 0 || neg == 0 {
        return Youden {
            threshold: None,
            j: None,
            percentile: None,
        };
    }
    let mut thresholds: Vec<f64> = points.iter().map(|p| p.0).collect();
    thresholds.sort_by(f64::total_cmp);
    thresholds.dedup();
    let mut best: Option<(f64, f64)> = None;
    for &t in &thresholds {
        // Classify "BDI >= t" as learning within 100.
        let tp = points.iter().filter(|p| p.1 && p.0 >= t).count() as f64;
        let tn = points.iter().filter(|p| !p.1 && p.0 < t).count() as f64;
        let j = tp / pos as f64 + tn / neg as f64 - 1.0;
        if best.is_none_or(|(_, b)| j > b) {
            best = Some((t, j));
        }
    }
    let (t, j) = best.expect("some threshold");
    let below = points.iter().filter(|p| p.0 < t).count() as f64;
    Youden {
        threshold: Some(t),
        j: Some(j),
        percentile: Some(below / points.len() as f64),
    }
}

/// The fourteen rules and the side results.
pub fn all_rules(units: &[&Unit], bootstrap: &Bootstrap) -> (Vec<RuleResult>, SideResults) {
    let sf_heads = scale_free_heads(units);
    let derived = derive(units);
    let mut stats = Stats::new();
    register(&mut stats, sf_heads, &derived);
    let observed = Sample::observed(units);
    let ev = Evaluated::run(&stats, &observed, bootstrap);
    let replicates = bootstrap.replicates.len().max(1);
    let positions = resting_positions(units);
    let positions_ok =
        positions_agree(units) && positions.get("O") == Some(&4) && positions.get("R") == Some(&2);
    let bonferroni = 1.0 - 0.05 / RULES as f64;
    let per_head_estimates = |id: &str| -> BTreeMap<String, Estimate> {
        letters()
            .iter()
            .map(|l| (l.to_string(), ev.estimate(&format!("{id}/{l}"), 0.95)))
            .collect()
    };
    let rules = DESIGNS
        .iter()
        .map(|d| {
            let e = ev.estimate(d.id, 0.95);
            let b = ev.estimate(d.id, bonferroni);
            let (text, met) = precondition(d.id, units, positions_ok);
            let unstable = e.dropped as f64 > MAX_DROPPED * replicates as f64;
            let verdict_of = |interval| {
                if !met {
                    Verdict {
                        verdict: "inconclusive",
                        qualifier: Some("precondition not met".to_owned()),
                    }
                } else if unstable {
                    Verdict {
                        verdict: "inconclusive",
                        qualifier: Some("unstable".to_owned()),
                    }
                } else {
                    decide(e.estimate, interval, d.direction, d.theta0, d.min_effect)
                }
            };
            let v = verdict_of(e.interval);
            let vb = verdict_of(b.interval);
            let power = super::power::Power::of(&ev.replicates(d.id), d.min_effect);
            RuleResult {
                id: d.id,
                claim: d.claim,
                statistic: d.statistic,
                estimate: e.estimate,
                interval: e.interval,
                verdict: v.verdict,
                qualifier: v.qualifier,
                direction: d.direction as i8,
                theta0: d.theta0,
                min_effect: d.min_effect,
                per_head: if d.per_head {
                    per_head_estimates(d.id)
                } else {
                    BTreeMap::new()
                },
                dropped: e.dropped,
                precondition: text,
                precondition_met: met,
                bonferroni_interval: b.interval,
                bonferroni_verdict: vb.verdict,
                mde: power.mde,
                power,
            }
        })
        .collect();
    let mut co_learning_marginal = per_head_estimates("co_learning_marginal");
    co_learning_marginal.insert("pooled".into(), ev.estimate("co_learning_marginal", 0.95));
    let mut co_robustness_marginal = per_head_estimates("co_robustness_marginal");
    co_robustness_marginal.insert("pooled".into(), ev.estimate("co_robustness_marginal", 0.95));
    let (mut fps, mut fps_dc) = (0, 0);
    for u in units {
        for (q, s) in u.stability() {
            if s.form_and_position_stable {
                fps += 1;
                fps_dc += usize::from(q.iter().any(|p| u.has_dont_care(p)));
            }
        }
    }
    let ((_, hi), (_, lo)) = threshold_counts(&observed);
    let side = SideResults {
        co_learning_marginal,
        co_robustness_marginal,
        fps_sequences: fps,
        fps_sequences_with_dont_care: fps_dc,
        q_hi: ev.estimate("q_hi", 0.95),
        q_lo: ev.estimate("q_lo", 0.95),
        pairs_bdi_over_10: hi,
        pairs_bdi_at_most_10: lo,
        youden: (0..3)
            .map(|h| (letters()[h].to_owned(), youden(units, h)))
            .collect(),
        round_within_vertical: ev.estimate("round_within_vertical", 0.95),
        resting_positions: positions,
    };
    (rules, side)
}

/// One regression fit (docs/ensemble.md §4, "What predicts the emergent columns").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    pub head: String,
    /// "LP goodness", "BDI" or "Rob".
    pub outcome: &'static str,
    pub n: usize,
    /// intercept, size (7 primitives), Co (z), Flx (z).
    pub coefficients: BTreeMap<String, Estimate>,
    pub r2: Option<f64>,
    /// Pearson's correlation of Co and Flx over the units of the fit.
    pub co_flx_correlation: Option<f64>,
}

const TERMS: [&str; 4] = ["intercept", "size7", "co", "flx"];
const OUTCOMES: [&str; 3] = ["LP goodness", "BDI", "Rob"];

fn standardised(x: &[f64]) -> Option<Vec<f64>> {
    let m = mean(x)?;
    let sd = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
    (sd > 0.0).then(|| x.iter().map(|v| (v - m) / sd).collect())
}

/// OLS of the outcome's rank share on the terms: (coefficients, R²).
fn ols(s: &Sample, h: usize, outcome: usize) -> Option<(Vec<f64>, f64)> {
    let sub = if outcome == 2 {
        s.filter(|i| i.rob(h).is_some())
    } else {
        s.clone()
    };
    let n = sub.items.len();
    if n < TERMS.len() + 1 {
        return None;
    }
    let y_raw: Vec<f64> = match outcome {
        0 => goodness(&sub, h),
        1 => sub.items.iter().map(|i| i.bdi(h)).collect(),
        _ => sub.items.iter().map(|i| i.rob(h).expect("kept")).collect(),
    };
    let y: Vec<f64> = average_ranks(&y_raw).iter().map(|r| r / n as f64).collect();
    let co = standardised(&sub.items.iter().map(Item::co).collect::<Vec<_>>())?;
    let flx = standardised(&sub.items.iter().map(Item::flx).collect::<Vec<_>>())?;
    let size: Vec<f64> = sub
        .items
        .iter()
        .map(|i| (i.unit.size == 7) as u8 as f64)
        .collect();
    let x = DMatrix::from_fn(n, TERMS.len(), |r, c| match c {
        0 => 1.0,
        1 => size[r],
        2 => co[r],
        _ => flx[r],
    });
    let yv = DVector::from_vec(y);
    let xtx = x.transpose() * &x;
    let beta = xtx.cholesky()?.solve(&(x.transpose() * &yv));
    let fitted = &x * &beta;
    let ym = yv.mean();
    let ss_tot: f64 = yv.iter().map(|v| (v - ym).powi(2)).sum();
    let ss_res: f64 = yv
        .iter()
        .zip(fitted.iter())
        .map(|(a, b)| (a - b).powi(2))
        .sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        f64::NAN
    };
    Some((beta.iter().copied().collect(), r2))
}

/// The nine fits with bootstrap intervals.
pub fn regression(units: &[&Unit], bootstrap: &Bootstrap) -> Vec<Fit> {
    let mut stats = Stats::new();
    for h in 0..3 {
        for o in 0..3 {
            for (t, term) in TERMS.iter().enumerate() {
                stats.add(format!("{h}/{o}/{term}"), move |s| {
                    ols(s, h, o).map(|f| f.0[t])
                });
            }
        }
    }
    let observed = Sample::observed(units);
    let ev = Evaluated::run(&stats, &observed, bootstrap);
    let mut fits = Vec::new();
    for h in 0..3 {
        for (o, outcome) in OUTCOMES.iter().enumerate() {
            let sub = if o == 2 {
                observed.filter(|i| i.rob(h).is_some())
            } else {
                observed.clone()
            };
            let co: Vec<f64> = sub.items.iter().map(Item::co).collect();
            let flx: Vec<f64> = sub.items.iter().map(Item::flx).collect();
            fits.push(Fit {
                head: letters()[h].to_owned(),
                outcome,
                n: sub.items.len(),
                coefficients: TERMS
                    .iter()
                    .map(|t| (t.to_string(), ev.estimate(&format!("{h}/{o}/{t}"), 0.95)))
                    .collect(),
                r2: ols(&observed, h, o).map(|f| f.1).filter(|r| r.is_finite()),
                co_flx_correlation: pearson(&co, &flx),
            });
        }
    }
    fits
}
