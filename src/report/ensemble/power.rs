//! How much the ensemble's verdicts can tell (docs/ensemble.md, amendment of 2026-12-24; the
//! additions only report, the pre-registered rules and verdicts are unchanged):
//!
//! - Table 2: the maximum and the median mean ρ over the consistent six-sets under a unit-level
//!   permutation null (the units' emergent values shuffled across the units, so that no set's
//!   Co and Flx say anything about its outcomes), hence P(max ≥ 0.5 | no relation) and where
//!   the observed maximum and median fall;
//! - each rule: its minimum detectable effect at 80% power from the bootstrap standard error;
//! - every verdict at the nested prefixes K = 80, 100, …, and the committed K.

use std::collections::BTreeMap;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use serde::Serialize;

use super::null::{
    EmergentValues, Indices, REPRODUCES, SixSets, agreement, mean_rho, null_distribution_of,
    percentile_of,
};
use super::rules::{Bootstrap, REPLICATES, RuleResult, all_rules};
use super::units::Unit;
use crate::primitives::grammar::uniform;
use crate::report::stats::quantile;
use crate::report::table2::BOOTSTRAP_SEED;

/// Replicates of the permutation null.
pub const PERMUTATION_REPLICATES: usize = 200;
/// Above this many consistent sets, one fixed sample of this many is used for the observed
/// statistics and in every replicate.
pub const PERMUTATION_SETS: u64 = 100_000;
/// Generator streams (seed [`BOOTSTRAP_SEED`]): the set sample, the unit shuffles, the
/// column-wise shuffles of the other reading.
const SET_STREAM: u64 = 3;
const UNIT_STREAM: u64 = 4;
const COLUMN_STREAM: u64 = 5;

/// z of a two-sided 95% test plus z of 80% power: the minimum detectable effect is this many
/// standard errors.
pub const MDE_STANDARD_ERRORS: f64 = 1.959_963_984_540_054 + 0.841_621_233_572_914_3;
const Z_975: f64 = 1.959_963_984_540_054;

/// The observed maximum and median over the sets beside their distribution under shuffling.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShuffledStatistics {
    /// P(max ≥ 0.5) under the shuffle: the share of replicates whose maximum reaches 0.5.
    pub p_max_ge_0_5: f64,
    pub p95_max: Option<f64>,
    pub median_max: Option<f64>,
    pub p05_median: Option<f64>,
    pub p95_median: Option<f64>,
    /// (replicates below + half those equal) / replicates, for the observed maximum and median.
    pub max_percentile: Option<f64>,
    pub median_percentile: Option<f64>,
}

/// `null_distribution.max_under_permutation` in ensemble.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaxUnderPermutation {
    pub replicates: usize,
    /// Sets used: all consistent sets ("all") or one seeded sample ("sampled").
    pub sets: u64,
    pub method: &'static str,
    /// Over those sets, as observed (equal to the null distribution's when all are used).
    pub observed_max: Option<f64>,
    pub observed_median: Option<f64>,
    /// Each unit's nine emergent values move together (one permutation of the units per
    /// replicate): the outcomes keep their correlations, only their link to Co and Flx goes.
    pub p_max_ge_0_5: f64,
    pub p95_max: Option<f64>,
    pub units: ShuffledStatistics,
    /// The other reading: each of the nine columns shuffled on its own (a permutation per
    /// column), which also breaks the correlations among the outcomes.
    pub columns: ShuffledStatistics,
}

/// The consistent sets the permutation null evaluates: all of them up to
/// [`PERMUTATION_SETS`], else that many drawn uniformly with replacement (stream 3), in
/// canonical order.
fn chosen_sets(sets: &SixSets, heads: &[([usize; 3], u64)]) -> (Vec<[usize; 6]>, &'static str) {
    let consistent: u64 = heads.iter().map(|h| h.1).sum();
    let mut chosen = Vec::new();
    if consistent <= PERMUTATION_SETS {
        sets.for_each(heads, |s| chosen.push(s));
        return (chosen, "all");
    }
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    rng.set_stream(SET_STREAM);
    let mut draws: Vec<u64> = (0..PERMUTATION_SETS)
        .map(|_| uniform(&mut rng, consistent))
        .collect();
    draws.sort_unstable();
    let (mut next, mut index) = (0, 0u64);
    sets.for_each(heads, |s| {
        while next < draws.len() && draws[next] == index {
            chosen.push(s);
            next += 1;
        }
        index += 1;
    });
    (chosen, "sampled")
}

