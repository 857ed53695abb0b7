//! The physics multiverse's report (docs/physics.md): per variant ([`variant`]) Table 2's ranks,
//! validity, claims and knockdown classes; over the valid variants Kendall's W and the verdict
//! per column, the share agreeing with the paper, whether the paper's ranks lie within the
//! variants' span, each parameter's influence and the pre-registered headline; written as
//! physics.json, physics.md ([`markdown`]) and plots ([`plots`]).

pub mod markdown;
pub mod plots;
pub mod variant;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::ensemble::null::{EMERGENT, paper_column};
use super::stats::spearman;
use super::{ReportError, read_error};

pub use variant::{
    GAIT_SECONDS, KnockdownShares, MIN_GAIT_SPEED, VariantResult, paper_classes, variant,
};

/// Version of physics.json's layout.
pub const PHYSICS_FORMAT: &str = "physics-report/1";

/// A column's W at or above which its ranking is *stable* under the physics, and at or above
/// which *moderately stable* (docs/physics.md, "Verdicts").
pub const STABLE_W: f64 = 0.7;
pub const MODERATE_W: f64 = 0.5;
/// An influence below this at both levels is *negligible*.
pub const NEGLIGIBLE_INFLUENCE: f64 = 0.1;

/// Kendall's coefficient of concordance of `rankings` (each ranks the same items, ties as
/// shared ranks), corrected for ties; `None` with fewer than two rankings or items, or when
/// every ranking is all ties.
pub fn kendall_w(rankings: &[Vec<f64>]) -> Option<f64> {
    let m = rankings.len() as f64;
    let n = rankings.first()?.len();
    if rankings.len() < 2 || n < 2 || rankings.iter().any(|r| r.len() != n) {
        return None;
    }
    // Average ranks, so shared ranks of any convention become midranks.
    let ranked: Vec<Vec<f64>> = rankings
        .iter()
        .map(|r| super::stats::average_ranks(r))
        .collect();
    let sums: Vec<f64> = (0..n).map(|i| ranked.iter().map(|r| r[i]).sum()).collect();
    let mean = sums.iter().sum::<f64>() / n as f64;
    let s: f64 = sums.iter().map(|r| (r - mean).powi(2)).sum();
    let ties: f64 = ranked
        .iter()
        .map(|r| {
            let mut counts: BTreeMap<u64, f64> = BTreeMap::new();
            for v in r {
                *counts.entry(v.to_bits()).or_default() += 1.0;
            }
            counts.values().map(|t| t.powi(3) - t).sum::<f64>()
        })
        .sum();
    let n = n as f64;
    let denominator = m * m * (n.powi(3) - n) - m * ties;
    (denominator > 0.0).then(|| 12.0 * s / denominator)
}

/// The pre-registered headline: "within reach", "out of reach" or "partly".
pub fn headline(best_mean_rho: Option<f64>) -> &'static str {
    match best_mean_rho {
        Some(r) if r >= 0.5 => "within reach",
        Some(r) if r < 0.3 => "out of reach",
        Some(_) => "partly",
        None => "no valid variant",
    }
}

/// One parameter's influence: per level, the mean over the emergent columns of 1 − ρ of the
/// variant's ranks with the baseline's (0: the same ranking; 1: unrelated; 2: reversed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Influence {
    pub parameter: String,
    pub low: Option<f64>,
    pub high: Option<f64>,
    /// Whether each level's variant is valid (an invalid level is shown, never named among
    /// the most influential).
    pub low_valid: bool,
    pub high_valid: bool,
    /// Per column, 1 − ρ at (low, high).
    pub per_column: BTreeMap<String, (Option<f64>, Option<f64>)>,
    /// Both levels below [`NEGLIGIBLE_INFLUENCE`].
    pub negligible: bool,
}

impl Influence {
    /// The larger of the valid levels' influences.
    pub fn valid_max(&self) -> Option<f64> {
        [(self.low, self.low_valid), (self.high, self.high_valid)]
            .into_iter()
            .filter_map(|(x, valid)| x.filter(|_| valid))
            .reduce(f64::max)
    }
}

