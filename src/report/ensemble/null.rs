//! The null distribution of Table 2 agreement (docs/ensemble.md §4, "The null distribution"):
//! every ordered six-set of units whose Co and Flx rank among the six exactly as the paper's
//! columns do plays V1–V6; its nine emergent columns are ranked as Table 2 ranks them and
//! compared with the paper's. Plus the permutation baseline (random ranks).

use std::collections::BTreeMap;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use serde::Serialize;

use super::EnsembleData;
use super::units::Unit;
use crate::primitives::grammar::uniform;
use crate::primitives::indices::Ratio;
use crate::report::stats::{quantile, ranks_by, spearman};
use crate::report::table2::{BOOTSTRAP_SEED, COLUMNS, PAPER};
use crate::robot::Head;

/// At most this many consistent sets are evaluated one by one; more are sampled.
pub const ENUMERATE_UP_TO: u64 = 10_000_000;
/// Sets drawn when there are more than [`ENUMERATE_UP_TO`].
pub const SAMPLED_SETS: u64 = 1_000_000;
/// Draws of the permutation baseline.
pub const PERMUTATION_DRAWS: u64 = 1_000_000;
/// The pre-registered "reproduces Table 2" level of mean ρ.
pub const REPRODUCES: f64 = 0.5;

/// The nine emergent columns, in the paper's order.
pub const EMERGENT: [&str; 9] = [
    "LP_O", "LP_V", "LP_R", "BDI_O", "BDI_V", "BDI_R", "Rob_O", "Rob_V", "Rob_R",
];

/// A histogram of values in [−1, 1] in bins of 0.05 (`counts[i]` holds [−1 + 0.05 i,
/// −1 + 0.05 (i + 1)); 1 itself falls in the last bin).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    pub lo: f64,
    pub width: f64,
    pub counts: Vec<u64>,
}

impl Histogram {
    const BINS: usize = 40;

    fn new() -> Histogram {
        Histogram {
            lo: -1.0,
            width: 0.05,
            counts: vec![0; Self::BINS],
        }
    }

    fn add(&mut self, x: f64) {
        let i = ((x - self.lo) / self.width).floor();
        let i = (i.max(0.0) as usize).min(Self::BINS - 1);
        self.counts[i] += 1;
    }
}

/// Median, 5th and 95th percentile and maximum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub median: Option<f64>,
    pub p05: Option<f64>,
    pub p95: Option<f64>,
    pub max: Option<f64>,
}

impl Summary {
    fn of(values: &[f64]) -> Summary {
        Summary {
            median: quantile(values, 0.5),
            p05: quantile(values, 0.05),
            p95: quantile(values, 0.95),
            max: values.iter().copied().reduce(f64::max),
        }
    }
}

/// Item 2 of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NullDistribution {
    /// Consistent ordered six-sets of units (counted exactly).
    pub consistent_sets: u64,
    /// Sets evaluated: all of them ("enumerated") or [`SAMPLED_SETS`] draws ("sampled").
    pub sets: u64,
    pub method: &'static str,
    /// Sets whose nine columns were all constant (no ρ at all); left out of the statistics.
    pub undefined: u64,
    pub mean_rho: Summary,
    pub share_mean_rho_ge_0_5: Option<f64>,
    /// The first set in canonical order attaining the maximum, as (V1, …, V6).
    pub best_set: Vec<String>,
    pub equal_ranks: Summary,
    /// Per emergent column: the median of its ρ over the sets.
    pub column_rho_median: BTreeMap<String, Option<f64>>,
    pub histogram: Histogram,
    /// V1–V6 of this run, as one set (when all six are complete).
    pub ours_mean_rho: Option<f64>,
    pub ours_equal_ranks: Option<usize>,
    /// (sets with a smaller mean ρ + half those with an equal one) / sets evaluated.
    pub ours_percentile: Option<f64>,
    /// "typical" (median ≥ 0.5), "unreachable" (max < 0.5), "lucky" (otherwise), or
    /// "undetermined" (no consistent set).
    pub verdict: &'static str,
    /// For "lucky": 1 / share.
    pub one_in: Option<f64>,
    /// The maximum and median under the unit-level permutation null (amendment 2026-12-24);
    /// filled in by the report for the committed K ([`super::power::max_under_permutation`]).
    pub max_under_permutation: Option<super::power::MaxUnderPermutation>,
}

/// The permutation baseline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PermutationBaseline {
    pub draws: u64,
    pub median: Option<f64>,
    pub p95: Option<f64>,
    pub p999: Option<f64>,
    pub share_mean_rho_ge_0_5: Option<f64>,
    pub histogram: Histogram,
}

