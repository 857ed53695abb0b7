//! physics.md: the headline, then one section per statistic of docs/physics.md, each a table
//! of physics.json's figures.

use super::{PhysicsDocument, VariantResult};
use crate::report::claims::Outcome;
use crate::report::ensemble::null::EMERGENT;
use crate::report::markdown::opt;
use crate::robot::{Head, Posture};

/// The whole page.
pub fn markdown(doc: &PhysicsDocument) -> String {
    [
        headline(doc),
        variants(doc),
        columns(doc),
        influence(doc),
        claims(doc),
        knockdowns(doc),
        "## Plots\n\n`plots/physics_influence.png` (each parameter's influence at its low and \
         high level, a tornado plot) and `plots/physics_heat_map.png` (1 − ρ with the \
         baseline per one-factor variant and column).\n"
            .to_owned(),
    ]
    .join("\n")
}

fn all(doc: &PhysicsDocument) -> impl Iterator<Item = &VariantResult> {
    std::iter::once(&doc.baseline).chain(&doc.variants)
}

fn headline(doc: &PhysicsDocument) -> String {
    let valid = doc.variants.iter().filter(|v| v.valid).count();
    format!(
        "# The physics multiverse\n\nPre-registered in docs/physics.md. **Headline: {}** — the \
         best valid variant's mean ρ with the paper over the nine emergent columns is {} ({}); \
         the baseline's is {} ({} of 54 ranks equal the paper's; chance 9.0). {valid} of {} \
         variants are valid. The parameters the ranks depend on most: {}.\n",
        doc.headline,
        opt(doc.best.as_ref().map(|b| b.1), 3),
        doc.best.as_ref().map_or("none", |b| b.0.as_str()),
        opt(doc.baseline.mean_rho_vs_paper, 3),
        doc.baseline.equal_ranks,
        doc.variants.len(),
        if doc.most_influential.is_empty() {
            "none above the negligible influence of 0.1".to_owned()
        } else {
            doc.most_influential.join(", ")
        }
    )
}

fn variants(doc: &PhysicsDocument) -> String {
    let mut out = String::from(
        "## Variants\n\n| variant | valid | mean ρ with the paper | mean ρ with the baseline | \
         equal ranks (chance 9.0) | gait (body lengths/s) | why not valid |\n|---|---|---|---|\
         ---|---|---|\n",
    );
    for v in all(doc) {
        let with_base: Vec<Option<f64>> = v.rho_vs_baseline.values().copied().collect();
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.2}{} | {} |\n",
            v.name,
            if v.valid { "yes" } else { "no" },
            opt(v.mean_rho_vs_paper, 3),
            if with_base.is_empty() {
                "–".to_owned()
            } else {
                opt(crate::report::ensemble::null::mean_rho(&with_base), 3)
            },
            v.equal_ranks,
            v.gait_body_lengths_per_s,
            if v.gait_fell { ", falls" } else { "" },
            v.invalid.join("; ")
        ));
    }
    out
}

fn columns(doc: &PhysicsDocument) -> String {
    let mut out = String::from(
        "## Per column, over the valid variants and the baseline\n\nW ≥ 0.7: stable; 0.5 ≤ W \
         < 0.7: moderately stable; W < 0.5: physics-sensitive.\n\n| column | Kendall's W | \
         verdict | share agreeing with the paper (ρ ≥ 0.5) | vocabularies whose paper rank \
         the variants span |\n|---|---|---|---|---|\n",
    );
    for column in EMERGENT {
        let spanned: Vec<&str> = doc.paper_within_range[column]
            .iter()
            .filter(|(_, within)| **within)
            .map(|(v, _)| v.as_str())
            .collect();
        out.push_str(&format!(
            "| {column} | {} | {} | {} | {} |\n",
            opt(doc.kendall_w[column], 3),
            doc.column_verdicts[column],
            opt(doc.share_agreeing[column], 3),
            if spanned.is_empty() {
                "none".to_owned()
            } else {
                spanned.join(", ")
            }
        ));
    }
    out
}

fn influence(doc: &PhysicsDocument) -> String {
    let mut out = String::from(
        "## Influence of each parameter\n\nThe mean over the nine emergent columns of 1 − ρ \
         with the baseline's ranks (0: the same ranking, 1: unrelated, 2: reversed), at the \
         low and the high level; an invalid level is marked and never named among the most \
         influential.\n\n| parameter | low | high | negligible (< 0.1 at both) |\n|---|---|---|\
         ---|\n",
    );
    let level = |x: Option<f64>, valid: bool| match x {
        Some(_) if !valid => format!("{} (invalid)", opt(x, 3)),
        _ => opt(x, 3),
    };
    for i in &doc.influence {
        out.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            i.parameter,
            level(i.low, i.low_valid),
            level(i.high, i.high_valid),
            if i.negligible { "yes" } else { "no" }
        ));
    }
    out
}

fn claims(doc: &PhysicsDocument) -> String {
    let ids: Vec<&String> = doc.baseline.claims.keys().collect();
    let mut out = String::from(
        "## The Section 5 claims per variant\n\nAs docs/report.md judges them: R reproduced, \
         N not reproduced, I inconclusive, – not measurable.\n\n| claim |",
    );
    for v in all(doc) {
        out.push_str(&format!(" {} |", v.name));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(doc.variants.len() + 1));
    out.push('\n');
    for id in ids {
        out.push_str(&format!("| `{id}` |"));
        for v in all(doc) {
            let mark = match v.claims.get(id) {
                Some(Outcome::Reproduced) => "R",
                Some(Outcome::NotReproduced) => "N",
                Some(Outcome::Inconclusive) => "I",
                Some(Outcome::NotMeasurable) | None => "–",
            };
            out.push_str(&format!(" {mark} |"));
        }
        out.push('\n');
    }
    out
}

fn knockdowns(doc: &PhysicsDocument) -> String {
    let mut out = String::from(
        "## Knockdown classes on flat ground\n\nPer head, the share of the start bank's \
         knockdown trials resting in each class (H head, L left, R right, B back, U upright).\n\n\
         | variant | original | vertical | round |\n|---|---|---|---|\n",
    );
    for v in all(doc) {
        out.push_str(&format!("| {} |", v.name));
        for head in Head::ALL {
            let cell = v.knockdown_classes.get(&head).map_or("–".to_owned(), |k| {
                let parts: Vec<String> = [
                    (Posture::Head, "H"),
                    (Posture::Left, "L"),
                    (Posture::Right, "R"),
                    (Posture::Back, "B"),
                    (Posture::Upright, "U"),
                ]
                .iter()
                .map(|(p, l)| format!("{l} {:.2}", k.shares.get(p).copied().unwrap_or(0.0)))
                .collect();
                let diverged = if k.diverged > 0 {
                    format!(" ({} diverged)", k.diverged)
                } else {
                    String::new()
                };
                parts.join(" ") + &diverged
            });
            out.push_str(&format!(" {cell} |"));
        }
        out.push('\n');
    }
    out
}