/// The report over a baseline and its variants.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicsDocument {
    pub format: &'static str,
    pub baseline: VariantResult,
    pub variants: Vec<VariantResult>,
    /// Per column, over the valid variants and the baseline.
    pub kendall_w: BTreeMap<String, Option<f64>>,
    /// Per column, `stable`, `moderately stable` or `physics-sensitive` by its W.
    pub column_verdicts: BTreeMap<String, &'static str>,
    /// Per column, the share of valid variants whose ρ with the paper is ≥ 0.5.
    pub share_agreeing: BTreeMap<String, Option<f64>>,
    /// Per column and vocabulary, whether the paper's rank lies within the ranks the valid
    /// variants and the baseline span.
    pub paper_within_range: BTreeMap<String, BTreeMap<String, bool>>,
    /// The one-factor parameters, most influential (valid levels) first.
    pub influence: Vec<Influence>,
    /// The parameters named as those the ranks depend on most: the (up to) three with the
    /// largest valid influence that is not negligible.
    pub most_influential: Vec<String>,
    /// The best valid variant's mean ρ with the paper, and its name.
    pub best: Option<(String, f64)>,
    pub headline: &'static str,
}

/// A column's verdict by its W (docs/physics.md).
pub fn column_verdict(w: Option<f64>) -> &'static str {
    match w {
        Some(w) if w >= STABLE_W => "stable",
        Some(w) if w >= MODERATE_W => "moderately stable",
        Some(_) => "physics-sensitive",
        None => "not measurable",
    }
}

fn as_f64(r: &[usize]) -> Vec<f64> {
    r.iter().map(|&x| x as f64).collect()
}

