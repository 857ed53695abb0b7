//! The qualitative claims of the paper's Section 5, each as a check computed from the results.
//! Thresholds that turn the paper's words ("most cases", "to a large extent", "about half")
//! into numbers are fixed here and in docs/report.md, not tuned to the outcome.

use std::collections::{BTreeMap, BTreeSet};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::facts::GridFacts;
use super::stats::{quantile, spearman};
use super::table2::{BOOTSTRAP_SEED, LearningValue, RhoInterval, Table2, head_letter};
use crate::diversity::{Sequence, legal};
use crate::primitives::indices;
use crate::robot::{Head, Posture};
use crate::robustness::stability;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Reproduced,
    NotReproduced,
    /// A bootstrap interval that contains the value the claim is judged against.
    Inconclusive,
    NotMeasurable,
}

impl Outcome {
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Reproduced => "reproduced",
            Outcome::NotReproduced => "not reproduced",
            Outcome::Inconclusive => "inconclusive",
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
    /// The numbers behind the evidence in structured form, where a claim has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub details: Option<serde_json::Value>,
}

fn claim(id: &str, text: &str, outcome: Outcome, evidence: String) -> Claim {
    Claim {
        id: id.into(),
        claim: text.into(),
        outcome,
        evidence,
        details: None,
    }
}

impl Claim {
    fn with_details(mut self, details: impl Serialize) -> Claim {
        self.details = Some(serde_json::to_value(details).expect("claim details serialise"));
        self
    }
}

/// "Most cases": at least this share of the vocabularies.
pub const MOST: f64 = 2.0 / 3.0;
/// "To a large extent" / "strongly related": at least this overlap.
pub const LARGE_OVERLAP: f64 = 0.5;
/// "About half": a share within this band.
pub const ABOUT_HALF: (f64, f64) = (0.3, 0.7);
/// "BDI > 10 guarantees success in not more than 100 episodes": the BDI and the episodes.
pub const HIGH_BDI: f64 = 10.0;
pub const WITHIN_EPISODES: usize = 100;
/// Bootstrap replicates of `bdi_predicts_learning_scale_free`.
pub const SCALE_FREE_REPLICATES: usize = 2000;
/// Its generator's seed: fixed (Table 2's bootstrap seed + 1), so the report stays a pure
/// function of the results.
pub const SCALE_FREE_SEED: u64 = BOOTSTRAP_SEED + 1;

/// "Most" of `n`: at least ⌈MOST · n⌉.
fn most(n: usize) -> usize {
    (MOST * n as f64).ceil() as usize
}

/// Every vocabulary's flat solution lists: vocabulary → (head, position) → sequences.
type Lists = BTreeMap<String, BTreeMap<(Head, Posture), Vec<Sequence>>>;

fn all_solutions(results: &GridFacts) -> Lists {
    results
        .vocabularies
        .iter()
        .map(|v| (v.clone(), solutions(results, v)))
        .collect()
}

/// The flat solution lists of one vocabulary: (head, position) → sequences, reachable only.
fn solutions(results: &GridFacts, vocabulary: &str) -> BTreeMap<(Head, Posture), Vec<Sequence>> {
    results
        .heads
        .iter()
        .filter_map(|&head| results.flat_solutions(vocabulary, head).map(|l| (head, l)))
        .flat_map(|(head, lists)| lists.into_iter().map(move |(p, l)| ((head, p), l)))
        .collect()
}

/// Of the sequences of `a`, how many are also in `b`: (inside, total).
fn contained(a: &[Sequence], b: &[Sequence]) -> (usize, usize) {
    let set_b: BTreeSet<&Sequence> = b.iter().collect();
    (a.iter().filter(|x| set_b.contains(x)).count(), a.len())
}

/// Pooled over vocabularies: of the solutions of `a`, how many are also solutions of `b`.
fn pooled_containment(
    lists: &Lists,
    a: (Head, Posture),
    b: (Head, Posture),
) -> Option<(usize, usize)> {
    let (mut inside, mut total) = (0, 0);
    let mut any = false;
    for s in lists.values() {
        let (Some(sa), Some(sb)) = (s.get(&a), s.get(&b)) else {
            continue;
        };
        any = true;
        let (i, t) = contained(sa, sb);
        inside += i;
        total += t;
    }
    any.then_some((inside, total))
}

fn share(x: (usize, usize)) -> Option<f64> {
    (x.1 > 0).then(|| x.0 as f64 / x.1 as f64)
}

fn fmt_set(s: &BTreeSet<Posture>) -> String {
    let v: Vec<String> = s.iter().map(|p| p.to_string()).collect();
    format!("{{{}}}", v.join(", "))
}

