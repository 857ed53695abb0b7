//! BDI ranks over knockdown seeds (docs/report.md, "BDI over knockdown seeds"): the grid's BDI
//! rests on one canonical initial state per (head, class), made by the knockdown from the
//! experiment seed. Runs of the same flat cells with other seeds (`runner
//! experiments/knockdown_seeds.yaml --seed N`) give other initial states; ranking BDI again in
//! each says how much the BDI columns owe to the one state the grid happened to draw.

use std::collections::BTreeMap;

use serde::Serialize;

use super::stats::quantile;
use super::table2::{Ranked, Table2, head_letter, ranked};
use super::{GridResults, ReportError, read_error};

/// The configuration sections that must agree between the grid and a seed run: everything that
/// decides a flat cell's search and BDI except the seed.
const SAME_SECTIONS: [&str; 7] = [
    "search",
    "criteria",
    "knockdown",
    "servo",
    "gait",
    "vocabularies",
    "physics",
];

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnockdownSeeds {
    pub method: String,
    /// The grid's seed first, then each seed run's, in the order given.
    pub seeds: Vec<u64>,
    /// Per BDI column (`BDI_O`, …) and vocabulary: the BDI under each seed (`None`: missing).
    pub bdi: BTreeMap<String, BTreeMap<String, Vec<Option<f64>>>>,
    /// Per column and vocabulary: the rank under each seed (`None`: not ranked).
    pub ranks: BTreeMap<String, BTreeMap<String, Vec<Option<usize>>>>,
    /// Per column and vocabulary: how often each rank came out, over the seeds that ranked it.
    pub rank_frequencies: BTreeMap<String, BTreeMap<String, BTreeMap<usize, f64>>>,
    /// Per column: Spearman's ρ against the paper under each seed.
    pub spearman: BTreeMap<String, Vec<Option<f64>>>,
    pub spearman_median: BTreeMap<String, Option<f64>>,
    /// Per column: in how many seeds each vocabulary kept the grid's own rank (seed 1's), as a
    /// share of (vocabulary, other seed) pairs.
    pub same_rank_as_grid: BTreeMap<String, Option<f64>>,
}

/// A configuration section as far as it decides a flat cell's search and BDI: the search's
/// `sensitivity` (whether solutions are also replayed at half the timestep) does not.
fn deciding(config: &serde_json::Value, section: &str) -> serde_json::Value {
    let mut value = config[section].clone();
    if section == "search"
        && let Some(search) = value.as_object_mut()
    {
        search.remove("sensitivity");
    }
    value
}

/// Checks that `run` is the grid's flat search under another seed.
fn check_compatible(grid: &GridResults, run: &GridResults) -> Result<(), ReportError> {
    let meta = run.dir.join("experiment.json");
    for section in SAME_SECTIONS {
        if deciding(&grid.experiment.config, section) != deciding(&run.experiment.config, section) {
            return Err(read_error(
                &meta,
                format!(
                    "its `{section}` differs from {}'s; a seed run must be the same experiment \
                     with only the seed changed (runner experiments/knockdown_seeds.yaml --seed N)",
                    grid.dir.display()
                ),
            ));
        }
    }
    if run.vocabularies != grid.vocabularies || run.heads != grid.heads {
        return Err(read_error(
            &meta,
            format!(
                "its vocabularies or heads differ from {}'s",
                grid.dir.display()
            ),
        ));
    }
    Ok(())
}

fn seed_of(results: &GridResults) -> Result<u64, ReportError> {
    results.experiment.config["seed"].as_u64().ok_or_else(|| {
        read_error(
            &results.dir.join("experiment.json"),
            "config.seed is not a number",
        )
    })
}

/// BDI ranks of the grid (its own table) and of every seed run. Errors name the run that does
/// not fit: another configuration, a seed used twice.
pub fn knockdown_seeds(
    grid: &GridResults,
    grid_table: &Table2,
    runs: &[GridResults],
) -> Result<KnockdownSeeds, ReportError> {
    let mut seeds = vec![seed_of(grid)?];
    let mut tables = vec![Ranked::of(grid_table)];
    for run in runs {
        check_compatible(grid, run)?;
        let seed = seed_of(run)?;
        if seeds.contains(&seed) {
            return Err(read_error(
                &run.dir.join("experiment.json"),
                format!("seed {seed} is already in the analysis; give each seed once"),
            ));
        }
        seeds.push(seed);
        tables.push(ranked(&super::facts::GridFacts::of(run)));
    }
    let columns: Vec<String> = grid
        .heads
        .iter()
        .map(|&h| format!("BDI_{}", head_letter(h)))
        .collect();
    let per_seed: Vec<BTreeMap<String, SeedColumn>> = tables
        .iter()
        .map(|t| {
            columns
                .iter()
                .map(|column| {
                    let letter = &column["BDI_".len()..];
                    let entries = grid
                        .vocabularies
                        .iter()
                        .map(|v| {
                            let value = t.values.get(v).and_then(|r| r.bdi.get(letter).copied());
                            let rank = t.ours.get(v).and_then(|r| r.get(column).copied());
                            (v.clone(), (value, rank))
                        })
                        .collect();
                    let rho = t.spearman.get(column).copied().flatten();
                    (column.clone(), SeedColumn { entries, rho })
                })
                .collect()
        })
        .collect();
    Ok(summarise(seeds, &columns, &grid.vocabularies, &per_seed))
}