/// Builds the report from `baseline` and each `(name, folder)` variant.
pub fn build(
    baseline: &Path,
    variants: &[(String, PathBuf)],
) -> Result<PhysicsDocument, ReportError> {
    let base = variant("baseline", baseline)?;
    let mut variants: Vec<VariantResult> = variants
        .iter()
        .map(|(name, dir)| variant(name, dir))
        .collect::<Result<_, _>>()?;
    for v in &mut variants {
        v.rho_vs_baseline = EMERGENT
            .iter()
            .map(|c| {
                let rho = spearman(&as_f64(&v.columns[*c]), &as_f64(&base.columns[*c]));
                (c.to_string(), rho)
            })
            .collect();
    }
    let valid: Vec<&VariantResult> = variants.iter().filter(|v| v.invalid.is_empty()).collect();
    let mut kendall = BTreeMap::new();
    for column in EMERGENT {
        let rankings: Vec<Vec<f64>> = std::iter::once(&base)
            .chain(valid.iter().copied())
            .map(|v| as_f64(&v.columns[column]))
            .collect();
        kendall.insert(column.to_string(), kendall_w(&rankings));
    }
    let best = valid
        .iter()
        .filter_map(|v| v.mean_rho_vs_paper.map(|r| (v.name.clone(), r)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let (share_agreeing, paper_within_range) = spans(&base, &valid);
    let influence = influences(&variants);
    let most_influential = influence
        .iter()
        .filter(|i| i.valid_max().is_some_and(|m| m >= NEGLIGIBLE_INFLUENCE))
        .take(3)
        .map(|i| i.parameter.clone())
        .collect();
    Ok(PhysicsDocument {
        format: PHYSICS_FORMAT,
        headline: headline(best.as_ref().map(|b| b.1)),
        best,
        column_verdicts: kendall
            .iter()
            .map(|(c, w)| (c.clone(), column_verdict(*w)))
            .collect(),
        share_agreeing,
        paper_within_range,
        influence,
        most_influential,
        baseline: base,
        variants,
        kendall_w: kendall,
    })
}

/// Each one-factor parameter's influence, ordered by its valid maximum (largest first; ties
/// and parameters without a valid level by name).
fn influences(variants: &[VariantResult]) -> Vec<Influence> {
    let mut by_parameter: BTreeMap<&str, [Option<&VariantResult>; 2]> = BTreeMap::new();
    for v in variants {
        let (Some(p), Some(level)) = (&v.parameter, &v.level) else {
            continue;
        };
        let slot = usize::from(level == "high");
        by_parameter.entry(p.as_str()).or_default()[slot] = Some(v);
    }
    let one_minus = |v: Option<&VariantResult>, c: &str| {
        v.and_then(|v| v.rho_vs_baseline.get(c).copied().flatten())
            .map(|r| 1.0 - r)
    };
    let mean = |v: Option<&VariantResult>| {
        let xs: Vec<f64> = EMERGENT.iter().filter_map(|c| one_minus(v, c)).collect();
        (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
    };
    let mut out: Vec<Influence> = by_parameter
        .into_iter()
        .map(|(p, [low, high])| {
            let (l, h) = (mean(low), mean(high));
            Influence {
                parameter: p.to_owned(),
                low: l,
                high: h,
                low_valid: low.is_some_and(|v| v.valid),
                high_valid: high.is_some_and(|v| v.valid),
                per_column: EMERGENT
                    .iter()
                    .map(|c| (c.to_string(), (one_minus(low, c), one_minus(high, c))))
                    .collect(),
                negligible: [l, h]
                    .iter()
                    .all(|x| x.is_none_or(|x| x < NEGLIGIBLE_INFLUENCE)),
            }
        })
        .collect();
    out.sort_by(|a, b| {
        let key = |i: &Influence| i.valid_max().unwrap_or(f64::NEG_INFINITY);
        key(b)
            .total_cmp(&key(a))
            .then(a.parameter.cmp(&b.parameter))
    });
    out
}

/// Per column, the share of `valid` variants agreeing with the paper (ρ ≥ 0.5), and per
/// (column, vocabulary) whether the paper's rank is within the span of the valid variants'
/// and the baseline's ranks.
#[allow(clippy::type_complexity)]
fn spans(
    base: &VariantResult,
    valid: &[&VariantResult],
) -> (
    BTreeMap<String, Option<f64>>,
    BTreeMap<String, BTreeMap<String, bool>>,
) {
    let mut share = BTreeMap::new();
    let mut within = BTreeMap::new();
    for column in EMERGENT {
        let agreeing = valid
            .iter()
            .filter(|v| v.rho_vs_paper[column].is_some_and(|r| r >= 0.5))
            .count();
        let n = valid.len();
        share.insert(
            column.to_string(),
            (n > 0).then(|| agreeing as f64 / n as f64),
        );
        let paper = paper_column(column);
        let per_vocabulary = (0..6)
            .map(|i| {
                let ranks = std::iter::once(base)
                    .chain(valid.iter().copied())
                    .map(|v| v.columns[column][i] as f64);
                let (lo, hi) = ranks.fold((f64::MAX, f64::MIN), |(l, h), r| (l.min(r), h.max(r)));
                (format!("V{}", i + 1), lo <= paper[i] && paper[i] <= hi)
            })
            .collect();
        within.insert(column.to_string(), per_vocabulary);
    }
    (share, within)
}

/// The variants of `dir`: its subfolders holding an `experiment.json`, by name.
pub fn variant_folders(dir: &Path) -> Result<Vec<(String, PathBuf)>, ReportError> {
    let entries = std::fs::read_dir(dir).map_err(|e| read_error(dir, e))?;
    let mut out: Vec<(String, PathBuf)> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.join("experiment.json").is_file())
        .map(|p| {
            (
                p.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned(),
                p,
            )
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Writes (or with `check` compares) `dir/physics.json` and `dir/physics.md`, and (without
/// `check`) the plots in `dir/plots/`, from the variants under `dir` and the `baseline` folder; returns the files'
/// names, relative to `dir`.
pub fn write(dir: &Path, baseline: &Path, check: bool) -> Result<Vec<String>, ReportError> {
    let doc = build(baseline, &variant_folders(dir)?)?;
    let json = serde_json::to_string_pretty(&doc).expect("the report serialises") + "\n";
    let files = [
        ("physics.json", json.into_bytes()),
        ("physics.md", markdown::markdown(&doc).into_bytes()),
    ];
    // As for the ensemble, `--check` compares the data and the text; the plots are drawn from
    // physics.json alone.
    let plots = if check {
        Vec::new()
    } else {
        plots::write_all(&doc, &dir.join("plots"))?
    };
    for (name, bytes) in &files {
        let path = dir.join(name);
        if check {
            compare(&path, bytes)?;
        } else {
            crate::experiment::results::atomic_write(&path, bytes)
                .map_err(|e| read_error(&path, e))?;
        }
    }
    Ok(files
        .iter()
        .map(|(n, _)| n.to_string())
        .chain(plots.iter().map(|p| format!("plots/{p}")))
        .collect())
}

/// `--check`: the file at `path` holds exactly `bytes`.
fn compare(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let old = std::fs::read(path).unwrap_or_default();
    if old != bytes {
        return Err(read_error(
            path,
            "differs from the report rebuilt from the results",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kendall_w_worked_examples() {
        let r = |v: &[f64]| v.to_vec();
        // Raters in full agreement: 1; two raters in reverse order: 0.
        assert_eq!(kendall_w(&[r(&[1., 2., 3.]), r(&[1., 2., 3.])]), Some(1.0));
        assert_eq!(kendall_w(&[r(&[1., 2., 3.]), r(&[3., 2., 1.])]), Some(0.0));
        // Three raters of four items (a textbook case): sums 5, 6, 7, 12 → S = 29, W = 29/45.
        let w = kendall_w(&[
            r(&[1., 2., 3., 4.]),
            r(&[2., 1., 3., 4.]),
            r(&[2., 3., 1., 4.]),
        ]);
        assert!(
            (w.unwrap() - 12.0 * 29.0 / (9.0 * 60.0)).abs() < 1e-12,
            "{w:?}"
        );
        // Ties: shared ranks as the paper writes them ("4 4 4") count as midranks.
        let tied = kendall_w(&[r(&[1., 2., 2.]), r(&[1., 2., 2.])]);
        assert_eq!(tied, Some(1.0));
        assert_eq!(kendall_w(&[r(&[1., 2.])]), None);
    }

    /// A variant whose every column has ρ `rho` with the baseline.
    fn moved(name: &str, rho: Option<f64>, valid: bool) -> VariantResult {
        let (parameter, level) = name.rsplit_once('_').unwrap();
        VariantResult {
            name: name.into(),
            parameter: Some(parameter.into()),
            level: Some(level.into()),
            valid,
            invalid: if valid { vec![] } else { vec!["why".into()] },
            gait_body_lengths_per_s: 1.6,
            gait_fell: false,
            classes: BTreeMap::new(),
            knockdown_classes: BTreeMap::new(),
            table2: BTreeMap::new(),
            columns: BTreeMap::new(),
            rho_vs_paper: BTreeMap::new(),
            rho_vs_baseline: EMERGENT.iter().map(|c| (c.to_string(), rho)).collect(),
            mean_rho_vs_paper: None,
            equal_ranks: 0,
            claims: BTreeMap::new(),
        }
    }

    #[test]
    fn influence_is_one_minus_rho_ordered_by_the_valid_levels() {
        let variants = [
            moved("friction_low", Some(0.95), true),
            moved("friction_high", Some(0.5), true),
            // The largest influence, but its level is not valid: ordered by the valid one.
            moved("servo_kp_low", Some(-1.0), false),
            moved("servo_kp_high", Some(0.8), true),
            moved("armature_low", Some(0.97), true),
            moved("armature_high", None, true),
        ];
        let out = influences(&variants);
        let names: Vec<&str> = out.iter().map(|i| i.parameter.as_str()).collect();
        assert_eq!(names, ["friction", "servo_kp", "armature"]);
        let close = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 1e-12;
        assert!(close(out[0].low, 0.05) && close(out[0].high, 0.5));
        assert!(close(out[1].low, 2.0) && !out[1].low_valid);
        assert!(close(out[1].valid_max(), 0.2));
        assert!(!out[0].negligible && !out[1].negligible);
        // 0.03 at the low level, no ρ at the high one: negligible.
        assert!(out[2].negligible && out[2].high.is_none());
        assert_eq!(
            out[0].per_column["Rob_R"],
            (Some(0.050000000000000044), Some(0.5))
        );
    }

    #[test]
    fn column_verdict_thresholds() {
        assert_eq!(column_verdict(Some(0.7)), "stable");
        assert_eq!(column_verdict(Some(0.69)), "moderately stable");
        assert_eq!(column_verdict(Some(0.5)), "moderately stable");
        assert_eq!(column_verdict(Some(0.49)), "physics-sensitive");
        assert_eq!(column_verdict(None), "not measurable");
    }

    #[test]
    fn headline_thresholds() {
        assert_eq!(headline(Some(0.5)), "within reach");
        assert_eq!(headline(Some(0.49)), "partly");
        assert_eq!(headline(Some(0.3)), "partly");
        assert_eq!(headline(Some(0.29)), "out of reach");
        assert_eq!(headline(None), "no valid variant");
    }
}