/// Maximum and median of mean ρ over `sets`, with each unit's values taken from `values`.
fn max_and_median(sets: &[[usize; 6]], values: &[EmergentValues]) -> (Option<f64>, Option<f64>) {
    let means: Vec<f64> = sets
        .iter()
        .filter_map(|s| mean_rho(&agreement(&s.map(|i| &values[i])).0))
        .collect();
    (
        means.iter().copied().reduce(f64::max),
        quantile(&means, 0.5),
    )
}

/// A uniform permutation of 0..n (Fisher–Yates with [`uniform`]).
fn permutation(rng: &mut ChaCha8Rng, n: usize) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for j in (1..n).rev() {
        let k = uniform(rng, j as u64 + 1) as usize;
        p.swap(j, k);
    }
    p
}

/// The values with column c of unit i taken from unit `perms[c][i]` (nine permutations).
fn shuffled(values: &[EmergentValues], perms: &[Vec<usize>; 9]) -> Vec<EmergentValues> {
    (0..values.len())
        .map(|i| EmergentValues {
            lp: std::array::from_fn(|h| values[perms[h][i]].lp[h]),
            bdi: std::array::from_fn(|h| values[perms[3 + h][i]].bdi[h]),
            rob: std::array::from_fn(|h| values[perms[6 + h][i]].rob[h]),
        })
        .collect()
}

fn shuffled_statistics(
    replicates: &[(Option<f64>, Option<f64>)],
    observed: (Option<f64>, Option<f64>),
) -> ShuffledStatistics {
    let maxima: Vec<f64> = replicates.iter().filter_map(|r| r.0).collect();
    let medians: Vec<f64> = replicates.iter().filter_map(|r| r.1).collect();
    let n = replicates.len().max(1) as f64;
    ShuffledStatistics {
        p_max_ge_0_5: maxima.iter().filter(|m| **m >= REPRODUCES).count() as f64 / n,
        p95_max: quantile(&maxima, 0.95),
        median_max: quantile(&maxima, 0.5),
        p05_median: quantile(&medians, 0.05),
        p95_median: quantile(&medians, 0.95),
        max_percentile: percentile_of(&maxima, observed.0),
        median_percentile: percentile_of(&medians, observed.1),
    }
}

/// The permutation null of the maximum and median over `units` (any order; canonical order,
/// sorted by name, here as in the null distribution). The shuffles are drawn first, in order
/// (stream 4: one permutation per replicate; stream 5: nine per replicate), then evaluated in
/// parallel, so the result does not depend on the thread count.
pub fn max_under_permutation(units: &[&Unit], replicates: usize) -> MaxUnderPermutation {
    use rayon::prelude::*;
    let mut units = units.to_vec();
    units.sort_by(|a, b| a.name.cmp(&b.name));
    let ix = Indices {
        co: units.iter().map(|u| u.co).collect(),
        flx: units.iter().map(|u| u.flx).collect(),
    };
    let values: Vec<EmergentValues> = units.iter().map(|u| EmergentValues::of(u)).collect();
    let sets = SixSets::new(&ix);
    let (chosen, method) = chosen_sets(&sets, &sets.heads());
    let observed = max_and_median(&chosen, &values);
    let n = values.len();
    let mut unit_rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    unit_rng.set_stream(UNIT_STREAM);
    let mut column_rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    column_rng.set_stream(COLUMN_STREAM);
    let unit_perms: Vec<[Vec<usize>; 9]> = (0..replicates)
        .map(|_| {
            let p = permutation(&mut unit_rng, n);
            std::array::from_fn(|_| p.clone())
        })
        .collect();
    let column_perms: Vec<[Vec<usize>; 9]> = (0..replicates)
        .map(|_| std::array::from_fn(|_| permutation(&mut column_rng, n)))
        .collect();
    let evaluate = |perms: &Vec<[Vec<usize>; 9]>| -> Vec<(Option<f64>, Option<f64>)> {
        perms
            .par_iter()
            .map(|p| max_and_median(&chosen, &shuffled(&values, p)))
            .collect()
    };
    let by_unit = shuffled_statistics(&evaluate(&unit_perms), observed);
    let by_column = shuffled_statistics(&evaluate(&column_perms), observed);
    MaxUnderPermutation {
        replicates,
        sets: chosen.len() as u64,
        method,
        observed_max: observed.0,
        observed_median: observed.1,
        p_max_ge_0_5: by_unit.p_max_ge_0_5,
        p95_max: by_unit.p95_max,
        units: by_unit,
        columns: by_column,
    }
}

/// A rule's power, from the standard deviation of its bootstrap replicates (the standard
/// error): the minimum detectable effect at 80% power in a two-sided 95% test, and the power
/// at the pre-registered minimum effect δ, Φ(δ / se − 1.96). The same number is the chance
/// that a rule without effect is "contradicted" (its interval's upper end below δ).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Power {
    pub se: Option<f64>,
    pub mde: Option<f64>,
    pub power_at_min_effect: Option<f64>,
    /// "powered" (mde ≤ δ), "underpowered" (mde > δ) or "unknown" (no standard error).
    pub reading: &'static str,
}

