//! The qualitative claims of the paper's Section 5, each as a check computed from the results.
//! Thresholds that turn the paper's words ("most cases", "to a large extent", "about half")
//! into numbers are fixed here and in docs/report.md, not tuned to the outcome.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use super::GridResults;
use super::table2::{Table2, head_letter};
use crate::diversity::Sequence;
use crate::primitives::indices;
use crate::robot::{Head, Posture};
use crate::robustness::stability;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Reproduced,
    NotReproduced,
    NotMeasurable,
}

impl Outcome {
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Reproduced => "reproduced",
            Outcome::NotReproduced => "not reproduced",
            Outcome::NotMeasurable => "not measurable here",
        }
    }
    fn from(holds: bool) -> Outcome {
        if holds {
            Outcome::Reproduced
        } else {
            Outcome::NotReproduced
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    pub id: String,
    pub claim: String,
    pub outcome: Outcome,
    pub evidence: String,
}

fn claim(id: &str, text: &str, outcome: Outcome, evidence: String) -> Claim {
    Claim {
        id: id.into(),
        claim: text.into(),
        outcome,
        evidence,
    }
}

/// "Most cases": at least this share of the vocabularies.
pub const MOST: f64 = 2.0 / 3.0;
/// "To a large extent" / "strongly related": at least this overlap.
pub const LARGE_OVERLAP: f64 = 0.5;
/// "About half": a share within this band.
pub const ABOUT_HALF: (f64, f64) = (0.3, 0.7);

/// The flat solution lists of one vocabulary: (head, position) → sequences, reachable only.
fn solutions(results: &GridResults, vocabulary: &str) -> BTreeMap<(Head, Posture), Vec<Sequence>> {
    let mut out = BTreeMap::new();
    for &head in &results.heads {
        if let Some(c) = results.flat_cell(vocabulary, head) {
            for (posture, p) in &c.cell.initial_positions {
                if p.reachable {
                    out.insert((head, *posture), p.solutions.clone());
                }
            }
        }
    }
    out
}

/// Pooled over vocabularies: of the solutions of `a`, how many are also solutions of `b`.
fn pooled_containment(
    results: &GridResults,
    a: (Head, Posture),
    b: (Head, Posture),
) -> Option<(usize, usize)> {
    let (mut inside, mut total) = (0, 0);
    let mut any = false;
    for v in &results.vocabularies {
        let s = solutions(results, v);
        let (Some(sa), Some(sb)) = (s.get(&a), s.get(&b)) else {
            continue;
        };
        any = true;
        let set_b: BTreeSet<&Sequence> = sb.iter().collect();
        total += sa.len();
        inside += sa.iter().filter(|x| set_b.contains(x)).count();
    }
    any.then_some((inside, total))
}

fn share(x: (usize, usize)) -> Option<f64> {
    (x.1 > 0).then(|| x.0 as f64 / x.1 as f64)
}

/// Reachable positions of a head on flat ground (the same for every vocabulary).
fn reachable(results: &GridResults, head: Head) -> Option<BTreeSet<Posture>> {
    results.vocabularies.iter().find_map(|v| {
        results.flat_cell(v, head).map(|c| {
            c.cell
                .initial_positions
                .iter()
                .filter(|(_, p)| p.reachable)
                .map(|(k, _)| *k)
                .collect()
        })
    })
}

fn fmt_set(s: &BTreeSet<Posture>) -> String {
    let v: Vec<String> = s.iter().map(|p| p.to_string()).collect();
    format!("{{{}}}", v.join(", "))
}

/// Every check, in the order of the paper's Section 5.
pub fn check(results: &GridResults, table: &Table2) -> Vec<Claim> {
    vec![
        resting_positions(results),
        flx_raises_bdi(table),
        stability_kinds(results),
        vertical_position_stability(results),
        form_and_position_stable_use_flx0(results),
        round_within_original(results),
        original_right_vertical_left(results),
        original_left_valid_for_back(results),
        original_right_half_head(results),
        vertical_back_equals_right(results),
        slopes_original_round_robust(table),
        bdi_over_10_learns_within_100(table),
        learning_and_positions(results, table),
    ]
}

fn resting_positions(results: &GridResults) -> Claim {
    let text = "The vertical head cannot roll onto its back; the round head can neither stand on \
                its head nor lie on its back.";
    let (Some(v), Some(r)) = (
        reachable(results, Head::Vertical),
        reachable(results, Head::Round),
    ) else {
        return claim(
            "resting_positions",
            text,
            Outcome::NotMeasurable,
            "the grid lacks the vertical or the round head's flat cells".into(),
        );
    };
    let o = reachable(results, Head::Original).unwrap_or_default();
    let holds =
        !v.contains(&Posture::Back) && !r.contains(&Posture::Head) && !r.contains(&Posture::Back);
    claim(
        "resting_positions",
        text,
        Outcome::from(holds),
        format!(
            "initial positions reached on flat ground: original {}, vertical {}, round {}",
            fmt_set(&o),
            fmt_set(&v),
            fmt_set(&r)
        ),
    )
}

fn flx_raises_bdi(table: &Table2) -> Claim {
    let text = "Flx > 0 gives a higher BDI (a primitive with Don't-Care occurs in many variants).";
    let mut parts = Vec::new();
    let mut holds = true;
    let mut measurable = false;
    for &head in &table.heads {
        let letter = head_letter(head);
        let (mut zero, mut positive) = (Vec::new(), Vec::new());
        for row in table.values.values() {
            if let Some(b) = row.bdi.get(letter) {
                if row.flx == 0.0 {
                    zero.push(*b);
                } else {
                    positive.push(*b);
                }
            }
        }
        if zero.is_empty() || positive.is_empty() {
            continue;
        }
        measurable = true;
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (mz, mp) = (mean(&zero), mean(&positive));
        holds &= mp > mz;
        parts.push(format!(
            "{head}: mean BDI {mp:.2} over {} vocabularies with Flx > 0 vs {mz:.2} over {} with Flx = 0",
            positive.len(),
            zero.len()
        ));
    }
    if !measurable {
        return claim(
            "flx_raises_bdi",
            text,
            Outcome::NotMeasurable,
            "needs vocabularies with Flx = 0 and Flx > 0 and their BDI".into(),
        );
    }
    claim(
        "flx_raises_bdi",
        text,
        Outcome::from(holds),
        parts.join("; "),
    )
}

/// One vocabulary's stable sequences, each written "a → b → c".
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityLists {
    pub position_stable: Vec<String>,
    pub form_stable: Vec<String>,
    pub form_and_position_stable: Vec<String>,
}

/// The stability classes of every vocabulary's flat solutions across the grid's heads.
pub fn stability_lists(results: &GridResults) -> BTreeMap<String, StabilityLists> {
    results
        .vocabularies
        .iter()
        .map(|v| {
            let st = stability(&solutions(results, v));
            let pick = |f: fn(&crate::robustness::Stability) -> bool| {
                st.iter()
                    .filter(|(_, s)| f(s))
                    .map(|(seq, _)| seq.join(" → "))
                    .collect()
            };
            (
                v.clone(),
                StabilityLists {
                    position_stable: pick(|s| s.position_stable),
                    form_stable: pick(|s| s.form_stable),
                    form_and_position_stable: pick(|s| s.form_and_position_stable),
                },
            )
        })
        .collect()
}

/// Stability classes of every vocabulary's flat solutions.
fn stability_counts(results: &GridResults) -> BTreeMap<String, (usize, usize, usize)> {
    results
        .vocabularies
        .iter()
        .map(|v| {
            let st = stability(&solutions(results, v));
            let count =
                |f: fn(&crate::robustness::Stability) -> bool| st.values().filter(|s| f(s)).count();
            (
                v.clone(),
                (
                    count(|s| s.position_stable),
                    count(|s| s.form_stable),
                    count(|s| s.form_and_position_stable),
                ),
            )
        })
        .collect()
}

fn stability_kinds(results: &GridResults) -> Claim {
    let text = "Some solutions are position stable (every initial position of one head), some \
                form stable (one position, every head reaching it), and some even form and \
                position stable (every head and position).";
    if results.heads.len() < 2 {
        return claim(
            "stability_kinds",
            text,
            Outcome::NotMeasurable,
            "needs at least two heads".into(),
        );
    }
    let counts = stability_counts(results);
    let any = |k: usize| {
        counts.values().any(|c| match k {
            0 => c.0 > 0,
            1 => c.1 > 0,
            _ => c.2 > 0,
        })
    };
    let evidence: Vec<String> = counts
        .iter()
        .map(|(v, c)| {
            format!(
                "{v}: {} position, {} form, {} form-and-position",
                c.0, c.1, c.2
            )
        })
        .collect();
    claim(
        "stability_kinds",
        text,
        Outcome::from(any(0) && any(1) && any(2)),
        format!("stable sequences per vocabulary: {}", evidence.join("; ")),
    )
}

fn vertical_position_stability(results: &GridResults) -> Claim {
    let text = "Only the vertical head supports position stability for all vocabularies.";
    if !results.heads.contains(&Head::Vertical) {
        return claim(
            "vertical_position_stability",
            text,
            Outcome::NotMeasurable,
            "no vertical head in the grid".into(),
        );
    }
    let mut per_head = BTreeMap::new();
    for &head in &results.heads {
        let supported = results
            .vocabularies
            .iter()
            .filter(|v| {
                let s = solutions(results, v);
                let lists: Vec<&Vec<Sequence>> = s
                    .iter()
                    .filter(|((h, _), _)| *h == head)
                    .map(|(_, l)| l)
                    .collect();
                let Some(first) = lists.first() else {
                    return false;
                };
                first
                    .iter()
                    .any(|seq| lists.iter().all(|l| l.contains(seq)))
            })
            .count();
        per_head.insert(head, supported);
    }
    let n = results.vocabularies.len();
    let holds = per_head[&Head::Vertical] == n
        && per_head.iter().all(|(h, c)| *h == Head::Vertical || *c < n);
    let evidence: Vec<String> = per_head
        .iter()
        .map(|(h, c)| format!("{h}: {c} of {n}"))
        .collect();
    claim(
        "vertical_position_stability",
        text,
        Outcome::from(holds),
        format!(
            "vocabularies with a position-stable solution: {}",
            evidence.join(", ")
        ),
    )
}

fn form_and_position_stable_use_flx0(results: &GridResults) -> Claim {
    let text = "Sequences stable in only one way involve primitives with Flx ≥ 0, but the \
                primitives of form-and-position-stable sequences all have Flx = 0.";
    let mut total = 0;
    let mut with_dont_care = Vec::new();
    for v in &results.vocabularies {
        let Some(def) = results.definitions.get(v) else {
            continue;
        };
        let flx_of = |name: &str| {
            def.primitives()
                .iter()
                .find(|p| p.name == name)
                .map(|p| indices::flx(&p.motors).value())
        };
        for (seq, st) in stability(&solutions(results, v)) {
            if !st.form_and_position_stable {
                continue;
            }
            total += 1;
            if seq.iter().any(|p| flx_of(p).is_none_or(|f| f > 0.0)) {
                with_dont_care.push(format!("{v}: {}", seq.join(" → ")));
            }
        }
    }
    if total == 0 || results.heads.len() < 2 {
        return claim(
            "fps_sequences_use_flx0",
            text,
            Outcome::NotMeasurable,
            "no form-and-position-stable sequence in these results".into(),
        );
    }
    let shown: Vec<&String> = with_dont_care.iter().take(5).collect();
    claim(
        "fps_sequences_use_flx0",
        text,
        Outcome::from(with_dont_care.is_empty()),
        format!(
            "{total} form-and-position-stable sequences, {} of them with a Flx > 0 primitive{}",
            with_dont_care.len(),
            if shown.is_empty() {
                String::new()
            } else {
                format!(
                    " (e.g. {})",
                    shown
                        .iter()
                        .map(|s| s.as_str())
                        .collect::<Vec<_>>()
                        .join("; ")
                )
            }
        ),
    )
}

/// Pooled containment of `a`'s solutions in `b`'s over every position both heads reach.
fn head_containment(results: &GridResults, a: Head, b: Head) -> Option<(usize, usize)> {
    let mut acc = (0, 0);
    let mut any = false;
    for p in Posture::FALLEN {
        if let Some(x) = pooled_containment(results, (a, p), (b, p)) {
            any = true;
            acc.0 += x.0;
            acc.1 += x.1;
        }
    }
    any.then_some(acc)
}

fn round_within_original(results: &GridResults) -> Claim {
    let text = "The solutions for the round head intersect to a large extent with those of the \
                original head.";
    match head_containment(results, Head::Round, Head::Original).filter(|x| x.1 > 0) {
        None => claim(
            "round_within_original",
            text,
            Outcome::NotMeasurable,
            "no round-head solutions at positions the original head reaches".into(),
        ),
        Some(x) => claim(
            "round_within_original",
            text,
            Outcome::from(share(x).unwrap_or(0.0) >= LARGE_OVERLAP),
            format!(
                "{} of {} round-head solutions ({:.0}%) are also solutions for the original \
                 head at the same position (threshold {:.0}%)",
                x.0,
                x.1,
                100.0 * share(x).unwrap_or(0.0),
                100.0 * LARGE_OVERLAP
            ),
        ),
    }
}

/// A containment claim between two (head, position) solution lists.
fn containment_claim(
    results: &GridResults,
    id: &str,
    text: &str,
    a: (Head, Posture),
    b: (Head, Posture),
    holds: impl Fn(f64) -> bool,
    rule: &str,
) -> Claim {
    match pooled_containment(results, a, b).filter(|x| x.1 > 0) {
        None => claim(
            id,
            text,
            Outcome::NotMeasurable,
            format!(
                "no solutions for {} {} where {} {} is reachable",
                a.0, a.1, b.0, b.1
            ),
        ),
        Some(x) => {
            let s = share(x).unwrap_or(0.0);
            claim(
                id,
                text,
                Outcome::from(holds(s)),
                format!(
                    "{} of {} solutions for {} {} ({:.0}%) are also solutions for {} {}, pooled \
                     over the vocabularies ({rule})",
                    x.0,
                    x.1,
                    a.0,
                    a.1,
                    100.0 * s,
                    b.0,
                    b.1
                ),
            )
        }
    }
}

fn original_right_vertical_left(results: &GridResults) -> Claim {
    containment_claim(
        results,
        "original_right_vertical_left",
        "The solutions for Right of the original head are strongly related to those for Left \
         of the vertical head.",
        (Head::Original, Posture::Right),
        (Head::Vertical, Posture::Left),
        |s| s >= LARGE_OVERLAP,
        "reproduced at ≥ 50%",
    )
}

fn original_left_valid_for_back(results: &GridResults) -> Claim {
    containment_claim(
        results,
        "original_left_valid_for_back",
        "For the original head all solutions for Left are also valid for Back.",
        (Head::Original, Posture::Left),
        (Head::Original, Posture::Back),
        |s| s == 1.0,
        "reproduced at 100%",
    )
}

fn original_right_half_head(results: &GridResults) -> Claim {
    containment_claim(
        results,
        "original_right_half_head",
        "For the original head about half of the solutions for Right are valid for Head.",
        (Head::Original, Posture::Right),
        (Head::Original, Posture::Head),
        |s| (ABOUT_HALF.0..=ABOUT_HALF.1).contains(&s),
        "reproduced between 30% and 70%",
    )
}

fn vertical_back_equals_right(results: &GridResults) -> Claim {
    let text = "For the vertical head the solutions for Back are identical to those for Right.";
    let id = "vertical_back_equals_right";
    let ab = pooled_containment(
        results,
        (Head::Vertical, Posture::Back),
        (Head::Vertical, Posture::Right),
    );
    let ba = pooled_containment(
        results,
        (Head::Vertical, Posture::Right),
        (Head::Vertical, Posture::Back),
    );
    match (ab, ba) {
        (Some(ab), Some(ba)) if ab.1 + ba.1 > 0 => claim(
            id,
            text,
            Outcome::from(ab.0 == ab.1 && ba.0 == ba.1),
            format!(
                "{} of {} Back solutions are Right solutions and {} of {} Right solutions are \
                 Back solutions",
                ab.0, ab.1, ba.0, ba.1
            ),
        ),
        _ => claim(
            id,
            text,
            Outcome::NotMeasurable,
            "the vertical head does not reach Back here (or has no solutions there); the \
             paper itself says it cannot roll onto its back"
                .into(),
        ),
    }
}

fn slopes_original_round_robust(table: &Table2) -> Claim {
    let text = "On inclines the original and the round head perform equal or better than the \
                vertical head in most cases, whatever the vocabulary.";
    let id = "slopes_original_round_robust";
    let get = |row: &super::table2::RowValues, h: Head| {
        row.robustness
            .get(head_letter(h))
            .map(|r| r.share.unwrap_or(0.0))
    };
    let mut compared = 0;
    let (mut o_ok, mut r_ok) = (0, 0);
    let mut parts = Vec::new();
    for (v, row) in &table.values {
        let (Some(o), Some(vv), Some(r)) = (
            get(row, Head::Original),
            get(row, Head::Vertical),
            get(row, Head::Round),
        ) else {
            continue;
        };
        compared += 1;
        o_ok += usize::from(o >= vv);
        r_ok += usize::from(r >= vv);
        parts.push(format!("{v}: O {o:.2}, V {vv:.2}, R {r:.2}"));
    }
    if compared == 0 {
        return claim(
            id,
            text,
            Outcome::NotMeasurable,
            "needs slope cells for all three heads".into(),
        );
    }
    let most = (MOST * compared as f64).ceil() as usize;
    claim(
        id,
        text,
        Outcome::from(o_ok >= most && r_ok >= most),
        format!(
            "robustness share on the slopes: {}; original ≥ vertical in {o_ok} and round ≥ \
             vertical in {r_ok} of {compared} vocabularies (\"most\": ≥ {most})",
            parts.join("; ")
        ),
    )
}

fn bdi_over_10_learns_within_100(table: &Table2) -> Claim {
    let text = "A BDI > 10 guarantees 100% success within 100 episodes, whereas vocabularies \
                with a lower BDI often never reach 100%.";
    let id = "bdi_over_10_learns_within_100";
    let (mut high, mut high_ok, mut low, mut low_never) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    for (v, row) in &table.values {
        for (letter, lp) in &row.lp {
            let Some(bdi) = row.bdi.get(letter) else {
                continue;
            };
            let within = lp.per_seed.iter().all(|(e, _)| e.is_some_and(|e| e <= 100));
            if *bdi > 10.0 {
                high += 1;
                if within {
                    high_ok += 1;
                } else {
                    failures.push(format!(
                        "{v}/{letter} (BDI {bdi:.1}, {} of {} seeds at 100%)",
                        lp.seeds_full_success, lp.seeds
                    ));
                }
            } else {
                low += 1;
                low_never += usize::from(lp.seeds_full_success < lp.seeds);
            }
        }
    }
    if high == 0 {
        return claim(
            id,
            text,
            Outcome::NotMeasurable,
            "no (vocabulary, head) with BDI > 10 and learning results".into(),
        );
    }
    claim(
        id,
        text,
        Outcome::from(high_ok == high),
        format!(
            "{high_ok} of {high} (vocabulary, head) pairs with BDI > 10 reached 100% greedy \
             success within 100 episodes in every seed{}; of {low} pairs with BDI ≤ 10, {low_never} \
             had a seed that never reached 100%",
            if failures.is_empty() {
                String::new()
            } else {
                format!(" (not: {})", failures.join(", "))
            }
        ),
    )
}

fn learning_and_positions(results: &GridResults, table: &Table2) -> Claim {
    let text = "For Flx = 0 vocabularies learning is faster the fewer initial positions a head \
                has (round best, original poorest); for Flx ≫ 0 it is the other way round.";
    let id = "learning_and_positions";
    let positions: BTreeMap<Head, usize> = results
        .heads
        .iter()
        .filter_map(|&h| reachable(results, h).map(|r| (h, r.len())))
        .collect();
    if positions.len() < 2 {
        return claim(id, text, Outcome::NotMeasurable, "needs two heads".into());
    }
    let max_flx = table.values.values().map(|r| r.flx).fold(0.0, f64::max);
    // Does mean episodes to full success grow (or shrink) with the head's number of positions?
    let trend = |row: &super::table2::RowValues, rising: bool| {
        let mut pts: Vec<(usize, f64)> = positions
            .iter()
            .filter_map(|(h, n)| {
                row.lp
                    .get(head_letter(*h))
                    .map(|l| (*n, l.mean_episodes_to_full_success))
            })
            .collect();
        pts.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        pts.windows(2).all(|w| {
            w[0].0 == w[1].0
                || if rising {
                    w[0].1 <= w[1].1
                } else {
                    w[0].1 >= w[1].1
                }
        })
    };
    let (mut zero, mut zero_ok, mut high, mut high_ok) = (0, 0, 0, 0);
    let mut parts = Vec::new();
    for (v, row) in &table.values {
        if row.lp.len() < 2 {
            continue;
        }
        let lp: Vec<String> = row
            .lp
            .iter()
            .map(|(l, x)| format!("{l} {:.1}", x.mean_episodes_to_full_success))
            .collect();
        if row.flx == 0.0 {
            zero += 1;
            zero_ok += usize::from(trend(row, true));
            parts.push(format!("{v} (Flx 0): {}", lp.join(", ")));
        } else if row.flx == max_flx {
            high += 1;
            high_ok += usize::from(trend(row, false));
            parts.push(format!("{v} (Flx {:.2}): {}", row.flx, lp.join(", ")));
        }
    }
    if zero == 0 || high == 0 {
        return claim(
            id,
            text,
            Outcome::NotMeasurable,
            "needs learning results of Flx = 0 and highest-Flx vocabularies on several heads"
                .into(),
        );
    }
    let counts: Vec<String> = positions.iter().map(|(h, n)| format!("{h} {n}")).collect();
    claim(
        id,
        text,
        Outcome::from(zero_ok == zero && high_ok == high),
        format!(
            "initial positions: {}; mean episodes to full success: {}; the Flx = 0 trend holds \
             for {zero_ok} of {zero}, the reversed trend for {high_ok} of {high} highest-Flx \
             vocabularies",
            counts.join(", "),
            parts.join("; ")
        ),
    )
}
