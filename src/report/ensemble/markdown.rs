//! ensemble.md: the report in words and tables, from the document alone.

use std::fmt::Write;

use super::power::AtK;
use super::rules::{Estimate, RuleResult};
use super::{EnsembleData, EnsembleDocument};

fn num(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "–".to_owned(), |v| format!("{v:.digits$}"))
}

fn interval(i: Option<[f64; 2]>, digits: usize) -> String {
    i.map_or_else(
        || "–".to_owned(),
        |[lo, hi]| format!("[{lo:.digits$}, {hi:.digits$}]"),
    )
}

fn estimate(e: &Estimate, digits: usize) -> String {
    format!(
        "{} {}",
        num(e.estimate, digits),
        interval(e.interval, digits)
    )
}

fn percent(x: Option<f64>) -> String {
    x.map_or_else(|| "–".to_owned(), |v| format!("{:.1}%", 100.0 * v))
}

/// Digits for a rule's numbers: episodes get one, the rest three.
fn digits(r: &RuleResult) -> usize {
    if r.min_effect >= 1.0 { 1 } else { 3 }
}

fn verdict(r: &RuleResult) -> String {
    match &r.qualifier {
        Some(q) => format!("{} ({q})", r.verdict),
        None => r.verdict.to_owned(),
    }
}

/// The headline sentence on Table 2 (docs/ensemble.md §4, pre-registered cut-offs).
pub fn table2_sentence(doc: &EnsembleDocument) -> String {
    let n = &doc.null_distribution;
    match n.verdict {
        "typical" => format!(
            "**typical** at K = {}{}: the median mean ρ of the {} vocabulary sets with the paper's Co and Flx \
             ranks is {} (≥ 0.5): most such sets reproduce Table 2.",
            doc.units,
            power_clause(n),
            n.sets,
            num(n.mean_rho.median, 3)
        ),
        "unreachable" => format!(
            "**unreachable** at K = {}{}: not one of the {} {} sets with the paper's Co and Flx \
             ranks reaches a mean ρ of 0.5 (the best: {}).{}",
            doc.units,
            power_clause(n),
            n.sets,
            n.method,
            num(n.mean_rho.max, 3),
            unreachable_reading(n)
        ),
        "lucky" => format!(
            "**lucky** at K = {}{}: {} of the {} sets with the paper's Co and Flx ranks reach a mean ρ of 0.5 \
             (1 in {}); the median set has {}. Table 2 is reachable with vocabularies of this \
             grammar, but only by a minority of the sets its own Co and Flx allow.",
            doc.units,
            power_clause(n),
            percent(n.share_mean_rho_ge_0_5),
            n.sets,
            num(n.one_in, 0),
            num(n.mean_rho.median, 3)
        ),
        _ => {
            "**undetermined**: no set of the ensemble has the paper's Co and Flx ranks.".to_owned()
        }
    }
}

/// " (P(max ≥ 0.5) under chance = …)": the verdict's power, where the report computed it.
fn power_clause(n: &super::null::NullDistribution) -> String {
    n.max_under_permutation
        .as_ref()
        .map_or_else(String::new, |m| {
            format!(
                " (P(max ≥ 0.5) under chance = {:.3}, {} unit-level permutations)",
                m.p_max_ge_0_5, m.replicates
            )
        })
}

/// "Unreachable" is called weak when chance alone gives it in at least this share of the
/// shuffled ensembles (docs/ensemble.md, amendments of 2026-12-24).
const WEAK_VERDICT: f64 = 0.05;
/// The first amendment's cut, reported beside [`WEAK_VERDICT`].
const WEAK_VERDICT_FIRST: f64 = 0.2;