/// One seed's BDI column: per vocabulary its value and rank, and ρ against the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedColumn {
    pub entries: BTreeMap<String, (Option<f64>, Option<usize>)>,
    pub rho: Option<f64>,
}

/// Collects the per-seed columns (the grid's seed first) into the analysis.
pub fn summarise(
    seeds: Vec<u64>,
    columns: &[String],
    vocabularies: &[String],
    per_seed: &[BTreeMap<String, SeedColumn>],
) -> KnockdownSeeds {
    let mut out = KnockdownSeeds {
        method: "the grid's flat searches repeated with other experiment seeds (other canonical \
                 initial states from the knockdown, same vocabularies, search and criteria); BDI \
                 ranked per seed exactly as in Table 2"
            .into(),
        seeds,
        bdi: BTreeMap::new(),
        ranks: BTreeMap::new(),
        rank_frequencies: BTreeMap::new(),
        spearman: BTreeMap::new(),
        spearman_median: BTreeMap::new(),
        same_rank_as_grid: BTreeMap::new(),
    };
    for column in columns {
        let entry = |seed: &BTreeMap<String, SeedColumn>, v: &str| {
            seed.get(column)
                .and_then(|c| c.entries.get(v).copied())
                .unwrap_or((None, None))
        };
        let (mut values, mut ranks, mut frequencies) =
            (BTreeMap::new(), BTreeMap::new(), BTreeMap::new());
        let (mut same, mut compared) = (0usize, 0usize);
        for v in vocabularies {
            let per_seed_value: Vec<Option<f64>> = per_seed.iter().map(|s| entry(s, v).0).collect();
            let per_seed_rank: Vec<Option<usize>> =
                per_seed.iter().map(|s| entry(s, v).1).collect();
            let ranked: Vec<usize> = per_seed_rank.iter().flatten().copied().collect();
            let mut hist: BTreeMap<usize, f64> = BTreeMap::new();
            for r in &ranked {
                *hist.entry(*r).or_default() += 1.0 / ranked.len() as f64;
            }
            if let Some(Some(own)) = per_seed_rank.first() {
                for r in per_seed_rank[1..].iter().flatten() {
                    compared += 1;
                    same += usize::from(r == own);
                }
            }
            values.insert(v.clone(), per_seed_value);
            ranks.insert(v.clone(), per_seed_rank);
            frequencies.insert(v.clone(), hist);
        }
        let rhos: Vec<Option<f64>> = per_seed
            .iter()
            .map(|s| s.get(column).and_then(|c| c.rho))
            .collect();
        let defined: Vec<f64> = rhos.iter().flatten().copied().collect();
        out.bdi.insert(column.clone(), values);
        out.ranks.insert(column.clone(), ranks);
        out.rank_frequencies.insert(column.clone(), frequencies);
        out.spearman_median
            .insert(column.clone(), quantile(&defined, 0.5));
        out.spearman.insert(column.clone(), rhos);
        out.same_rank_as_grid.insert(
            column.clone(),
            (compared > 0).then(|| same as f64 / compared as f64),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::stats::ranks_descending;

    /// docs/report.md's worked example: A 20, B 10 under seed 1; A 12, B 15 under seed 2.
    #[test]
    fn worked_example() {
        let vocabularies = vec!["A".to_owned(), "B".to_owned()];
        let seed = |bdi: [f64; 2]| {
            let ranks = ranks_descending(&[Some(bdi[0]), Some(bdi[1])]);
            let entries = vocabularies
                .iter()
                .zip(bdi.iter().zip(ranks))
                .map(|(v, (b, r))| (v.clone(), (Some(*b), Some(r))))
                .collect();
            BTreeMap::from([("BDI_O".to_owned(), SeedColumn { entries, rho: None })])
        };
        let k = summarise(
            vec![1, 2],
            &["BDI_O".to_owned()],
            &vocabularies,
            &[seed([20.0, 10.0]), seed([12.0, 15.0])],
        );
        assert_eq!(k.ranks["BDI_O"]["A"], vec![Some(1), Some(2)]);
        assert_eq!(k.ranks["BDI_O"]["B"], vec![Some(2), Some(1)]);
        let half = BTreeMap::from([(1, 0.5), (2, 0.5)]);
        assert_eq!(k.rank_frequencies["BDI_O"]["A"], half);
        assert_eq!(k.rank_frequencies["BDI_O"]["B"], half);
        assert_eq!(k.same_rank_as_grid["BDI_O"], Some(0.0));
        assert_eq!(k.bdi["BDI_O"]["B"], vec![Some(10.0), Some(15.0)]);
        assert_eq!(k.spearman_median["BDI_O"], None);
    }
}
