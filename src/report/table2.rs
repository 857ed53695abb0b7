//! Table 2: per (vocabulary, head) Learning Progress, BDI and Robustness, ranked over the
//! vocabularies, beside Co and Flx, and compared with the paper's ranks (docs/report.md).

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::facts::GridFacts;
use super::stats::{kendall, quantile, ranks_ascending, ranks_by, ranks_descending, spearman};
use crate::robot::Head;
use crate::robustness::Tally;

/// The columns, in the paper's order.
pub const COLUMNS: [&str; 11] = [
    "Co", "Flx", "LP_O", "LP_V", "LP_R", "BDI_O", "BDI_V", "BDI_R", "Rob_O", "Rob_V", "Rob_R",
];

/// The paper's Table 2 (ranks), rows V1..V6 in `COLUMNS` order.
pub const PAPER: [(&str, [usize; 11]); 6] = [
    ("V1", [1, 4, 6, 3, 1, 5, 4, 4, 4, 5, 5]),
    ("V2", [2, 4, 2, 2, 2, 2, 2, 2, 2, 2, 2]),
    ("V3", [5, 4, 5, 4, 4, 6, 6, 6, 6, 4, 4]),
    ("V4", [3, 1, 4, 5, 5, 3, 5, 3, 6, 6, 6]),
    ("V5", [4, 2, 1, 1, 3, 1, 1, 1, 1, 1, 1]),
    ("V6", [6, 3, 3, 6, 6, 4, 3, 5, 3, 3, 3]),
];

/// Bootstrap replicates of the rank-stability analysis.
pub const BOOTSTRAP_REPLICATES: usize = 1000;
/// Its generator's seed: fixed, so the report is a pure function of the results.
pub const BOOTSTRAP_SEED: u64 = 20_050_401;

/// The column letter of a head.
pub fn head_letter(head: Head) -> &'static str {
    match head {
        Head::Original => "O",
        Head::Vertical => "V",
        Head::Round => "R",
    }
}

/// Learning Progress of one (vocabulary, head): smaller `mean_episodes_to_full_success` is
/// better, then the larger success AUC (`LearningResult::rank_key`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LearningValue {
    pub mean_episodes_to_full_success: f64,
    pub auc: f64,
    /// Seeds whose greedy policy solved every initial position within the episodes.
    pub seeds_full_success: usize,
    pub seeds: usize,
    /// Per seed: episodes before full success (`None`: never), and its training success rate.
    #[serde(skip)]
    pub per_seed: Vec<(Option<usize>, f64)>,
    #[serde(skip)]
    pub episodes: usize,
}

impl LearningValue {
    /// Seeds whose greedy policy solved every initial position within `episodes`.
    pub fn seeds_within(&self, episodes: usize) -> usize {
        self.per_seed
            .iter()
            .filter(|(e, _)| e.is_some_and(|e| e <= episodes))
            .count()
    }

    fn key(&self) -> (f64, f64) {
        (self.mean_episodes_to_full_success, -self.auc)
    }

    /// The value of a resample of the seeds (indices into `per_seed`).
    fn resampled(&self, picks: &[usize]) -> (f64, f64) {
        let n = picks.len() as f64;
        let never = (self.episodes + 1) as f64;
        let mean = picks
            .iter()
            .map(|&i| self.per_seed[i].0.map_or(never, |e| e as f64))
            .sum::<f64>()
            / n;
        let auc = picks.iter().map(|&i| self.per_seed[i].1).sum::<f64>() / n;
        (mean, -auc)
    }
}

/// Robustness of one (vocabulary, head): the flat solutions replayed on the slopes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessValue {
    /// succeeded / tried over every slope ground; `None` with no flat solutions to replay.
    pub share: Option<f64>,
    pub succeeded: u64,
    pub tried: u64,
    pub per_ground: BTreeMap<String, Tally>,
}

/// Everything behind one vocabulary's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowValues {
    pub co: f64,
    pub flx: f64,
    pub lp: BTreeMap<String, LearningValue>,
    pub bdi: BTreeMap<String, f64>,
    pub robustness: BTreeMap<String, RobustnessValue>,
}

/// How often each rank came out in the bootstrap, per vocabulary and column.
pub type RankFrequencies = BTreeMap<String, BTreeMap<String, BTreeMap<usize, f64>>>;