/// What "unreachable" can carry at this power: the pre-registered reading where chance alone
/// would rarely give the verdict, else a sentence saying how often it would, and where the
/// observed maximum and median fall under shuffling.
fn unreachable_reading(n: &super::null::NullDistribution) -> String {
    let claim = " With vocabularies of this grammar on this robot, Table 2's emergent columns do \
                 not follow from its Co and Flx ranks";
    let Some(m) = &n.max_under_permutation else {
        return format!("{claim}.");
    };
    let chance = 1.0 - m.p_max_ge_0_5;
    let place = format!(
        "the observed maximum is at percentile {} of the maximum under shuffling, the observed \
         median at percentile {} of the median",
        percent(m.units.max_percentile),
        percent(m.units.median_percentile)
    );
    if chance >= WEAK_VERDICT {
        // Amendment 2026-12-24 (second): weak unless chance gives it in under 5%; the first
        // version's cut was 20%, said where the two differ.
        let first_version = if chance < WEAK_VERDICT_FIRST {
            " (under the amendment's first cut, 20%, this would have read as the \
             pre-registered conclusion)"
        } else {
            ""
        };
        format!(
            " A weak verdict at this K: with no relation at all between Co, Flx and the \
             outcomes, no set would reach 0.5 in {} of the shuffled ensembles{first_version}, \
             so \"unreachable\" alone does not show that Table 2 cannot follow from its Co \
             and Flx ranks; {place}.",
            percent(Some(chance))
        )
    } else {
        format!(
            "{claim}: chance alone would give this verdict in {} of the shuffled ensembles; \
             {place}.",
            percent(Some(chance))
        )
    }
}

/// Section 1's power table (amendment 2026-12-24).
fn table2_power(md: &mut String, n: &super::null::NullDistribution) {
    let Some(m) = &n.max_under_permutation else {
        return;
    };
    let _ = writeln!(
        md,
        "
**How much the verdict can tell** (amendment 2026-12-24, reporting only): the \
         maximum and the median mean ρ over the consistent sets when the units' emergent \
         values are shuffled across the units ({} replicates; {} sets, {}). \"units\": each \
         unit's nine values move together (the outcomes keep their correlations; the \
         reading the verdict uses); \"columns\": each column shuffled on its own (the other \
         reading, docs/ensemble.md).\n",
        m.replicates,
        m.sets,
        if m.method == "all" {
            "all of them"
        } else {
            "one seeded sample of the consistent sets"
        }
    );
    let _ = writeln!(
        md,
        "| | observed | units: under shuffling | columns: under shuffling |"
    );
    let _ = writeln!(md, "|---|---|---|---|");
    let _ = writeln!(
        md,
        "| P(max ≥ 0.5) | {} | {} | {} |",
        if m.observed_max.is_some_and(|x| x >= 0.5) {
            "yes"
        } else {
            "no"
        },
        num(Some(m.units.p_max_ge_0_5), 3),
        num(Some(m.columns.p_max_ge_0_5), 3)
    );
    let (u, c) = (&m.units, &m.columns);
    let rows = [
        (
            "maximum: observed; median and 95th percentile under shuffling",
            num(m.observed_max, 3),
            format!("{}, {}", num(u.median_max, 3), num(u.p95_max, 3)),
            format!("{}, {}", num(c.median_max, 3), num(c.p95_max, 3)),
        ),
        (
            "percentile of the observed maximum",
            String::new(),
            percent(u.max_percentile),
            percent(c.max_percentile),
        ),
        (
            "median: observed; 5% and 95% under shuffling",
            num(m.observed_median, 3),
            format!("[{}, {}]", num(u.p05_median, 3), num(u.p95_median, 3)),
            format!("[{}, {}]", num(c.p05_median, 3), num(c.p95_median, 3)),
        ),
        (
            "percentile of the observed median",
            String::new(),
            percent(u.median_percentile),
            percent(c.median_percentile),
        ),
    ];
    for (label, observed, units, columns) in rows {
        let _ = writeln!(md, "| {label} | {observed} | {units} | {columns} |");
    }
}

/// Section 2's power table (amendment 2026-12-24).
fn rules_power(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(
        md,
        "
**Power** (amendment 2026-12-24, reporting only): se is the standard deviation of \
         the bootstrap replicates; the minimum detectable effect (mde) at 80% power in a \
         two-sided 95% test is 2.80 se; power at δ is Φ(δ/se − 1.96), the chance of telling an \
         effect of the minimum size δ from none, and equally the chance that a rule with no \
         effect comes out contradicted. \"underpowered\" (mde > δ): at this K an effect of \
         exactly δ would be missed more than one time in five; a supported or contradicted \
         verdict still stands on its interval, an inconclusive one says little.\n"
    );
    let _ = writeln!(
        md,
        "| rule | verdict | se | mde | δ | power at δ | reading |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for r in &doc.rules {
        let d = digits(r);
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {} | {} | {} |",
            r.id,
            verdict(r),
            num(r.power.se, d),
            num(r.mde, d),
            r.min_effect,
            percent(r.power.power_at_min_effect),
            r.power.reading
        );
    }
}

