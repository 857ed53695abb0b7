//! The seeds pilot of the ensemble (docs/ensemble.md, §3): whether 5 learning seeds rank the
//! paper's six vocabularies as 10 do, decided from the committed full grid without new
//! simulation. The rule was fixed before it was computed; this is its one implementation.

use serde::Serialize;

use super::GridResults;
use super::stats::spearman;
use crate::learning::LearningResult;
use crate::robot::Head;

/// The vocabularies and heads the pilot ranks.
pub const VOCABULARIES: [&str; 6] = ["V1", "V2", "V3", "V4", "V5", "V6"];
pub const HEADS: [Head; 3] = [Head::Original, Head::Vertical, Head::Round];
/// ρ at or above this for every head: 5 seeds.
pub const THRESHOLD: f64 = 0.9;

/// One head's comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadPilot {
    pub head: Head,
    /// Per vocabulary (in [`VOCABULARIES`] order): the LP key (mean episodes to full success,
    /// −mean training success rate) over seeds 0–4 and over seeds 0–9.
    pub keys_5: Vec<(f64, f64)>,
    pub keys_10: Vec<(f64, f64)>,
    /// Average ranks of those keys (1 = best).
    pub ranks_5: Vec<f64>,
    pub ranks_10: Vec<f64>,
    /// Spearman's ρ of the two rankings; `None` when one is constant (counts as failing).
    pub rho: Option<f64>,
}

/// The pilot's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedsPilot {
    pub heads: Vec<HeadPilot>,
    /// 5 when every head's ρ ≥ [`THRESHOLD`], else 10.
    pub seeds: usize,
}

/// Runs the pilot on a results folder holding V1–V6's flat cells with 10 learning seeds.
pub fn seeds_pilot(results: &GridResults) -> Result<SeedsPilot, String> {
    let mut heads = Vec::new();
    for head in HEADS {
        let mut keys_5 = Vec::new();
        let mut keys_10 = Vec::new();
        for v in VOCABULARIES {
            let learning = results
                .flat_cell(v, head)
                .and_then(|c| c.learning.as_ref())
                .ok_or_else(|| format!("{v}_{head}_flat: no learning result in the folder"))?;
            let [k5, k10] = [5, 10].map(|n| lp_key(learning, n));
            keys_5.push(k5.map_err(|e| format!("{v}_{head}_flat: {e}"))?);
            keys_10.push(k10.map_err(|e| format!("{v}_{head}_flat: {e}"))?);
        }
        let ranks_5 = key_ranks(&keys_5);
        let ranks_10 = key_ranks(&keys_10);
        let rho = spearman(&ranks_5, &ranks_10);
        heads.push(HeadPilot {
            head,
            keys_5,
            keys_10,
            ranks_5,
            ranks_10,
            rho,
        });
    }
    let passes = heads.iter().all(|h| h.rho.is_some_and(|r| r >= THRESHOLD));
    Ok(SeedsPilot {
        heads,
        seeds: if passes { 5 } else { 10 },
    })
}

/// The LP key over seeds 0..n: (mean e, −mean rate), e = episodes to full success or
/// episodes + 1 when never, rate = the share of successful training episodes.
fn lp_key(learning: &LearningResult, n: usize) -> Result<(f64, f64), String> {
    let mut runs: Vec<_> = learning.runs.iter().collect();
    runs.sort_by_key(|r| r.seed_index);
    if runs.len() < n
        || runs
            .iter()
            .take(n)
            .enumerate()
            .any(|(i, r)| r.seed_index != i)
    {
        return Err(format!("needs seeds 0–{}, has {} runs", n - 1, runs.len()));
    }
    let never = (learning.episodes + 1) as f64;
    let (mut e, mut rate) = (0.0, 0.0);
    for run in &runs[..n] {
        e += run.episodes_to_full_success.map_or(never, |k| k as f64);
        let successes = run.success.iter().filter(|&&s| s).count();
        rate += successes as f64 / run.success.len().max(1) as f64;
    }
    Ok((e / n as f64, -rate / n as f64))
}

/// Ranks of lexicographic keys, smaller is better, equal keys sharing the average rank.
fn key_ranks(keys: &[(f64, f64)]) -> Vec<f64> {
    // Position of each key among the distinct keys, as a number spearman can rank.
    let mut distinct = keys.to_vec();
    distinct.sort_by(|a, b| a.partial_cmp(b).expect("finite keys"));
    distinct.dedup();
    let position: Vec<f64> = keys
        .iter()
        .map(|k| distinct.iter().position(|d| d == k).expect("listed") as f64)
        .collect();
    super::stats::average_ranks(&position)
}

#[cfg(test)]
mod tests {
    use super::*;

    type Keys = Vec<(f64, f64)>;

    /// (keys, expected average ranks)
    #[test]
    fn keys_rank_lexicographically_with_shared_ties() {
        let cases: Vec<(Keys, Vec<f64>)> = vec![
            (
                vec![(3.0, 0.0), (1.0, 0.0), (2.0, 0.0)],
                vec![3.0, 1.0, 2.0],
            ),
            // Equal mean episodes: the higher success rate (more negative) is better.
            (
                vec![(5.0, -0.5), (5.0, -0.9), (1.0, 0.0)],
                vec![3.0, 2.0, 1.0],
            ),
            (
                vec![(5.0, -0.5), (5.0, -0.5), (1.0, 0.0)],
                vec![2.5, 2.5, 1.0],
            ),
        ];
        for (keys, expected) in cases {
            assert_eq!(key_ranks(&keys), expected, "{keys:?}");
        }
    }
}