/// Every check, in the order of the paper's Section 5.
pub fn check(results: &GridFacts, table: &Table2) -> Vec<Claim> {
    let lists = all_solutions(results);
    vec![
        resting_positions(results),
        flx_raises_bdi(table),
        stability_kinds(results),
        vertical_position_stability(results),
        form_and_position_stable_use_flx0(results),
        round_within_original(&lists),
        original_right_vertical_left(&lists),
        original_left_valid_for_back(&lists),
        original_right_half_head(&lists),
        vertical_back_equals_right(&lists),
        slopes_original_round_robust(table),
        bdi_over_10_learns_within_100(table),
        bdi_predicts_learning_scale_free(table),
        learning_and_positions(results, table),
    ]
}

fn resting_positions(results: &GridFacts) -> Claim {
    let text = "The vertical head cannot roll onto its back; the round head can neither stand on \
                its head nor lie on its back.";
    let (Some(v), Some(r)) = (
        results.reachable(Head::Vertical),
        results.reachable(Head::Round),
    ) else {
        return claim(
            "resting_positions",
            text,
            Outcome::NotMeasurable,
            "the grid lacks the vertical or the round head's flat cells".into(),
        );
    };
    let o = results.reachable(Head::Original).unwrap_or_default();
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
    let id = "flx_raises_bdi";
    let mut parts = Vec::new();
    let (mut compared, mut raised) = (0, 0);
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
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (mz, mp) = (mean(&zero), mean(&positive));
        compared += 1;
        raised += usize::from(mp > mz);
        parts.push(format!(
            "{head}: mean BDI {mp:.2} over {} vocabularies with Flx > 0 vs {mz:.2} over {} with \
             Flx = 0 (higher: {})",
            positive.len(),
            zero.len(),
            if mp > mz { "yes" } else { "no" }
        ));
    }
    if compared == 0 {
        return claim(
            id,
            text,
            Outcome::NotMeasurable,
            "needs vocabularies with Flx = 0 and Flx > 0 and their BDI".into(),
        );
    }
    let need = most(compared);
    claim(
        id,
        text,
        Outcome::from(raised >= need),
        format!(
            "{}; Flx > 0 gives the higher mean BDI for {raised} of {compared} heads (\"generally\" \
             = most: ≥ {need}; every head: {})",
            parts.join("; "),
            if raised == compared { "yes" } else { "no" }
        ),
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
pub fn stability_lists(results: &GridFacts) -> BTreeMap<String, StabilityLists> {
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
fn stability_counts(results: &GridFacts) -> BTreeMap<String, (usize, usize, usize)> {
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

fn stability_kinds(results: &GridFacts) -> Claim {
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

fn vertical_position_stability(results: &GridFacts) -> Claim {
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

fn form_and_position_stable_use_flx0(results: &GridFacts) -> Claim {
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
fn head_containment(lists: &Lists, a: Head, b: Head) -> Option<(usize, usize)> {
    let mut acc = (0, 0);
    let mut any = false;
    for p in Posture::FALLEN {
        if let Some(x) = pooled_containment(lists, (a, p), (b, p)) {
            any = true;
            acc.0 += x.0;
            acc.1 += x.1;
        }
    }
    any.then_some(acc)
}

fn round_within_original(lists: &Lists) -> Claim {
    let text = "The solutions for the round head intersect to a large extent with those of the \
                original head.";
    match head_containment(lists, Head::Round, Head::Original).filter(|x| x.1 > 0) {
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

/// One vocabulary's containment of `a`'s solutions in `b`'s: (inside, total) on the raw lists
/// and on the step-1-legal lists (BDI step 1: repeats and sequences ending with a shorter
/// solution of the same list dropped), and whether each shows the relation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Containment {
    pub raw: (usize, usize),
    pub legal: (usize, usize),
    pub shows_raw: bool,
    pub shows_legal: bool,
}

/// `details` of a vocabulary-dependent containment claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContainmentDetails {
    pub rule: String,
    /// Vocabularies where `b` is reachable and `a` has solutions.
    pub per_vocabulary: BTreeMap<String, Containment>,
    pub shown_raw: usize,
    pub shown_legal: usize,
    pub pooled_raw: (usize, usize),
    pub pooled_legal: (usize, usize),
    /// The earlier rule: the relation on the raw lists pooled over the vocabularies.
    pub pooled_rule_holds: bool,
}

/// Per vocabulary where both positions are reachable and `a` has solutions.
fn containments(
    lists: &Lists,
    a: (Head, Posture),
    b: (Head, Posture),
    holds: &impl Fn(f64) -> bool,
) -> BTreeMap<String, Containment> {
    let shows = |x: (usize, usize)| share(x).is_some_and(holds);
    lists
        .iter()
        .filter_map(|(v, s)| {
            let (sa, sb) = (s.get(&a)?, s.get(&b)?);
            if sa.is_empty() {
                return None;
            }
            let raw = contained(sa, sb);
            let legal = contained(&legal(sa), &legal(sb));
            Some((
                v.clone(),
                Containment {
                    raw,
                    legal,
                    shows_raw: shows(raw),
                    shows_legal: shows(legal),
                },
            ))
        })
        .collect()
}

fn pct(x: (usize, usize)) -> String {
    format!(
        "{} of {} ({:.0}%)",
        x.0,
        x.1,
        100.0 * share(x).unwrap_or(0.0)
    )
}

/// A containment claim the paper words as vocabulary-dependent ("depending on the chosen
/// vocabulary", "sometimes"): reproduced when at least one vocabulary shows it on the raw lists.
fn vocabulary_containment(
    lists: &Lists,
    id: &str,
    text: &str,
    a: (Head, Posture),
    b: (Head, Posture),
    holds: impl Fn(f64) -> bool,
    rule: &str,
) -> Claim {
    let per = containments(lists, a, b, &holds);
    if per.is_empty() {
        return claim(
            id,
            text,
            Outcome::NotMeasurable,
            format!(
                "no solutions for {} {} where {} {} is reachable",
                a.0, a.1, b.0, b.1
            ),
        );
    }
    let sum = |f: fn(&Containment) -> (usize, usize)| {
        per.values()
            .map(f)
            .fold((0, 0), |acc, x| (acc.0 + x.0, acc.1 + x.1))
    };
    let (pooled_raw, pooled_legal) = (sum(|c| c.raw), sum(|c| c.legal));
    let shown_raw = per.values().filter(|c| c.shows_raw).count();
    let shown_legal = per.values().filter(|c| c.shows_legal).count();
    let pooled_rule_holds = share(pooled_raw).is_some_and(&holds);
    let n = per.len();
    let each: Vec<String> = per
        .iter()
        .map(|(v, c)| format!("{v} {} / {}", pct(c.raw), pct(c.legal)))
        .collect();
    let evidence = format!(
        "solutions for {} {} that are also solutions for {} {} ({rule} shows it): shown by \
         {shown_raw} of {n} vocabularies on the raw lists, {shown_legal} of {n} on the \
         step-1-legal lists; per vocabulary, raw / legal: {}; pooled over the vocabularies: raw \
         {}, legal {}; the old pooled rule (raw, pooled) gives: {}",
        a.0,
        a.1,
        b.0,
        b.1,
        each.join(", "),
        pct(pooled_raw),
        pct(pooled_legal),
        Outcome::from(pooled_rule_holds).label()
    );
    claim(id, text, Outcome::from(shown_raw >= 1), evidence).with_details(ContainmentDetails {
        rule: rule.to_owned(),
        per_vocabulary: per,
        shown_raw,
        shown_legal,
        pooled_raw,
        pooled_legal,
        pooled_rule_holds,
    })
}

fn original_right_vertical_left(lists: &Lists) -> Claim {
    vocabulary_containment(
        lists,
        "original_right_vertical_left",
        "The solutions for Right of the original head are strongly related to those for Left \
         of the vertical head (depending on the chosen vocabulary).",
        (Head::Original, Posture::Right),
        (Head::Vertical, Posture::Left),
        |s| s >= LARGE_OVERLAP,
        "≥ 50%",
    )
}

fn original_left_valid_for_back(lists: &Lists) -> Claim {
    vocabulary_containment(
        lists,
        "original_left_valid_for_back",
        "Sometimes, for the original head all solutions for Left are also valid for Back.",
        (Head::Original, Posture::Left),
        (Head::Original, Posture::Back),
        |s| s == 1.0,
        "100%",
    )
}

fn original_right_half_head(lists: &Lists) -> Claim {
    vocabulary_containment(
        lists,
        "original_right_half_head",
        "Sometimes, for the original head about half of the solutions for Right are valid for \
         Head.",
        (Head::Original, Posture::Right),
        (Head::Original, Posture::Head),
        |s| (ABOUT_HALF.0..=ABOUT_HALF.1).contains(&s),
        "30–70%",
    )
}

fn vertical_back_equals_right(lists: &Lists) -> Claim {
    let text = "For the vertical head the solutions for Back are identical to those for Right.";
    let id = "vertical_back_equals_right";
    let ab = pooled_containment(
        lists,
        (Head::Vertical, Posture::Back),
        (Head::Vertical, Posture::Right),
    );
    let ba = pooled_containment(
        lists,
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
    let mut horizons = BTreeSet::new();
    for (v, row) in &table.values {
        for (letter, lp) in &row.lp {
            let Some(bdi) = row.bdi.get(letter) else {
                continue;
            };
            let within = lp.seeds_within(WITHIN_EPISODES);
            if *bdi > HIGH_BDI {
                high += 1;
                if within == lp.per_seed.len() {
                    high_ok += 1;
                } else {
                    failures.push(format!(
                        "{v}/{letter} (BDI {bdi:.1}, {within} of {} seeds at 100% within \
                         {WITHIN_EPISODES} episodes)",
                        lp.per_seed.len()
                    ));
                }
            } else {
                low += 1;
                horizons.insert(lp.episodes);
                low_never += usize::from(lp.seeds_within(lp.episodes) < lp.per_seed.len());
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
    let low_part = if low == 0 {
        "no pair has BDI ≤ 10".to_owned()
    } else {
        let h: Vec<String> = horizons.iter().map(|e| e.to_string()).collect();
        format!(
            "{low_never} of {low} pairs with BDI ≤ 10 had a seed that did not reach 100% within \
             all its episodes ({})",
            h.join(", ")
        )
    };
    claim(
        id,
        text,
        Outcome::from(high_ok == high),
        format!(
            "{high_ok} of {high} (vocabulary, head) pairs with BDI > 10 reached 100% greedy \
             success within {WITHIN_EPISODES} episodes in every seed{}; {low_part}",
            if failures.is_empty() {
                String::new()
            } else {
                format!(" (not: {})", failures.join(", "))
            }
        ),
    )
}

/// Mean episodes to full success over the seeds `picks` (a seed that never got there counts
/// `episodes + 1`, as Table 2's LP).
fn mean_episodes(lp: &LearningValue, picks: impl Iterator<Item = usize>) -> f64 {
    let never = (lp.episodes + 1) as f64;
    let (mut sum, mut n) = (0.0, 0usize);
    for i in picks {
        sum += lp.per_seed[i].0.map_or(never, |e| e as f64);
        n += 1;
    }
    sum / n as f64
}

/// Spearman's ρ between BDI and learning speed (−mean episodes) over the given points.
fn bdi_speed_rho(points: &[(f64, f64)]) -> Option<f64> {
    let (bdi, speed): (Vec<f64>, Vec<f64>) = points.iter().map(|(b, m)| (*b, -*m)).unzip();
    spearman(&bdi, &speed)
}

fn interval(values: &[f64]) -> RhoInterval {
    RhoInterval {
        median: quantile(values, 0.5),
        low_2_5: quantile(values, 0.025),
        high_97_5: quantile(values, 0.975),
        defined: values.len(),
    }
}

/// One head's (or the mean over heads') ρ on the data and over the bootstrap replicates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RhoWithInterval {
    pub rho: Option<f64>,
    pub bootstrap: RhoInterval,
}

/// `details` of `bdi_predicts_learning_scale_free`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScaleFreeDetails {
    pub method: String,
    pub replicates: usize,
    pub seed: u64,
    /// Per head letter, over the vocabularies with a BDI and learning results.
    pub per_head: BTreeMap<String, RhoWithInterval>,
    /// A replicate's mean is defined when every head's ρ is.
    pub mean_over_heads: RhoWithInterval,
}

fn fmt_rho(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{v:.2}"))
}

fn fmt_interval(r: &RhoWithInterval) -> String {
    format!(
        "ρ {} [{}, {}] ({} of {SCALE_FREE_REPLICATES} replicates defined)",
        fmt_rho(r.rho),
        fmt_rho(r.bootstrap.low_2_5),
        fmt_rho(r.bootstrap.high_97_5),
        r.bootstrap.defined
    )
}

/// One head's vocabularies with a BDI and learning results: vocabulary → (BDI, learning).
type HeadPoints<'a> = BTreeMap<&'a str, (f64, &'a LearningValue)>;

/// The relation behind "BDI > 10 guarantees success in not more than 100 episodes" without
/// its scale: does a higher BDI go with faster learning, per head over the vocabularies?
fn bdi_predicts_learning_scale_free(table: &Table2) -> Claim {
    let text = "A higher BDI goes with faster learning (the scale-free form of \"a BDI > 10 \
                guarantees success in not more than 100 episodes\").";
    let id = "bdi_predicts_learning_scale_free";
    // Per head: vocabulary → (BDI, learning), for vocabularies with both.
    let heads: Vec<(Head, HeadPoints<'_>)> = table
        .heads
        .iter()
        .map(|&h| {
            let letter = head_letter(h);
            let points = table
                .values
                .iter()
                .filter_map(|(v, row)| {
                    let lp = row.lp.get(letter).filter(|lp| !lp.per_seed.is_empty())?;
                    Some((v.as_str(), (*row.bdi.get(letter)?, lp)))
                })
                .collect();
            (h, points)
        })
        .filter(|(_, points): &(Head, HeadPoints<'_>)| points.len() >= 3)
        .collect();
    if heads.is_empty() {
        return claim(
            id,
            text,
            Outcome::NotMeasurable,
            "needs a head with BDI and learning results for at least three vocabularies".into(),
        );
    }
    let vocabularies: Vec<&str> = heads
        .iter()
        .flat_map(|(_, p)| p.keys().copied())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let data_rho = |points: &HeadPoints<'_>| {
        let pts: Vec<(f64, f64)> = points
            .values()
            .map(|(b, lp)| (*b, mean_episodes(lp, 0..lp.per_seed.len())))
            .collect();
        bdi_speed_rho(&pts)
    };
    let point: Vec<Option<f64>> = heads.iter().map(|(_, p)| data_rho(p)).collect();
    let mean_of = |rhos: &[Option<f64>]| {
        rhos.iter()
            .copied()
            .collect::<Option<Vec<f64>>>()
            .map(|r| r.iter().sum::<f64>() / r.len() as f64)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(SCALE_FREE_SEED);
    let mut per_head: Vec<Vec<f64>> = vec![Vec::new(); heads.len()];
    let mut means = Vec::new();
    let n = vocabularies.len();
    for _ in 0..SCALE_FREE_REPLICATES {
        let drawn: Vec<&str> = (0..n)
            .map(|_| vocabularies[rng.random_range(0..n)])
            .collect();
        let mut rhos = Vec::with_capacity(heads.len());
        for (k, (_, points)) in heads.iter().enumerate() {
            let pts: Vec<(f64, f64)> = drawn
                .iter()
                .filter_map(|v| points.get(v))
                .map(|(b, lp)| {
                    let s = lp.per_seed.len();
                    let picks: Vec<usize> = (0..s).map(|_| rng.random_range(0..s)).collect();
                    (*b, mean_episodes(lp, picks.into_iter()))
                })
                .collect();
            let rho = bdi_speed_rho(&pts);
            if let Some(r) = rho {
                per_head[k].push(r);
            }
            rhos.push(rho);
        }
        if let Some(m) = mean_of(&rhos) {
            means.push(m);
        }
    }
    let mean = RhoWithInterval {
        rho: mean_of(&point),
        bootstrap: interval(&means),
    };
    let per_head: BTreeMap<String, RhoWithInterval> = heads
        .iter()
        .zip(point)
        .zip(&per_head)
        .map(|(((h, _), rho), reps)| {
            (
                head_letter(*h).to_owned(),
                RhoWithInterval {
                    rho,
                    bootstrap: interval(reps),
                },
            )
        })
        .collect();
    let outcome = match (mean.bootstrap.low_2_5, mean.bootstrap.high_97_5) {
        (Some(lo), _) if lo > 0.0 => Outcome::Reproduced,
        (_, Some(hi)) if hi < 0.0 => Outcome::NotReproduced,
        (Some(_), Some(_)) => Outcome::Inconclusive,
        _ => Outcome::NotMeasurable,
    };
    let high = heads
        .iter()
        .flat_map(|(_, p)| p.values())
        .filter(|(b, _)| *b > HIGH_BDI)
        .count();
    let pairs: usize = heads.iter().map(|(_, p)| p.len()).sum();
    let each: Vec<String> = heads
        .iter()
        .map(|(h, p)| {
            format!(
                "{h} ({} vocabularies): {}",
                p.len(),
                fmt_interval(&per_head[head_letter(*h)])
            )
        })
        .collect();
    let evidence = format!(
        "Spearman ρ between BDI and learning speed (−mean episodes to full success, never = \
         episodes + 1) over the vocabularies, with a bootstrap 95% interval ({SCALE_FREE_REPLICATES} \
         replicates, seed {SCALE_FREE_SEED}: vocabularies and each drawn one's learning seeds \
         drawn with replacement): {}; mean over heads {}; reproduced if the interval of the mean \
         lies above 0, not reproduced if below, inconclusive if it contains 0. {}",
        each.join("; "),
        fmt_interval(&mean),
        if high == pairs {
            format!(
                "All {pairs} (vocabulary, head) pairs have BDI > 10, so the literal test cannot \
                 separate them"
            )
        } else {
            format!("{high} of {pairs} (vocabulary, head) pairs have BDI > 10")
        }
    );
    claim(id, text, outcome, evidence).with_details(ScaleFreeDetails {
        method: "per head, Spearman ρ between BDI and −(mean episodes to full success) over the \
                 vocabularies; bootstrap: per replicate the vocabularies drawn with replacement \
                 (one draw for every head) and, per drawn (vocabulary, head), its learning \
                 seeds drawn with replacement; replicates with an undefined ρ are skipped"
            .into(),
        replicates: SCALE_FREE_REPLICATES,
        seed: SCALE_FREE_SEED,
        per_head,
        mean_over_heads: mean,
    })
}

fn learning_and_positions(results: &GridFacts, table: &Table2) -> Claim {
    let text = "For Flx = 0 vocabularies learning is faster the fewer initial positions a head \
                has (round best, original poorest); for Flx ≫ 0 it is the other way round.";
    let id = "learning_and_positions";
    let positions: BTreeMap<Head, usize> = results
        .heads
        .iter()
        .filter_map(|&h| results.reachable(h).map(|r| (h, r.len())))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::table2::{RankStability, RowValues};

    /// A learning result over `episodes` from the per-seed episodes to full success.
    fn learning(per_seed: &[Option<usize>], episodes: usize) -> LearningValue {
        let never = episodes + 1;
        LearningValue {
            mean_episodes_to_full_success: per_seed
                .iter()
                .map(|e| e.unwrap_or(never) as f64)
                .sum::<f64>()
                / per_seed.len() as f64,
            auc: 0.5,
            seeds_full_success: per_seed.iter().filter(|e| e.is_some()).count(),
            seeds: per_seed.len(),
            per_seed: per_seed.iter().map(|e| (*e, 0.5)).collect(),
            episodes,
        }
    }

    /// One vocabulary's row: its Flx and, per head in `Head::ALL` order, its BDI and (if
    /// given) its learning seeds over 150 episodes.
    type Row<'a> = (&'a str, f64, Vec<(f64, Option<Vec<Option<usize>>>)>);

    fn table(rows: Vec<Row<'_>>) -> Table2 {
        let mut values = BTreeMap::new();
        for (v, flx, heads) in rows {
            let mut row = RowValues {
                co: 0.0,
                flx,
                lp: BTreeMap::new(),
                bdi: BTreeMap::new(),
                robustness: BTreeMap::new(),
            };
            for (head, (bdi, seeds)) in Head::ALL.into_iter().zip(heads) {
                let letter = head_letter(head).to_owned();
                row.bdi.insert(letter.clone(), bdi);
                if let Some(seeds) = seeds {
                    row.lp.insert(letter, learning(&seeds, 150));
                }
            }
            values.insert(v.to_owned(), row);
        }
        Table2 {
            columns: Vec::new(),
            vocabularies: values.keys().cloned().collect(),
            heads: Head::ALL.to_vec(),
            ours: BTreeMap::new(),
            paper: BTreeMap::new(),
            values,
            spearman: BTreeMap::new(),
            kendall: BTreeMap::new(),
            equal_ranks: (0, 0),
            rank_stability: RankStability {
                method: String::new(),
                replicates: 0,
                seed: 0,
                rank_frequencies: BTreeMap::new(),
                spearman: BTreeMap::new(),
            },
        }
    }

    fn seq(s: &str) -> Sequence {
        s.split_whitespace().map(str::to_owned).collect()
    }

    fn list(s: &str) -> Vec<Sequence> {
        s.split('/').map(seq).collect()
    }

    #[test]
    fn most_is_two_thirds_rounded_up() {
        let got: Vec<usize> = (1..=6).map(most).collect();
        assert_eq!(got, [1, 2, 2, 3, 4, 4]);
    }

    #[test]
    fn inconclusive_is_an_outcome() {
        assert_eq!(Outcome::Inconclusive.label(), "inconclusive");
        assert_eq!(
            serde_json::to_value(Outcome::Inconclusive).unwrap(),
            serde_json::json!("inconclusive")
        );
    }

    /// docs/report.md's worked example: BDI per head (O, V, R) of one Flx = 0 vocabulary Z
    /// (27, 17, 15) and two Flx > 0 ones A (25, 23, 20) and B (27, 21, 22).
    #[test]
    fn flx_raises_bdi_on_most_heads() {
        let rows = |z_vertical: f64| {
            table(vec![
                (
                    "Z",
                    0.0,
                    vec![(27.0, None), (z_vertical, None), (15.0, None)],
                ),
                (
                    "A",
                    1.0 / 3.0,
                    vec![(25.0, None), (23.0, None), (20.0, None)],
                ),
                (
                    "B",
                    1.0 / 3.0,
                    vec![(27.0, None), (21.0, None), (22.0, None)],
                ),
            ])
        };
        // Flx > 0 means 26, 22, 21 against 27, 17, 15: higher on 2 of 3 heads.
        let c = flx_raises_bdi(&rows(17.0));
        assert_eq!(c.outcome, Outcome::Reproduced, "{}", c.evidence);
        assert!(c.evidence.contains("original: mean BDI 26.00 over 2 vocabularies with Flx > 0 vs 27.00 over 1 with Flx = 0 (higher: no)"), "{}", c.evidence);
        assert!(c.evidence.contains("for 2 of 3 heads"), "{}", c.evidence);
        assert!(
            c.evidence.contains("most: ≥ 2; every head: no"),
            "{}",
            c.evidence
        );
        // Z's vertical BDI 25 > 22: only the round head remains, 1 of 3.
        let c = flx_raises_bdi(&rows(25.0));
        assert_eq!(c.outcome, Outcome::NotReproduced, "{}", c.evidence);
        assert!(c.evidence.contains("for 1 of 3 heads"), "{}", c.evidence);
    }

    /// docs/report.md's worked example of the vocabulary-dependent containments.
    fn two_vocabularies() -> Lists {
        let a = BTreeMap::from([
            ((Head::Original, Posture::Left), list("x s / y x s")),
            ((Head::Original, Posture::Back), list("x s")),
            ((Head::Original, Posture::Right), list("x s / y x s")),
            ((Head::Vertical, Posture::Left), list("x s")),
        ]);
        let b = BTreeMap::from([
            ((Head::Original, Posture::Left), list("z s")),
            ((Head::Original, Posture::Back), list("w s")),
            ((Head::Original, Posture::Right), list("z s")),
            ((Head::Vertical, Posture::Left), list("w s")),
        ]);
        BTreeMap::from([("A".to_owned(), a), ("B".to_owned(), b)])
    }

    #[test]
    fn legal_lists_drop_sequences_ending_with_a_shorter_solution() {
        assert_eq!(legal(&list("x s / y x s / x s")), list("x s"));
    }

    #[test]
    fn containment_is_judged_per_vocabulary() {
        let lists = two_vocabularies();
        // ≥ 50%: A shows it on the raw lists (1 of 2), B does not (0 of 1); pooled 1 of 3.
        let c = original_right_vertical_left(&lists);
        assert_eq!(c.outcome, Outcome::Reproduced, "{}", c.evidence);
        for part in [
            "shown by 1 of 2 vocabularies on the raw lists, 1 of 2 on the step-1-legal lists",
            "A 1 of 2 (50%) / 1 of 1 (100%), B 0 of 1 (0%) / 0 of 1 (0%)",
            "raw 1 of 3 (33%), legal 1 of 2 (50%)",
            "the old pooled rule (raw, pooled) gives: not reproduced",
        ] {
            assert!(c.evidence.contains(part), "{part} not in {}", c.evidence);
        }
        let d = c.details.expect("details");
        assert_eq!(d["per_vocabulary"]["A"]["raw"], serde_json::json!([1, 2]));
        assert_eq!(d["per_vocabulary"]["A"]["legal"], serde_json::json!([1, 1]));
        assert_eq!(d["shown_raw"], 1);
        assert_eq!(d["pooled_rule_holds"], false);

        // All of Left valid for Back: A only on its legal list (y x s ends with x s).
        let c = original_left_valid_for_back(&lists);
        assert_eq!(c.outcome, Outcome::NotReproduced, "{}", c.evidence);
        assert!(
            c.evidence.contains(
                "shown by 0 of 2 vocabularies on the raw lists, 1 of 2 on the step-1-legal lists"
            ),
            "{}",
            c.evidence
        );
        let d = c.details.expect("details");
        assert_eq!(
            d["per_vocabulary"]["A"],
            serde_json::json!({"raw": [1, 2], "legal": [1, 1], "shows_raw": false, "shows_legal": true})
        );

        // Nobody reaches Head: nothing to compare.
        assert_eq!(
            original_right_half_head(&lists).outcome,
            Outcome::NotMeasurable
        );
    }

    /// docs/report.md's worked example: on every head BDI 30, 20, 10 with learning seeds
    /// reaching full success after {10, 30}, {40, 60} and {100, never} of 150 episodes (means
    /// 20, 50 and 125.5).
    fn ordered_world(bdi: [f64; 3]) -> Table2 {
        let seeds = [
            vec![Some(10), Some(30)],
            vec![Some(40), Some(60)],
            vec![Some(100), None],
        ];
        let rows = ["V1", "V2", "V3"]
            .into_iter()
            .zip(bdi)
            .zip(seeds)
            .map(|((v, b), s)| (v, 0.0, vec![(b, Some(s.clone())); 3]))
            .collect();
        table(rows)
    }

    #[test]
    fn scale_free_follows_the_order_of_bdi_and_learning() {
        let t = ordered_world([30.0, 20.0, 10.0]);
        assert_eq!(t.values["V3"].lp["O"].mean_episodes_to_full_success, 125.5);
        let c = bdi_predicts_learning_scale_free(&t);
        assert_eq!(c.outcome, Outcome::Reproduced, "{}", c.evidence);
        let d = c.details.clone().expect("details");
        // A vocabulary drawn twice ties on BDI but not always on its resampled speed, so a
        // replicate's ρ can fall below 1, never below 0.
        let low = |x: &serde_json::Value| x["bootstrap"]["low_2_5"].as_f64().unwrap();
        for h in ["O", "V", "R"] {
            assert_eq!(d["per_head"][h]["rho"], 1.0);
            assert!(low(&d["per_head"][h]) > 0.0, "{d}");
            assert_eq!(d["per_head"][h]["bootstrap"]["high_97_5"], 1.0);
        }
        assert_eq!(d["mean_over_heads"]["rho"], 1.0);
        assert!(low(&d["mean_over_heads"]) > 0.0, "{d}");
        assert_eq!(d["mean_over_heads"]["bootstrap"]["high_97_5"], 1.0);
        // A draw of one vocabulary three times has no ρ (1/9 of the draws).
        let defined = d["mean_over_heads"]["bootstrap"]["defined"]
            .as_u64()
            .unwrap();
        assert!((1600..2000).contains(&defined), "{defined}");
        assert!(
            c.evidence
                .contains("6 of 9 (vocabulary, head) pairs have BDI > 10")
        );
        // The same report twice.
        assert_eq!(bdi_predicts_learning_scale_free(&t), c);

        let c = bdi_predicts_learning_scale_free(&ordered_world([10.0, 20.0, 30.0]));
        assert_eq!(c.outcome, Outcome::NotReproduced, "{}", c.evidence);
        let d = c.details.expect("details");
        assert_eq!(d["mean_over_heads"]["rho"], -1.0);
        assert_eq!(d["mean_over_heads"]["bootstrap"]["low_2_5"], -1.0);
        assert!(
            d["mean_over_heads"]["bootstrap"]["high_97_5"]
                .as_f64()
                .unwrap()
                < 0.0,
            "{d}"
        );
    }

    #[test]
    fn scale_free_without_an_order_is_inconclusive() {
        // BDI 10, 20, 30, 40 against mean episodes 30, 10, 40, 20: ρ = 0.
        let seeds = [[25, 35], [5, 15], [35, 45], [15, 25]];
        let rows = ["V1", "V2", "V3", "V4"]
            .into_iter()
            .zip(seeds)
            .enumerate()
            .map(|(i, (v, s))| {
                let s: Vec<Option<usize>> = s.into_iter().map(Some).collect();
                (v, 0.0, vec![(10.0 * (i + 1) as f64, Some(s)); 3])
            })
            .collect();
        let c = bdi_predicts_learning_scale_free(&table(rows));
        assert_eq!(c.outcome, Outcome::Inconclusive, "{}", c.evidence);
        assert_eq!(c.details.expect("details")["mean_over_heads"]["rho"], 0.0);
    }

    #[test]
    fn too_few_vocabularies_are_not_measurable() {
        let t = table(vec![
            ("V1", 0.0, vec![(20.0, Some(vec![Some(5)])); 3]),
            ("V2", 0.0, vec![(10.0, Some(vec![Some(9)])); 3]),
        ]);
        assert_eq!(
            bdi_predicts_learning_scale_free(&t).outcome,
            Outcome::NotMeasurable
        );
    }

    /// docs/report.md's worked example: ten seeds reaching full success after 80, 120, 130
    /// and 140 episodes, six never (of 150): 1 of 10 within 100 episodes, 4 of 10 within 150.
    #[test]
    fn bdi_over_10_counts_seeds_within_100_episodes() {
        let mut slow = vec![Some(80), Some(120), Some(130), Some(140)];
        slow.extend([None; 6]);
        let t = table(vec![(
            "V1",
            0.0,
            vec![
                (22.4, Some(slow)),
                (12.0, Some(vec![Some(60); 10])),
                (8.0, Some(vec![Some(50), None])),
            ],
        )]);
        let c = bdi_over_10_learns_within_100(&t);
        assert_eq!(c.outcome, Outcome::NotReproduced, "{}", c.evidence);
        let high_only = bdi_over_10_learns_within_100(&table(vec![(
            "V1",
            0.0,
            vec![(22.4, Some(vec![Some(60); 2])), (12.0, None), (11.0, None)],
        )]));
        assert_eq!(high_only.outcome, Outcome::Reproduced);
        assert!(
            high_only
                .evidence
                .ends_with("in every seed; no pair has BDI ≤ 10"),
            "{}",
            high_only.evidence
        );
        assert_eq!(
            c.evidence,
            "1 of 2 (vocabulary, head) pairs with BDI > 10 reached 100% greedy success within \
             100 episodes in every seed (not: V1/O (BDI 22.4, 1 of 10 seeds at 100% within 100 \
             episodes)); 1 of 1 pairs with BDI ≤ 10 had a seed that did not reach 100% within \
             all its episodes (150)"
        );
    }
}