/// Section 5: every verdict at the nested prefixes (amendment 2026-12-24).
fn verdicts_by_k(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(
        md,
        "
## 5. The verdicts as K grows
"
    );
    let _ = writeln!(
        md,
        "Every verdict on the first k sampled vocabularies (the blocks are nested prefixes), \
         with the same rules, thresholds and bootstrap as above (amendment 2026-12-24). S \
         supported, C contradicted, I inconclusive.\n"
    );
    let ks: Vec<String> = doc.by_k.iter().map(|r| r.k.to_string()).collect();
    let _ = writeln!(md, "| k | {} |", ks.join(" | "));
    let _ = writeln!(md, "|---|{}", "---|".repeat(ks.len()));
    let row = |label: &str, cells: Vec<String>| format!("| {label} | {} |", cells.join(" | "));
    type Cell = fn(&AtK) -> String;
    let rows: [(&str, Cell); 4] = [
        ("consistent sets", |r| r.sets.to_string()),
        ("mean ρ: median", |r| num(r.median, 3)),
        ("mean ρ: max", |r| num(r.max, 3)),
        ("Table 2", |r| r.table2_verdict.to_owned()),
    ];
    for (label, cell) in rows {
        let _ = writeln!(md, "{}", row(label, doc.by_k.iter().map(cell).collect()));
    }
    let letter = |v: Option<&&str>| match v.copied() {
        Some("supported") => "S",
        Some("contradicted") => "C",
        Some("inconclusive") => "I",
        _ => "–",
    };
    for rule in &doc.rules {
        let cells = doc
            .by_k
            .iter()
            .map(|r| letter(r.verdicts.get(rule.id)).to_owned())
            .collect();
        let _ = writeln!(md, "{}", row(&format!("`{}`", rule.id), cells));
    }
}

pub fn ensemble(
    data: &EnsembleData,
    doc: &EnsembleDocument,
    plots_skipped: Option<&str>,
) -> String {
    let mut md = String::new();
    overview(&mut md, data, doc);
    null_distribution_section(&mut md, doc);
    design_rules_section(&mut md, doc);
    predictors_section(&mut md, doc);
    vocabularies_section(&mut md, doc);
    verdicts_by_k(&mut md, doc);
    plots_section(&mut md, plots_skipped);
    md
}

/// The title and the list of what the report rests on (units, source, amendments).
fn overview(md: &mut String, data: &EnsembleData, doc: &EnsembleDocument) {
    let _ = writeln!(
        md,
        "# The vocabulary ensemble: does Table 2 depend on the vocabularies?\n"
    );
    let _ = writeln!(
        md,
        "Experiment `{}` (config hash `{}`), written by `runner ensemble report` from the \
         results folder alone. Analysis plan: docs/ensemble.md §4, pre-registered before the \
         first ensemble result; interpretation and files: docs/ensemble-results.md.\n",
        doc.experiment,
        &doc.config_hash[..doc.config_hash.len().min(12)]
    );
    let _ = writeln!(
        md,
        "- Units (sampled vocabularies with all {} cells ok): **K = {}**.",
        data.heads.len() * data.grounds.len(),
        doc.units
    );
    let _ = writeln!(
        md,
        "- Read from: {}.",
        if doc.source == "compact" {
            "compact/ (the committed compact cell lines)"
        } else {
            "cells/ (full records)"
        }
    );
    let others = doc.vocabularies.iter().filter(|v| !v.sampled).count();
    let _ = writeln!(
        md,
        "- Hand-built vocabularies reported beside them, taking no part in the estimates: {others}."
    );
    let _ = writeln!(
        md,
        "- Vocabularies of the grid not (yet) complete, left out: {}.",
        doc.incomplete.len()
    );
    if doc.amendments.is_empty() {
        let _ = writeln!(md, "- Amendments to the pre-registration: none.\n");
    } else {
        let _ = writeln!(md, "- Amendments to the pre-registration:");
        for a in &doc.amendments {
            let _ = writeln!(md, "  - {a}");
        }
        md.push('\n');
    }
}