/// Spearman's ρ of a column over the bootstrap replicates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RhoInterval {
    pub median: Option<f64>,
    pub low_2_5: Option<f64>,
    pub high_97_5: Option<f64>,
    /// Replicates in which ρ was defined (a constant column has none).
    pub defined: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankStability {
    pub method: String,
    pub replicates: usize,
    pub seed: u64,
    pub rank_frequencies: RankFrequencies,
    pub spearman: BTreeMap<String, RhoInterval>,
}

/// The table: ranks, values, correlations, stability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table2 {
    pub columns: Vec<String>,
    pub vocabularies: Vec<String>,
    pub heads: Vec<Head>,
    /// Our ranks; a column whose values are all missing is left out of a row.
    pub ours: BTreeMap<String, BTreeMap<String, usize>>,
    pub paper: BTreeMap<String, BTreeMap<String, usize>>,
    pub values: BTreeMap<String, RowValues>,
    /// Per column, ours against the paper's over the vocabularies both have.
    pub spearman: BTreeMap<String, Option<f64>>,
    pub kendall: BTreeMap<String, Option<f64>>,
    /// Cells (vocabulary, column) where our rank equals the paper's, of those compared.
    pub equal_ranks: (usize, usize),
    pub rank_stability: RankStability,
}

/// The paper's ranks as maps.
pub fn paper_ranks() -> BTreeMap<String, BTreeMap<String, usize>> {
    PAPER
        .iter()
        .map(|(v, r)| {
            let row = COLUMNS
                .iter()
                .zip(r)
                .map(|(c, r)| (c.to_string(), *r))
                .collect();
            (v.to_string(), row)
        })
        .collect()
}

/// The values behind a grid's Table 2.
pub fn values(results: &GridFacts) -> BTreeMap<String, RowValues> {
    let mut rows = BTreeMap::new();
    for v in &results.vocabularies {
        let any_cell = results.cells_of(v).next();
        let (co, flx) = any_cell.map_or((f64::NAN, f64::NAN), |c| (c.co, c.flx));
        let mut row = RowValues {
            co,
            flx,
            lp: BTreeMap::new(),
            bdi: BTreeMap::new(),
            robustness: BTreeMap::new(),
        };
        for &head in &results.heads {
            let letter = head_letter(head).to_owned();
            if let Some(flat) = results.flat_cell(v, head) {
                row.bdi.insert(letter.clone(), flat.bdi);
                if let Some(l) = &flat.learning {
                    row.lp.insert(letter.clone(), l.clone());
                }
            }
            let mut per_ground = BTreeMap::new();
            let mut total = Tally::default();
            for ground in results.grounds.iter().filter(|g| !g.is_flat()) {
                if let Some(c) = results.cell(v, head, ground)
                    && let Some(t) = c.robustness
                {
                    per_ground.insert(ground.name(), t);
                    total.merge(t);
                }
            }
            if !per_ground.is_empty() {
                row.robustness.insert(
                    letter,
                    RobustnessValue {
                        share: total.share(),
                        succeeded: total.succeeded,
                        tried: total.tried,
                        per_ground,
                    },
                );
            }
        }
        rows.insert(v.clone(), row);
    }
    rows
}

/// One column's raw values over the vocabularies, ready for ranking.
enum ColumnValues {
    Ascending(Vec<Option<f64>>),
    Descending(Vec<Option<f64>>),
    Learning(Vec<Option<(f64, f64)>>),
}

impl ColumnValues {
    fn ranks(&self) -> Vec<usize> {
        match self {
            ColumnValues::Ascending(v) => ranks_ascending(v),
            ColumnValues::Descending(v) => ranks_descending(v),
            ColumnValues::Learning(v) => ranks_by(v, |a, b| a < b),
        }
    }
    fn present(&self) -> Vec<bool> {
        match self {
            ColumnValues::Ascending(v) | ColumnValues::Descending(v) => {
                v.iter().map(Option::is_some).collect()
            }
            ColumnValues::Learning(v) => v.iter().map(Option::is_some).collect(),
        }
    }
}

/// A resampling of the data behind the emergent columns (None: the data as it is).
struct Resample<'a> {
    /// Per (vocabulary, head letter): indices of the learning seeds drawn.
    seeds: &'a BTreeMap<(String, String), Vec<usize>>,
    /// Per head letter: the slope grounds drawn (the same draw for every vocabulary, so the
    /// vocabularies are compared on the same grounds).
    grounds: &'a BTreeMap<String, Vec<String>>,
}