/// The paper's rank of `column` for V1..V6.
pub fn paper_column(column: &str) -> [f64; 6] {
    let c = COLUMNS
        .iter()
        .position(|c| *c == column)
        .expect("a Table 2 column");
    std::array::from_fn(|i| PAPER[i].1[c] as f64)
}

/// A unit's nine emergent values as Table 2 ranks them: LP by its key (smaller better), BDI
/// and Rob greater-better with no Rob value as 0.
#[derive(Debug, Clone, PartialEq)]
pub struct EmergentValues {
    pub lp: [(f64, f64); 3],
    pub bdi: [f64; 3],
    pub rob: [f64; 3],
}

impl EmergentValues {
    pub fn of(unit: &Unit) -> EmergentValues {
        let h = |i: usize| unit.head(Head::ALL[i]).expect("every head");
        EmergentValues {
            lp: std::array::from_fn(|i| h(i).lp_key(None)),
            bdi: std::array::from_fn(|i| h(i).bdi),
            rob: std::array::from_fn(|i| h(i).rob_share().unwrap_or(0.0)),
        }
    }
}

/// Table 2's ranks of a six-set in the nine emergent columns (in [`EMERGENT`]'s order).
pub fn emergent_ranks(set: &[&EmergentValues; 6]) -> [Vec<usize>; 9] {
    std::array::from_fn(|c| {
        let head = c % 3;
        match c / 3 {
            0 => ranks_by(&set.map(|v| Some(v.lp[head])), |a, b| a < b),
            1 => ranks_by(&set.map(|v| Some(v.bdi[head])), |a, b| a > b),
            _ => ranks_by(&set.map(|v| Some(v.rob[head])), |a, b| a > b),
        }
    })
}

/// The agreement of one six-set with the paper: per column ρ (`None`: constant) and equal ranks.
pub fn agreement(set: &[&EmergentValues; 6]) -> ([Option<f64>; 9], usize) {
    let mut rhos = [None; 9];
    let mut equal = 0;
    let all = emergent_ranks(set);
    for (c, column) in EMERGENT.iter().enumerate() {
        let ranks = &all[c];
        let paper = paper_column(column);
        equal += ranks
            .iter()
            .zip(&paper)
            .filter(|(o, p)| **o as f64 == **p)
            .count();
        let ours: Vec<f64> = ranks.iter().map(|&r| r as f64).collect();
        rhos[c] = spearman(&ours, &paper);
    }
    (rhos, equal)
}

/// Share of `xs` below `x` plus half the share equal (`None` without `x` or `xs`).
pub fn percentile_of(xs: &[f64], x: Option<f64>) -> Option<f64> {
    let x = x?;
    (!xs.is_empty()).then(|| {
        let below = xs.iter().filter(|v| **v < x).count() as f64;
        let tied = xs.iter().filter(|v| **v == x).count() as f64;
        (below + tied / 2.0) / xs.len() as f64
    })
}

/// Mean of the defined ρ; `None` when none is.
pub fn mean_rho(rhos: &[Option<f64>]) -> Option<f64> {
    let defined: Vec<f64> = rhos.iter().flatten().copied().collect();
    (!defined.is_empty()).then(|| defined.iter().sum::<f64>() / defined.len() as f64)
}

/// Co and Flx of the units, by position in canonical order (sorted by name).
#[derive(Debug, Clone)]
pub struct Indices {
    pub co: Vec<Ratio>,
    pub flx: Vec<Ratio>,
}

/// The consistent sets, walked in canonical order: (u1, u2, u3) share the highest Flx with
/// Co(u1) < Co(u2) < Co(u3); u4, u5 have Co between Co(u2) and Co(u3), Co(u4) < Co(u5), and
/// Flx(u4) < Flx(u5); u6 has Co above Co(u3) and Flx(u5) < Flx(u6) < Flx(u1).
pub struct SixSets<'a> {
    ix: &'a Indices,
}