/// Section 1: the headline verdict on Table 2, the null distribution's figures, and its power.
fn null_distribution_section(md: &mut String, doc: &EnsembleDocument) {
    let n = &doc.null_distribution;
    let _ = writeln!(md, "## 1. Table 2 against the null distribution\n");
    let _ = writeln!(md, "{}\n", table2_sentence(doc));
    let _ = writeln!(md, "| | value |");
    let _ = writeln!(md, "|---|---|");
    for (label, value) in null_distribution_rows(doc) {
        let _ = writeln!(md, "| {label} | {value} |");
    }
    column_rho_medians(md, n);
    table2_power(md, n);
}

/// Section 1's two-column table, as (label, value) rows.
fn null_distribution_rows(doc: &EnsembleDocument) -> [(String, String); 7] {
    let n = &doc.null_distribution;
    let p = &doc.permutation_baseline;
    [
        (
            "ordered six-sets with the paper's Co and Flx ranks".to_owned(),
            format!("{} ({}, {} evaluated)", n.consistent_sets, n.method, n.sets),
        ),
        (
            "mean ρ over the nine emergent columns: median [5%, 95%]".to_owned(),
            format!(
                "{} [{}, {}]",
                num(n.mean_rho.median, 3),
                num(n.mean_rho.p05, 3),
                num(n.mean_rho.p95, 3)
            ),
        ),
        (
            "maximum, and the first set attaining it (as V1–V6)".to_owned(),
            format!("{} ({})", num(n.mean_rho.max, 3), n.best_set.join(", ")),
        ),
        (
            "share of sets with mean ρ ≥ 0.5".to_owned(),
            percent(n.share_mean_rho_ge_0_5),
        ),
        (
            "equal ranks of 54 (at most 52: see docs/ensemble-results.md): median [5%, 95%], max"
                .to_owned(),
            format!(
                "{} [{}, {}], {}",
                num(n.equal_ranks.median, 1),
                num(n.equal_ranks.p05, 1),
                num(n.equal_ranks.p95, 1),
                num(n.equal_ranks.max, 0)
            ),
        ),
        (
            "our V1–V6: mean ρ, equal ranks, percentile in the null distribution".to_owned(),
            format!(
                "{}, {}, {}",
                num(n.ours_mean_rho, 3),
                n.ours_equal_ranks
                    .map_or_else(|| "–".to_owned(), |e| e.to_string()),
                percent(n.ours_percentile)
            ),
        ),
        (
            format!(
                "permutation baseline ({} draws of random ranks): median, 95th, 99.9th \
                 percentile, share ≥ 0.5",
                p.draws
            ),
            format!(
                "{}, {}, {}, {}",
                num(p.median, 3),
                num(p.p95, 3),
                num(p.p999, 3),
                percent(p.share_mean_rho_ge_0_5)
            ),
        ),
    ]
}

/// Section 1's one-row table of the median ρ of each emergent column.
fn column_rho_medians(md: &mut String, n: &super::null::NullDistribution) {
    let _ = writeln!(md, "\nMedian ρ per column over the sets:\n");
    let _ = writeln!(
        md,
        "| {} |",
        n.column_rho_median
            .keys()
            .cloned()
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(md, "|{}", "---|".repeat(n.column_rho_median.len()));
    let _ = writeln!(
        md,
        "| {} |",
        n.column_rho_median
            .values()
            .map(|v| num(*v, 3))
            .collect::<Vec<_>>()
            .join(" | ")
    );
}

/// Section 2: the rules' verdicts, per head, their power, and the results without verdict.
fn design_rules_section(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(md, "\n## 2. The paper's design rules\n");
    let _ = writeln!(
        md,
        "Estimate on the units as observed, percentile 95% interval over {} bootstrap \
         replicates (vocabularies resampled; learning seeds too where marked two-stage); \
         verdicts by the pre-registered minimum effects. The last column repeats the verdict \
         under Bonferroni intervals (14 rules).\n",
        super::rules::REPLICATES
    );
    rules_table(md, doc);
    rules_per_head(md, doc);
    rules_power(md, doc);
    side_results(md, &doc.side_results);
}

/// Section 2's main table: one row per rule with its estimate and verdicts.
fn rules_table(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(
        md,
        "| rule | claim | statistic | estimate [95%] | min. effect | verdict | Bonferroni | precondition |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for r in &doc.rules {
        let d = digits(r);
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} {} | {}{} | {} | {} | {} |",
            r.id,
            r.claim,
            r.statistic,
            num(r.estimate, d),
            interval(r.interval, d),
            if r.direction < 0 { "−" } else { "+" },
            if r.theta0 != 0.0 {
                format!("{} from {}", r.min_effect, r.theta0)
            } else {
                r.min_effect.to_string()
            },
            verdict(r),
            r.bonferroni_verdict,
            r.precondition
        );
    }
}