fn column(
    results: &GridFacts,
    rows: &BTreeMap<String, RowValues>,
    name: &str,
    resample: Option<&Resample<'_>>,
) -> ColumnValues {
    let vocabularies = &results.vocabularies;
    let (kind, letter) = name.split_once('_').unwrap_or((name, ""));
    match kind {
        "Co" => ColumnValues::Ascending(vocabularies.iter().map(|v| Some(rows[v].co)).collect()),
        "Flx" => ColumnValues::Ascending(vocabularies.iter().map(|v| Some(rows[v].flx)).collect()),
        "LP" => ColumnValues::Learning(
            vocabularies
                .iter()
                .map(|v| {
                    let lp = rows[v].lp.get(letter)?;
                    Some(match resample {
                        Some(r) => lp.resampled(&r.seeds[&(v.clone(), letter.to_owned())]),
                        None => lp.key(),
                    })
                })
                .collect(),
        ),
        "BDI" => ColumnValues::Descending(
            vocabularies
                .iter()
                .map(|v| rows[v].bdi.get(letter).copied())
                .collect(),
        ),
        _ => ColumnValues::Descending(
            vocabularies
                .iter()
                .map(|v| {
                    let rob = rows[v].robustness.get(letter)?;
                    match resample {
                        None => Some(rob.share.unwrap_or(0.0)),
                        Some(r) => {
                            let mut t = Tally::default();
                            for g in &r.grounds[letter] {
                                if let Some(x) = rob.per_ground.get(g) {
                                    t.merge(*x);
                                }
                            }
                            Some(t.share().unwrap_or(0.0))
                        }
                    }
                })
                .collect(),
        ),
    }
}

/// Ranks of every column (only columns with at least one value), per vocabulary.
fn rank_table(
    results: &GridFacts,
    rows: &BTreeMap<String, RowValues>,
    resample: Option<&Resample<'_>>,
) -> BTreeMap<String, BTreeMap<String, usize>> {
    let mut ours: BTreeMap<String, BTreeMap<String, usize>> = results
        .vocabularies
        .iter()
        .map(|v| (v.clone(), BTreeMap::new()))
        .collect();
    for name in COLUMNS {
        let col = column(results, rows, name, resample);
        let present = col.present();
        if !present.iter().any(|p| *p) {
            continue;
        }
        for ((v, rank), present) in results.vocabularies.iter().zip(col.ranks()).zip(present) {
            if present {
                ours.get_mut(v).expect("row").insert(name.to_owned(), rank);
            }
        }
    }
    ours
}

/// ρ and τ of one column, ours against the paper's, over the vocabularies both rank.
fn correlations(
    ours: &BTreeMap<String, BTreeMap<String, usize>>,
    paper: &BTreeMap<String, BTreeMap<String, usize>>,
    name: &str,
) -> (Option<f64>, Option<f64>) {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (v, row) in ours {
        if let (Some(a), Some(b)) = (row.get(name), paper.get(v).and_then(|p| p.get(name))) {
            x.push(*a as f64);
            y.push(*b as f64);
        }
    }
    (spearman(&x, &y), kendall(&x, &y))
}

/// Table 2's values, our ranks and ρ per column, without τ and the bootstrap: what an analysis
/// that only re-ranks needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranked {
    pub values: BTreeMap<String, RowValues>,
    pub ours: BTreeMap<String, BTreeMap<String, usize>>,
    pub spearman: BTreeMap<String, Option<f64>>,
}

pub fn ranked(results: &GridFacts) -> Ranked {
    let values = values(results);
    let ours = rank_table(results, &values, None);
    let paper = paper_ranks();
    let spearman = COLUMNS
        .iter()
        .map(|name| (name.to_string(), correlations(&ours, &paper, name).0))
        .collect();
    Ranked {
        values,
        ours,
        spearman,
    }
}

impl Ranked {
    /// The same view of a built table.
    pub fn of(table: &Table2) -> Ranked {
        Ranked {
            values: table.values.clone(),
            ours: table.ours.clone(),
            spearman: table.spearman.clone(),
        }
    }
}