impl<'a> SixSets<'a> {
    pub fn new(ix: &'a Indices) -> SixSets<'a> {
        SixSets { ix }
    }

    fn n(&self) -> usize {
        self.ix.co.len()
    }

    /// Whether (u1, u2, u3) can start a set.
    fn head_ok(&self, a: usize, b: usize, c: usize) -> bool {
        let (co, flx) = (&self.ix.co, &self.ix.flx);
        a != b
            && b != c
            && a != c
            && flx[a] == flx[b]
            && flx[b] == flx[c]
            && co[a] < co[b]
            && co[b] < co[c]
    }

    /// The u6 completing (u1, u2, u3, u4, u5), in order.
    fn sixths(&self, t: [usize; 5]) -> impl Iterator<Item = usize> + '_ {
        let (co, flx) = (&self.ix.co, &self.ix.flx);
        (0..self.n()).filter(move |&f| {
            !t.contains(&f) && co[f] > co[t[2]] && flx[t[4]] < flx[f] && flx[f] < flx[t[0]]
        })
    }

    /// The (u4, u5) continuing (u1, u2, u3), in order.
    fn middles(&self, a: usize, b: usize, c: usize) -> Vec<(usize, usize)> {
        let (co, flx) = (&self.ix.co, &self.ix.flx);
        let n = self.n();
        let mut out = Vec::new();
        for d in 0..n {
            if [a, b, c].contains(&d) || !(co[b] < co[d] && co[d] < co[c]) || flx[d] >= flx[a] {
                continue;
            }
            for e in 0..n {
                if [a, b, c, d].contains(&e)
                    || !(co[d] < co[e] && co[e] < co[c])
                    || !(flx[d] < flx[e] && flx[e] < flx[a])
                {
                    continue;
                }
                out.push((d, e));
            }
        }
        out
    }

    /// Completions of (u1, u2, u3).
    fn completions(&self, a: usize, b: usize, c: usize) -> u64 {
        self.middles(a, b, c)
            .into_iter()
            .map(|(d, e)| self.sixths([a, b, c, d, e]).count() as u64)
            .sum()
    }

    /// Every (u1, u2, u3) that starts a set, with its completions, in order.
    pub fn heads(&self) -> Vec<([usize; 3], u64)> {
        let n = self.n();
        let mut out = Vec::new();
        for a in 0..n {
            for b in 0..n {
                for c in 0..n {
                    if self.head_ok(a, b, c) {
                        let k = self.completions(a, b, c);
                        if k > 0 {
                            out.push(([a, b, c], k));
                        }
                    }
                }
            }
        }
        out
    }

    /// Every consistent set, in canonical order.
    pub fn for_each(&self, heads: &[([usize; 3], u64)], mut f: impl FnMut([usize; 6])) {
        for &([a, b, c], _) in heads {
            for (d, e) in self.middles(a, b, c) {
                for g in self.sixths([a, b, c, d, e]) {
                    f([a, b, c, d, e, g]);
                }
            }
        }
    }

    /// The r-th set in canonical order (r below the total of `heads`).
    pub fn nth(&self, heads: &[([usize; 3], u64)], mut r: u64) -> [usize; 6] {
        for &([a, b, c], k) in heads {
            if r >= k {
                r -= k;
                continue;
            }
            for (d, e) in self.middles(a, b, c) {
                let sixths: Vec<usize> = self.sixths([a, b, c, d, e]).collect();
                if r < sixths.len() as u64 {
                    return [a, b, c, d, e, sixths[r as usize]];
                }
                r -= sixths.len() as u64;
            }
            unreachable!("completions counted what middles and sixths give");
        }
        panic!("set index past the last consistent set");
    }
}

/// Item 2 over the data's units; V1–V6 of the data as "ours".
pub fn null_distribution(data: &EnsembleData) -> NullDistribution {
    let mut units: Vec<&Unit> = data.units();
    units.sort_by(|a, b| a.name.cmp(&b.name));
    let ours: Option<[&Unit; 6]> = {
        let find = |n: &str| data.vocabularies.iter().find(|u| u.name == n);
        let v: Vec<&Unit> = ["V1", "V2", "V3", "V4", "V5", "V6"]
            .iter()
            .filter_map(|n| find(n))
            .collect();
        v.try_into().ok()
    };
    null_distribution_of(&units, ours)
}

