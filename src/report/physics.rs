//! The physics multiverse's report (docs/physics.md): per variant, Table 2's emergent ranks
//! from its results (full records or sealed compact lines, as the ensemble report reads them),
//! the variant's validity, and its agreement with the baseline and the paper; over the valid
//! variants Kendall's W per column and the pre-registered headline.
//!
//! What is built so far: the ranks, ρ, W, validity (gait, knockdown classes, completeness) and
//! the headline. The claims per variant, the knockdown class shares and the influence plots
//! are the report's next steps.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::ensemble::EnsembleData;
use super::ensemble::null::{EMERGENT, EmergentValues, emergent_ranks, mean_rho, paper_column};
use super::stats::{ranks_by, spearman};
use super::{ReportError, read_error};
use crate::robot::gait::{GaitParams, run_gait};
use crate::robot::model::{BodyParams, MjcfSource, PhysicsOverrides, RobotModel};
use crate::robot::servo::ServoParams;
use crate::robot::{Ground, Head, Posture, Robot};

/// The validity rule's gait speed on flat ground, body lengths per second (docs/physics.md).
pub const MIN_GAIT_SPEED: f64 = 1.0;
/// How long the validity rule runs the gait, s (as `runner gait` does).
pub const GAIT_SECONDS: f64 = 30.0;
/// The fallen classes each head must reach on flat ground (the paper's, docs/physics.md).
pub fn paper_classes(head: Head) -> &'static [Posture] {
    match head {
        Head::Original => &[Posture::Head, Posture::Left, Posture::Right, Posture::Back],
        Head::Vertical => &[Posture::Head, Posture::Left, Posture::Right],
        Head::Round => &[Posture::Left, Posture::Right],
    }
}

/// One results folder as the multiverse sees it (physics.json's `variants[]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantResult {
    pub name: String,
    /// The parameter a one-factor variant moves (`<parameter>_low`, `_high`); `None` for a
    /// joint draw and the baseline.
    pub parameter: Option<String>,
    /// `low`, `high`, or `joint`; `None` for the baseline.
    pub level: Option<String>,
    pub valid: bool,
    /// Why the variant is not valid; empty when it is.
    pub invalid: Vec<String>,
    /// The gait's flat speed with the original head, body lengths/s, and whether it fell.
    pub gait_body_lengths_per_s: f64,
    pub gait_fell: bool,
    /// The fallen classes each head reached on flat ground.
    pub classes: BTreeMap<Head, Vec<Posture>>,
    /// Table 2 per vocabulary: its 11 ranks in Table 2's column order (Co, Flx, LP_O, …).
    pub table2: BTreeMap<String, Vec<usize>>,
    /// The same ranks per emergent column, V1–V6 in order.
    #[serde(skip)]
    pub columns: BTreeMap<String, Vec<usize>>,
    pub rho_vs_paper: BTreeMap<String, Option<f64>>,
    /// Per column, ρ with the baseline's ranks (empty for the baseline itself).
    pub rho_vs_baseline: BTreeMap<String, Option<f64>>,
    pub mean_rho_vs_paper: Option<f64>,
    /// Emergent ranks equal to the paper's (of 54; chance 9.0).
    pub equal_ranks: usize,
}