/// Builds the table from a grid's results.
pub fn table2(results: &GridFacts) -> Table2 {
    let Ranked {
        values: rows,
        ours,
        spearman: spearman_by,
    } = ranked(results);
    let paper = paper_ranks();
    let mut kendall_by = BTreeMap::new();
    let mut equal = (0, 0);
    for name in COLUMNS {
        kendall_by.insert(name.to_owned(), correlations(&ours, &paper, name).1);
        for (v, row) in &ours {
            if let (Some(a), Some(b)) = (row.get(name), paper.get(v).and_then(|p| p.get(name))) {
                equal.1 += 1;
                equal.0 += usize::from(a == b);
            }
        }
    }
    let rank_stability = rank_stability(results, &rows, &paper);
    Table2 {
        columns: COLUMNS.iter().map(|c| c.to_string()).collect(),
        vocabularies: results.vocabularies.clone(),
        heads: results.heads.clone(),
        ours,
        paper,
        values: rows,
        spearman: spearman_by,
        kendall: kendall_by,
        equal_ranks: equal,
        rank_stability,
    }
}

/// The bootstrap of docs/report.md: each replicate draws, with replacement, the learning seeds
/// of every (vocabulary, head) and the slope grounds of every head, and ranks again.
fn rank_stability(
    results: &GridFacts,
    rows: &BTreeMap<String, RowValues>,
    paper: &BTreeMap<String, BTreeMap<String, usize>>,
) -> RankStability {
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    let slopes: Vec<String> = results
        .grounds
        .iter()
        .filter(|g| !g.is_flat())
        .map(|g| g.name())
        .collect();
    let mut counts: BTreeMap<String, BTreeMap<String, BTreeMap<usize, usize>>> = BTreeMap::new();
    let mut rhos: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for _ in 0..BOOTSTRAP_REPLICATES {
        let mut seeds = BTreeMap::new();
        for (v, row) in rows {
            for (letter, lp) in &row.lp {
                let n = lp.per_seed.len();
                let picks = (0..n).map(|_| rng.random_range(0..n)).collect();
                seeds.insert((v.clone(), letter.clone()), picks);
            }
        }
        let mut grounds = BTreeMap::new();
        for &head in &results.heads {
            let picks = if slopes.is_empty() {
                Vec::new()
            } else {
                (0..slopes.len())
                    .map(|_| slopes[rng.random_range(0..slopes.len())].clone())
                    .collect()
            };
            grounds.insert(head_letter(head).to_owned(), picks);
        }
        let resample = Resample {
            seeds: &seeds,
            grounds: &grounds,
        };
        let ranks = rank_table(results, rows, Some(&resample));
        for (v, row) in &ranks {
            for (c, r) in row {
                *counts
                    .entry(v.clone())
                    .or_default()
                    .entry(c.clone())
                    .or_default()
                    .entry(*r)
                    .or_default() += 1;
            }
        }
        for name in COLUMNS {
            if let (Some(rho), _) = correlations(&ranks, paper, name) {
                rhos.entry(name.to_owned()).or_default().push(rho);
            }
        }
    }
    let b = BOOTSTRAP_REPLICATES as f64;
    let rank_frequencies = counts
        .into_iter()
        .map(|(v, cols)| {
            let cols = cols
                .into_iter()
                .map(|(c, hist)| {
                    (
                        c,
                        hist.into_iter().map(|(r, n)| (r, n as f64 / b)).collect(),
                    )
                })
                .collect();
            (v, cols)
        })
        .collect();
    let spearman = COLUMNS
        .iter()
        .map(|c| {
            let r = rhos.get(*c).map(Vec::as_slice).unwrap_or(&[]);
            (
                c.to_string(),
                RhoInterval {
                    median: quantile(r, 0.5),
                    low_2_5: quantile(r, 0.025),
                    high_97_5: quantile(r, 0.975),
                    defined: r.len(),
                },
            )
        })
        .collect();
    RankStability {
        method: "bootstrap: per replicate, the learning seeds of every (vocabulary, head) and \
                 the slope grounds of every head (each with its own knockdown-made initial \
                 states) drawn with replacement; Co, Flx and BDI (one canonical initial state \
                 per class) do not vary under it"
            .into(),
        replicates: BOOTSTRAP_REPLICATES,
        seed: BOOTSTRAP_SEED,
        rank_frequencies,
        spearman,
    }
}