/// Item 2 over `units` (any order; sorted by name here) with `ours` as V1–V6.
pub fn null_distribution_of(units: &[&Unit], ours: Option<[&Unit; 6]>) -> NullDistribution {
    let mut units = units.to_vec();
    units.sort_by(|a, b| a.name.cmp(&b.name));
    let ix = Indices {
        co: units.iter().map(|u| u.co).collect(),
        flx: units.iter().map(|u| u.flx).collect(),
    };
    let values: Vec<EmergentValues> = units.iter().map(|u| EmergentValues::of(u)).collect();
    let sets = SixSets::new(&ix);
    let heads = sets.heads();
    let consistent: u64 = heads.iter().map(|h| h.1).sum();
    let mut means = Vec::new();
    let mut equal = Vec::new();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); 9];
    let mut undefined = 0;
    let mut best: Option<(f64, [usize; 6])> = None;
    let mut evaluate = |set: [usize; 6]| {
        let (rhos, eq) = agreement(&set.map(|i| &values[i]));
        for (c, r) in rhos.iter().enumerate() {
            if let Some(r) = r {
                columns[c].push(*r);
            }
        }
        match mean_rho(&rhos) {
            Some(m) => {
                if best.is_none_or(|(b, _)| m > b) {
                    best = Some((m, set));
                }
                means.push(m);
                equal.push(eq as f64);
            }
            None => undefined += 1,
        }
    };
    let (method, evaluated) = if consistent <= ENUMERATE_UP_TO {
        sets.for_each(&heads, &mut evaluate);
        ("enumerated", consistent)
    } else {
        let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
        rng.set_stream(1);
        // Drawn first, then evaluated in canonical order, so that "the first set attaining
        // the maximum" means the same as when enumerating.
        let mut draws: Vec<u64> = (0..SAMPLED_SETS)
            .map(|_| uniform(&mut rng, consistent))
            .collect();
        draws.sort_unstable();
        for r in draws {
            evaluate(sets.nth(&heads, r));
        }
        ("sampled", SAMPLED_SETS)
    };
    let ours_values = ours.map(|o| o.map(EmergentValues::of));
    let (ours_mean, ours_equal) = match &ours_values {
        Some(v) => {
            let (rhos, eq) = agreement(&std::array::from_fn(|i| &v[i]));
            (mean_rho(&rhos), Some(eq))
        }
        None => (None, None),
    };
    let n = means.len() as f64;
    let ours_percentile = percentile_of(&means, ours_mean);
    let mut histogram = Histogram::new();
    for m in &means {
        histogram.add(*m);
    }
    let share = (n > 0.0).then(|| means.iter().filter(|m| **m >= REPRODUCES).count() as f64 / n);
    let summary = Summary::of(&means);
    let verdict = match (summary.median, summary.max) {
        (Some(med), _) if med >= REPRODUCES => "typical",
        (_, Some(max)) if max < REPRODUCES => "unreachable",
        (Some(_), Some(_)) => "lucky",
        _ => "undetermined",
    };
    NullDistribution {
        consistent_sets: consistent,
        sets: evaluated,
        method,
        undefined,
        share_mean_rho_ge_0_5: share,
        best_set: best.map_or_else(Vec::new, |(_, s)| {
            s.iter().map(|&i| units[i].name.clone()).collect()
        }),
        equal_ranks: Summary::of(&equal),
        column_rho_median: EMERGENT
            .iter()
            .zip(&columns)
            .map(|(c, v)| (c.to_string(), quantile(v, 0.5)))
            .collect(),
        histogram,
        ours_mean_rho: ours_mean,
        ours_equal_ranks: ours_equal,
        ours_percentile,
        verdict,
        one_in: share
            .filter(|s| verdict == "lucky" && *s > 0.0)
            .map(|s| 1.0 / s),
        mean_rho: summary,
        max_under_permutation: None,
    }
}

/// The permutation baseline: each column an independent uniform permutation of the ranks
/// 1–6 (Fisher–Yates), ρ against the paper's column, the mean over the nine.
pub fn permutation_baseline(draws: u64) -> PermutationBaseline {
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    rng.set_stream(2);
    let papers: Vec<[f64; 6]> = EMERGENT.iter().map(|c| paper_column(c)).collect();
    let mut means = Vec::with_capacity(draws as usize);
    let mut histogram = Histogram::new();
    for _ in 0..draws {
        let mut sum = 0.0;
        let mut defined = 0;
        for paper in &papers {
            let mut ranks = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
            for j in (1..6).rev() {
                let k = uniform(&mut rng, j as u64 + 1) as usize;
                ranks.swap(j, k);
            }
            if let Some(r) = spearman(&ranks, paper) {
                sum += r;
                defined += 1;
            }
        }
        let m = sum / defined.max(1) as f64;
        histogram.add(m);
        means.push(m);
    }
    let n = means.len() as f64;
    PermutationBaseline {
        draws,
        median: quantile(&means, 0.5),
        p95: quantile(&means, 0.95),
        p999: quantile(&means, 0.999),
        share_mean_rho_ge_0_5: (n > 0.0)
            .then(|| means.iter().filter(|m| **m >= REPRODUCES).count() as f64 / n),
        histogram,
    }
}