/// Reads a variant's results folder (`name` is how the report calls it).
pub fn variant(name: &str, dir: &Path) -> Result<VariantResult, ReportError> {
    let data = EnsembleData::load(dir)?;
    let mut invalid: Vec<String> = data
        .incomplete
        .iter()
        .map(|(v, why)| format!("{v} incomplete: {why}"))
        .collect();
    let ours: Vec<&_> = ["V1", "V2", "V3", "V4", "V5", "V6"]
        .iter()
        .filter_map(|n| data.vocabularies.iter().find(|u| u.name == *n))
        .collect();
    let Ok(ours) = <[_; 6]>::try_from(ours) else {
        let have: Vec<&str> = data.vocabularies.iter().map(|u| u.name.as_str()).collect();
        let missing: Vec<&str> = ["V1", "V2", "V3", "V4", "V5", "V6"]
            .into_iter()
            .filter(|n| !have.contains(n))
            .collect();
        return Err(read_error(
            dir,
            format!(
                "Table 2 needs V1–V6 complete; {} {} not{}",
                missing.join(", "),
                if missing.len() == 1 { "is" } else { "are" },
                if invalid.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", invalid.join("; "))
                }
            ),
        ));
    };
    let values = ours.map(EmergentValues::of);
    let set = std::array::from_fn(|i| &values[i]);
    let ranks = emergent_ranks(&set);
    let mut columns = BTreeMap::new();
    let mut rho_vs_paper = BTreeMap::new();
    let mut equal_ranks = 0;
    for (c, column) in EMERGENT.iter().enumerate() {
        let paper = paper_column(column);
        let ours: Vec<f64> = ranks[c].iter().map(|&r| r as f64).collect();
        equal_ranks += ours.iter().zip(&paper).filter(|(o, p)| o == p).count();
        rho_vs_paper.insert(column.to_string(), spearman(&ours, &paper));
        columns.insert(column.to_string(), ranks[c].clone());
    }
    let co = ranks_by(&ours.map(|u| Some(u.co)), |a, b| a < b);
    let flx = ranks_by(&ours.map(|u| Some(u.flx)), |a, b| a < b);
    let table2 = ours
        .iter()
        .enumerate()
        .map(|(i, u)| {
            let row = [co[i], flx[i]]
                .into_iter()
                .chain(ranks.iter().map(|r| r[i]))
                .collect();
            (u.name.clone(), row)
        })
        .collect();
    let classes: BTreeMap<Head, Vec<Posture>> = Head::ALL
        .iter()
        .map(|&h| {
            let reached = ours[0]
                .head(h)
                .map(|d| d.solutions.keys().copied().collect())
                .unwrap_or_default();
            (h, reached)
        })
        .collect();
    for (head, reached) in &classes {
        let missing: Vec<String> = paper_classes(*head)
            .iter()
            .filter(|p| !reached.contains(p))
            .map(|p| p.to_string())
            .collect();
        if !missing.is_empty() {
            invalid.push(format!("the {head} head reaches no {}", missing.join(", ")));
        }
    }
    let (speed, fell) = gait_of(&data.experiment.config).map_err(|e| read_error(dir, e))?;
    if fell || speed < MIN_GAIT_SPEED {
        invalid.push(format!(
            "the gait runs {speed:.2} body lengths/s{} (valid: at least {MIN_GAIT_SPEED} \
             without falling)",
            if fell { " and falls" } else { "" }
        ));
    }
    let mean = mean_rho(&rho_vs_paper.values().copied().collect::<Vec<_>>());
    let (parameter, level) = parameter_and_level(name);
    Ok(VariantResult {
        name: name.to_owned(),
        parameter,
        level,
        valid: invalid.is_empty(),
        invalid,
        gait_body_lengths_per_s: speed,
        gait_fell: fell,
        classes,
        table2,
        columns,
        rho_vs_paper,
        rho_vs_baseline: BTreeMap::new(),
        mean_rho_vs_paper: mean,
        equal_ranks,
    })
}

/// A variant's parameter and level from its name (`servo_kp_low` → (servo_kp, low),
/// `joint_3` → (None, joint)); neither for another name (the baseline).
fn parameter_and_level(name: &str) -> (Option<String>, Option<String>) {
    if let Some(p) = name.strip_suffix("_low") {
        (Some(p.to_owned()), Some("low".into()))
    } else if let Some(p) = name.strip_suffix("_high") {
        (Some(p.to_owned()), Some("high".into()))
    } else if name.starts_with("joint_") {
        (None, Some("joint".into()))
    } else {
        (None, None)
    }
}

/// The gait's speed (body lengths/s) and whether it fell, for the model and servo of an
/// experiment's canonical configuration: the original head on flat ground, as `runner gait`.
fn gait_of(config: &serde_json::Value) -> Result<(f64, bool), String> {
    if config.get("mjcf").is_some_and(|m| !m.is_null()) {
        return Err("the multiverse's validity rule knows the built-in MJCF only".into());
    }
    let physics = config.get("physics").cloned().unwrap_or_default();
    let body: BodyParams = match physics.as_object() {
        Some(fields) => {
            let picked: serde_json::Map<_, _> = fields
                .iter()
                .filter(|(k, _)| !matches!(k.as_str(), "timestep" | "memory_bytes" | "heads"))
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            serde_json::from_value(serde_json::Value::Object(picked))
                .map_err(|e| format!("physics: {e}"))?
        }
        None => BodyParams::default(),
    };
    let overrides = PhysicsOverrides {
        timestep: physics.get("timestep").and_then(|t| t.as_f64()),
        body,
        ..PhysicsOverrides::default()
    };
    let field = |key: &str| {
        config
            .get(key)
            .cloned()
            .ok_or(format!("no {key} in experiment.json"))
    };
    let servo: ServoParams =
        serde_json::from_value(field("servo")?).map_err(|e| format!("servo: {e}"))?;
    let gait: GaitParams =
        serde_json::from_value(field("gait")?).map_err(|e| format!("gait: {e}"))?;
    let model = RobotModel::load(
        &MjcfSource::builtin(),
        Head::Original,
        Ground::FLAT,
        overrides,
    )
    .map_err(|e| e.to_string())?;
    let mut robot = Robot::new(std::sync::Arc::new(model), servo).map_err(|e| e.to_string())?;
    let report = run_gait(&mut robot, &gait, GAIT_SECONDS).map_err(|e| e.to_string())?;
    Ok((report.body_lengths_per_s, report.fell))
}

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