impl Power {
    pub fn of(replicates: &[f64], min_effect: f64) -> Power {
        let n = replicates.len();
        let se = (n > 1).then(|| {
            let m = replicates.iter().sum::<f64>() / n as f64;
            (replicates.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        });
        let mde = se.map(|s| MDE_STANDARD_ERRORS * s);
        let power = se
            .filter(|s| *s > 0.0)
            .map(|s| normal_cdf(min_effect / s - Z_975));
        Power {
            se,
            mde,
            power_at_min_effect: power,
            reading: match mde {
                Some(m) if m <= min_effect => "powered",
                Some(_) => "underpowered",
                None => "unknown",
            },
        }
    }
}

/// Φ, the standard normal distribution function.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// Sizes at which `by_k` reports, for a committed K: 80, 100, 120, … up to K, and K.
pub fn k_steps(k: usize) -> Vec<usize> {
    const FIRST: usize = 80;
    const STEP: usize = 20;
    let mut ks: Vec<usize> = (FIRST..k).step_by(STEP).collect();
    ks.push(k);
    ks
}

/// One row of `by_k`: every verdict on the first k units (file order: the blocks are nested
/// prefixes), with the rules' bootstrap re-drawn for those k units as the report draws it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AtK {
    pub k: usize,
    pub sets: u64,
    pub median: Option<f64>,
    pub max: Option<f64>,
    pub table2_verdict: &'static str,
    /// By rule id: "supported", "contradicted" or "inconclusive".
    pub verdicts: BTreeMap<String, &'static str>,
}

impl AtK {
    fn of(k: usize, null: &super::null::NullDistribution, rules: &[RuleResult]) -> AtK {
        AtK {
            k,
            sets: null.consistent_sets,
            median: null.mean_rho.median,
            max: null.mean_rho.max,
            table2_verdict: null.verdict,
            verdicts: rules.iter().map(|r| (r.id.to_owned(), r.verdict)).collect(),
        }
    }
}

/// `by_k` for `units` in file order; the last row (all units) is the document's own null
/// distribution and rules, passed in, not recomputed.
pub fn by_k(
    units: &[&Unit],
    last_null: &super::null::NullDistribution,
    last_rules: &[RuleResult],
) -> Vec<AtK> {
    use rayon::prelude::*;
    let ks = k_steps(units.len());
    let earlier = &ks[..ks.len() - 1];
    let nulls: Vec<_> = earlier
        .par_iter()
        .map(|&k| null_distribution_of(&units[..k], None))
        .collect();
    let mut rows: Vec<AtK> = earlier
        .iter()
        .zip(&nulls)
        .map(|(&k, null)| {
            let prefix = &units[..k];
            let bootstrap = Bootstrap::new(prefix, REPLICATES);
            let (rules, _) = all_rules(prefix, &bootstrap);
            AtK::of(k, null, &rules)
        })
        .collect();
    rows.push(AtK::of(units.len(), last_null, last_rules));
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k_steps_run_from_80_by_20_and_end_at_the_committed_k() {
        assert_eq!(k_steps(80), [80]);
        assert_eq!(k_steps(90), [80, 90]);
        assert_eq!(k_steps(100), [80, 100]);
        assert_eq!(k_steps(150), [80, 100, 120, 140, 150]);
        assert_eq!(k_steps(40), [40]);
        assert_eq!(*k_steps(300).last().unwrap(), 300);
        assert_eq!(k_steps(300).len(), 12);
    }

    #[test]
    fn power_follows_the_standard_error() {
        // se 0.1: mde 0.28; at δ 0.2 underpowered with power Φ(2 − 1.96) ≈ 0.516.
        let xs: Vec<f64> = (0..2000)
            .map(|i| if i % 2 == 0 { -0.1 } else { 0.1 })
            .collect();
        let p = Power::of(&xs, 0.2);
        let se = p.se.unwrap();
        assert!((se - 0.1).abs() < 1e-4, "{se}");
        assert!((p.mde.unwrap() - 0.28016).abs() < 1e-3);
        assert_eq!(p.reading, "underpowered");
        assert!((p.power_at_min_effect.unwrap() - 0.516).abs() < 1e-3);
        let p = Power::of(&xs, 0.3);
        assert_eq!(p.reading, "powered");
        assert_eq!(Power::of(&[1.0], 0.2).reading, "unknown");
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-15);
        assert!((normal_cdf(Z_975) - 0.975).abs() < 1e-9);
    }
}