/// Section 2's per-head estimates of the rules whose statistic is a mean over heads.
fn rules_per_head(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(
        md,
        "\nPer head, where a rule's statistic is a mean over heads:\n"
    );
    let _ = writeln!(md, "| rule | O | V | R |");
    let _ = writeln!(md, "|---|---|---|---|");
    for r in doc.rules.iter().filter(|r| !r.per_head.is_empty()) {
        let cell = |h: &str| {
            r.per_head
                .get(h)
                .map_or_else(|| "–".to_owned(), |e| estimate(e, 3))
        };
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} |",
            r.id,
            cell("O"),
            cell("V"),
            cell("R")
        );
    }
}

/// "O …; V …; R …; pooled …": a marginal estimate per head and pooled.
fn marginal(m: &std::collections::BTreeMap<String, Estimate>) -> String {
    ["O", "V", "R", "pooled"]
        .iter()
        .map(|k| {
            format!(
                "{k} {}",
                m.get(*k).map_or("–".to_owned(), |e| estimate(e, 3))
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Section 2's list of results reported without a verdict.
fn side_results(md: &mut String, s: &super::rules::SideResults) {
    let _ = writeln!(md, "\nReported without verdict:\n");
    let _ = writeln!(
        md,
        "- Marginal ρ(Co, LP goodness), all strata together: {}.",
        marginal(&s.co_learning_marginal)
    );
    let _ = writeln!(
        md,
        "- Marginal ρ(Co, Rob): {}.",
        marginal(&s.co_robustness_marginal)
    );
    let _ = writeln!(
        md,
        "- The literal FPS claim: {} of {} form-and-position-stable sequences over the ensemble \
         contain a Don't-Care primitive.",
        s.fps_sequences_with_dont_care, s.fps_sequences
    );
    let _ = writeln!(
        md,
        "- Share of (vocabulary, head) pairs learning within 100 episodes: BDI > 10 ({} pairs) \
         {}; BDI ≤ 10 ({} pairs) {}. The paper's \"guarantees\" would be 1.",
        s.pairs_bdi_over_10,
        estimate(&s.q_hi, 3),
        s.pairs_bdi_at_most_10,
        estimate(&s.q_lo, 3)
    );
    for (h, y) in &s.youden {
        let _ = writeln!(
            md,
            "- Head {h}: the BDI threshold best separating pairs that learn within 100 episodes \
             is {} (Youden's J {}, at the {} percentile of the head's BDI).",
            num(y.threshold, 2),
            num(y.j, 3),
            percent(y.percentile)
        );
    }
    let _ = writeln!(
        md,
        "- Baseline of `round_within_original`, the vertical head in place of the original: {}.",
        estimate(&s.round_within_vertical, 3)
    );
    let _ = writeln!(
        md,
        "- Reachable flat initial positions per head: {}.",
        s.resting_positions
            .iter()
            .map(|(h, n)| format!("{h} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
}

/// Section 3: the regressions of each emergent column on size, Co and Flx.
fn predictors_section(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(md, "\n## 3. What predicts the emergent columns\n");
    let _ = writeln!(
        md,
        "OLS of the outcome's rank share (average rank / n; higher is better for LP goodness, \
         BDI and Rob) on size (7 primitives), Co and Flx (standardised over the units); 95% \
         bootstrap intervals. A coefficient \"predicts\" when its interval excludes 0.\n"
    );
    let _ = writeln!(
        md,
        "| head | outcome | n | intercept | size 7 | Co (z) | Flx (z) | R² | r(Co, Flx) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for f in &doc.regression {
        let c = |t: &str| {
            f.coefficients
                .get(t)
                .map_or("–".to_owned(), |e| estimate(e, 3))
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f.head,
            f.outcome,
            f.n,
            c("intercept"),
            c("size7"),
            c("co"),
            c("flx"),
            num(f.r2, 3),
            num(f.co_flx_correlation, 3)
        );
    }
}

/// Section 4: one row per vocabulary, then the vocabularies left out.
fn vocabularies_section(md: &mut String, doc: &EnsembleDocument) {
    let _ = writeln!(md, "\n## 4. Per vocabulary\n");
    let _ = writeln!(
        md,
        "LP: mean episodes to full greedy success (a never-solving seed counts episodes + 1; \
         lower is better), median in parentheses. Rob: flat solutions still succeeding on the \
         eight slopes. Stability classes over the three heads' flat solutions: position-stable \
         (PS), form-stable (FS), form-and-position-stable (FPS), with the mean Flx of the steps \
         of the FPS sequences.\n"
    );
    let _ = writeln!(
        md,
        "| vocabulary | n | Co | Flx | stratum | BDI O/V/R | LP O/V/R | Rob O/V/R | PS | FS | FPS | FPS step Flx |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for v in &doc.vocabularies {
        vocabulary_row(md, v);
    }
    left_out(md, doc);
}

/// Section 4's row of one vocabulary.
fn vocabulary_row(md: &mut String, v: &super::units::VocabularyRow) {
    let per = |f: &dyn Fn(&super::units::HeadRow) -> String| {
        ["O", "V", "R"]
            .iter()
            .map(|h| v.heads.get(*h).map_or("–".to_owned(), f))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let _ = writeln!(
        md,
        "| {}{} | {} | {:.3} | {:.3} | {} | {} | {} | {} | {} | {} | {} | {} |",
        v.name,
        if v.sampled { "" } else { " (hand-built)" },
        v.size,
        v.co,
        v.flx,
        v.stratum.as_deref().unwrap_or("–"),
        per(&|h| format!("{:.1}", h.bdi)),
        per(&|h| format!("{:.1} ({:.0})", h.lp_mean_episodes, h.lp_median_episodes)),
        per(&|h| num(h.rob, 2)),
        v.position_stable.sequences,
        v.form_stable.sequences,
        v.form_and_position_stable.sequences,
        num(v.form_and_position_stable.step_flx, 3)
    );
}

/// Section 4's list of incomplete vocabularies (the first 20, then a count).
fn left_out(md: &mut String, doc: &EnsembleDocument) {
    if doc.incomplete.is_empty() {
        return;
    }
    let _ = writeln!(md, "\nLeft out (incomplete):\n");
    for (name, why) in doc.incomplete.iter().take(20) {
        let _ = writeln!(md, "- {name}: {why}");
    }
    if doc.incomplete.len() > 20 {
        let _ = writeln!(md, "- … and {} more", doc.incomplete.len() - 20);
    }
}

/// The links to the plots, or why they were skipped.
fn plots_section(md: &mut String, plots_skipped: Option<&str>) {
    let _ = writeln!(md, "\n## Plots\n");
    if let Some(why) = plots_skipped {
        let _ = writeln!(md, "Skipped: {why}");
        return;
    }
    for (file, what) in [
        (
            "ensemble_null_rho",
            "mean ρ over the null distribution and the permutation baseline",
        ),
        ("ensemble_bdi_lp", "BDI against LP per head"),
        ("ensemble_flx_bdi", "Flx against BDI per head"),
        (
            "ensemble_rules_forest",
            "the rules' estimates in units of their minimum effect",
        ),
        (
            "ensemble_by_k",
            "the null distribution's median and maximum and every verdict as K grows",
        ),
    ] {
        let _ = writeln!(md, "- [{what}](plots/{file}.svg)");
    }
}