/// The report over a baseline and its variants.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicsDocument {
    pub baseline: VariantResult,
    pub variants: Vec<VariantResult>,
    /// Per column, over the valid variants and the baseline.
    pub kendall_w: BTreeMap<String, Option<f64>>,
    /// Per column, the share of valid variants whose ρ with the paper is ≥ 0.5.
    pub share_agreeing: BTreeMap<String, Option<f64>>,
    /// Per column and vocabulary, whether the paper's rank lies within the ranks the valid
    /// variants and the baseline span.
    pub paper_within_range: BTreeMap<String, BTreeMap<String, bool>>,
    /// The best valid variant's mean ρ with the paper, and its name.
    pub best: Option<(String, f64)>,
    pub headline: &'static str,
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
    let as_f64 = |r: &[usize]| r.iter().map(|&x| x as f64).collect::<Vec<f64>>();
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
    Ok(PhysicsDocument {
        headline: headline(best.as_ref().map(|b| b.1)),
        best,
        share_agreeing,
        paper_within_range,
        baseline: base,
        variants,
        kendall_w: kendall,
    })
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

/// physics.md: the headline, the variants, W and the spans (docs/physics.md).
pub fn markdown(doc: &PhysicsDocument) -> String {
    let f = |x: Option<f64>| x.map_or("–".to_owned(), |x| format!("{x:.3}"));
    let valid = doc.variants.iter().filter(|v| v.valid).count();
    let mut out = String::from("# The physics multiverse\n\n");
    out.push_str(&format!(
        "Pre-registered in docs/physics.md. **Headline: {}** — the best valid variant's mean ρ \
         with the paper over the nine emergent columns is {} ({}); the baseline's is {} \
         ({} of 54 ranks equal the paper's; chance 9.0). {valid} of {} variants are valid.\n\n",
        doc.headline,
        f(doc.best.as_ref().map(|b| b.1)),
        doc.best.as_ref().map_or("none", |b| b.0.as_str()),
        f(doc.baseline.mean_rho_vs_paper),
        doc.baseline.equal_ranks,
        doc.variants.len()
    ));
    out.push_str("## Variants\n\n| variant | valid | mean ρ with the paper | equal ranks | gait (body lengths/s) | why not valid |\n|---|---|---|---|---|---|\n");
    for v in std::iter::once(&doc.baseline).chain(&doc.variants) {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {:.2}{} | {} |\n",
            v.name,
            if v.valid { "yes" } else { "no" },
            f(v.mean_rho_vs_paper),
            v.equal_ranks,
            v.gait_body_lengths_per_s,
            if v.gait_fell { ", falls" } else { "" },
            v.invalid.join("; ")
        ));
    }
    out.push_str("\n## Per column, over the valid variants and the baseline\n\n| column | Kendall's W | share agreeing with the paper (ρ ≥ 0.5) | vocabularies whose paper rank the variants span |\n|---|---|---|---|\n");
    for column in EMERGENT {
        let spanned: Vec<&str> = doc.paper_within_range[column]
            .iter()
            .filter(|(_, within)| **within)
            .map(|(v, _)| v.as_str())
            .collect();
        out.push_str(&format!(
            "| {column} | {} | {} | {} |\n",
            f(doc.kendall_w[column]),
            f(doc.share_agreeing[column]),
            if spanned.is_empty() {
                "none".to_owned()
            } else {
                spanned.join(", ")
            }
        ));
    }
    out.push_str(
        "\nNot yet in this report (docs/physics.md lists them): the Section 5 claims per \
         variant, the knockdown class shares per head and the parameters' influence plots.\n",
    );
    out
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

/// Writes (or with `check` compares) `dir/physics.json` and `dir/physics.md` from the variants
/// under `dir` and the `baseline` folder; returns the files' names.
pub fn write(dir: &Path, baseline: &Path, check: bool) -> Result<Vec<&'static str>, ReportError> {
    let doc = build(baseline, &variant_folders(dir)?)?;
    let json = serde_json::to_string_pretty(&doc).expect("the report serialises") + "\n";
    let files = [("physics.json", json), ("physics.md", markdown(&doc))];
    for (name, text) in &files {
        let path = dir.join(name);
        if check {
            let old = std::fs::read(&path).unwrap_or_default();
            if old != text.as_bytes() {
                return Err(read_error(
                    &path,
                    "differs from the report rebuilt from the results",
                ));
            }
        } else {
            crate::experiment::results::atomic_write(&path, text.as_bytes())
                .map_err(|e| read_error(&path, e))?;
        }
    }
    Ok(files.map(|(n, _)| n).to_vec())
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

    #[test]
    fn headline_thresholds() {
        assert_eq!(headline(Some(0.5)), "within reach");
        assert_eq!(headline(Some(0.49)), "partly");
        assert_eq!(headline(Some(0.3)), "partly");
        assert_eq!(headline(Some(0.29)), "out of reach");
        assert_eq!(headline(None), "no valid variant");
    }
}
