//! Tests of the ensemble report on synthetic ensembles with known answers.

use std::collections::BTreeMap;

use super::null::{self, Indices, SixSets};
use super::rules::{self, Bootstrap, cliffs_delta, decide, lp_goodness};
use super::units::{HeadData, Unit};
use crate::paper::compact::CompactRun;
use crate::primitives::indices::Ratio;
use crate::report::stats::ranks_ascending;
use crate::report::table2::{COLUMNS, PAPER};
use crate::robot::{Head, Posture};
use crate::robustness::Tally;

/// What a synthetic head needs.
#[derive(Clone)]
struct HeadSpec {
    bdi: f64,
    /// Episodes to full success of every seed (`None`: never).
    episodes: Vec<Option<usize>>,
    rob: Option<f64>,
    solutions: BTreeMap<Posture, Vec<Vec<String>>>,
}

fn head_data(head: Head, spec: &HeadSpec) -> HeadData {
    HeadData {
        head,
        bdi: spec.bdi,
        episodes: 150,
        runs: spec
            .episodes
            .iter()
            .enumerate()
            .map(|(i, e)| CompactRun {
                seed_index: i,
                episodes_to_full_success: *e,
                successes: 75,
                trained: 150,
            })
            .collect(),
        rob: spec.rob.map(|r| Tally {
            tried: 1000,
            succeeded: (r * 1000.0).round() as u64,
        }),
        solutions: spec.solutions.clone(),
    }
}

fn unit(name: &str, co: Ratio, flx: Ratio, heads: [HeadSpec; 3]) -> Unit {
    Unit {
        name: name.to_owned(),
        sampled: true,
        size: 6,
        co,
        flx,
        stratum: crate::primitives::grammar::stratum_of(flx),
        primitive_flx: [
            ("a", Ratio::ZERO),
            ("b", Ratio::ZERO),
            ("c", Ratio::new(1, 6)),
            ("d", Ratio::new(2, 6)),
        ]
        .into_iter()
        .map(|(n, f)| (n.to_owned(), f))
        .collect(),
        heads: Head::ALL
            .iter()
            .zip(&heads)
            .map(|(h, s)| head_data(*h, s))
            .collect(),
    }
}

fn plain(bdi: f64, e: usize, rob: f64) -> HeadSpec {
    HeadSpec {
        bdi,
        episodes: vec![Some(e); 4],
        rob: Some(rob),
        solutions: BTreeMap::new(),
    }
}

// ---- the six-sets ----

fn paper_column(name: &str) -> Vec<usize> {
    let c = COLUMNS.iter().position(|c| *c == name).unwrap();
    PAPER.iter().map(|r| r.1[c]).collect()
}

/// Brute force: every ordered six-tuple of distinct units whose Co and Flx ranks (as Table 2
/// ranks them) are the paper's.
fn brute_force(co: &[Ratio], flx: &[Ratio]) -> u64 {
    let (pc, pf) = (paper_column("Co"), paper_column("Flx"));
    let n = co.len();
    let mut count = 0;
    // Every 6-tuple as a number in base n; those with a repeated unit are skipped.
    for code in 0..n.pow(6) {
        let t: [usize; 6] = std::array::from_fn(|k| code / n.pow(k as u32) % n);
        if (0..6).any(|i| t[i + 1..].contains(&t[i])) {
            continue;
        }
        let c: Vec<Option<f64>> = t.iter().map(|&i| Some(co[i].value())).collect();
        let f: Vec<Option<f64>> = t.iter().map(|&i| Some(flx[i].value())).collect();
        if ranks_ascending(&c) == pc && ranks_ascending(&f) == pf {
            count += 1;
        }
    }
    count
}

#[test]
fn six_sets_counted_as_brute_force_counts() {
    // Ten units over four Flx levels and interleaved Co values: many candidate orders, some
    // consistent; and a second layout with ties in Co.
    let layouts: [Vec<(u64, u64)>; 2] = [
        vec![
            (1, 10),
            (2, 10),
            (9, 10),
            (4, 0),
            (6, 2),
            (12, 5),
            (5, 1),
            (7, 3),
            (3, 10),
            (8, 10),
        ],
        vec![
            (1, 8),
            (2, 8),
            (9, 8),
            (4, 0),
            (4, 2),
            (6, 4),
            (12, 6),
            (5, 1),
            (3, 8),
            (6, 8),
        ],
    ];
    for layout in layouts {
        let co: Vec<Ratio> = layout.iter().map(|p| Ratio::new(p.0, 13)).collect();
        let flx: Vec<Ratio> = layout.iter().map(|p| Ratio::new(p.1, 24)).collect();
        let ix = Indices {
            co: co.clone(),
            flx: flx.clone(),
        };
        let sets = SixSets::new(&ix);
        let heads = sets.heads();
        let counted: u64 = heads.iter().map(|h| h.1).sum();
        let expected = brute_force(&co, &flx);
        assert!(expected > 0, "the layout should hold consistent sets");
        assert_eq!(counted, expected);
        let mut walked = Vec::new();
        sets.for_each(&heads, |s| walked.push(s));
        assert_eq!(walked.len() as u64, expected);
        // Canonical order, and nth agrees with the walk.
        assert!(walked.windows(2).all(|w| w[0] < w[1]));
        for (r, s) in walked.iter().enumerate() {
            assert_eq!(sets.nth(&heads, r as u64), *s);
        }
    }
}

/// Six units playing V1–V6 with Co and Flx as the paper ranks them, and emergent values that
/// rank as the paper's columns (`agree`) or reversed.
fn six_playing_the_paper(prefix: &str, agree: bool) -> Vec<Unit> {
    // Co ranks 1 2 5 3 4 6, Flx ranks 4 4 4 1 2 3.
    let co = [1, 2, 5, 3, 4, 6];
    let flx = [3, 3, 3, 0, 1, 2];
    (0..6)
        .map(|v| {
            let rank = |col: &str| paper_column(col)[v] as f64;
            let value = |col: &str, higher_better: bool| {
                let r = if agree { rank(col) } else { 7.0 - rank(col) };
                if higher_better { 10.0 - r } else { r }
            };
            let heads = ["O", "V", "R"].map(|l| {
                plain(
                    value(&format!("BDI_{l}"), true),
                    (value(&format!("LP_{l}"), false) * 10.0) as usize,
                    value(&format!("Rob_{l}"), true) / 10.0,
                )
            });
            unit(
                &format!("{prefix}{v}"),
                Ratio::new(co[v], 10),
                Ratio::new(flx[v], 12),
                heads,
            )
        })
        .collect()
}

#[test]
fn null_distribution_of_a_known_ensemble() {
    // One consistent set that reproduces Table 2 (ties in the paper's columns make ρ < 1 only
    // where our values break them: they do not here, since the values copy the ranks).
    let units = six_playing_the_paper("A", true);
    let refs: Vec<&Unit> = units.iter().collect();
    let d = null::null_distribution_of(&refs, None);
    assert_eq!(d.consistent_sets, 1);
    assert_eq!(d.method, "enumerated");
    assert_eq!(d.mean_rho.max, Some(1.0));
    // 52 of 54, not 54: the paper ranks its tie in Rob_O (V3, V4) as 6 and 6, where Table 2's
    // rule (1 + the number strictly better) gives 5 and 5; ρ is unaffected.
    assert_eq!(d.equal_ranks.max, Some(52.0));
    assert_eq!(d.share_mean_rho_ge_0_5, Some(1.0));
    assert_eq!(d.verdict, "typical");
    assert_eq!(d.best_set, ["A0", "A1", "A2", "A3", "A4", "A5"]);

    // Reversed emergent values: the one set disagrees, ρ well below 0.5: unreachable.
    let units = six_playing_the_paper("B", false);
    let refs: Vec<&Unit> = units.iter().collect();
    let d = null::null_distribution_of(&refs, Some(refs.clone().try_into().unwrap()));
    assert_eq!(d.consistent_sets, 1);
    assert!(d.mean_rho.max.unwrap() < 0.0);
    assert_eq!(d.verdict, "unreachable");
    // Ours is the same set: percentile (0 smaller + half of 1 equal) / 1.
    assert_eq!(d.ours_percentile, Some(0.5));
}

#[test]
fn null_distribution_mixes_and_reports_the_first_best() {
    // Two disjoint groups, one agreeing and one reversed, with Co values of the second group
    // far above: sets mixing groups are inconsistent in Co or Flx except as counted.
    let mut units = six_playing_the_paper("A", true);
    units.extend(six_playing_the_paper("B", false));
    let refs: Vec<&Unit> = units.iter().collect();
    let d = null::null_distribution_of(&refs, None);
    let co: Vec<Ratio> = {
        let mut sorted = refs.clone();
        sorted.sort_by(|a, b| a.name.cmp(&b.name));
        sorted.iter().map(|u| u.co).collect()
    };
    let flx: Vec<Ratio> = {
        let mut sorted = refs.clone();
        sorted.sort_by(|a, b| a.name.cmp(&b.name));
        sorted.iter().map(|u| u.flx).collect()
    };
    assert_eq!(d.consistent_sets, brute_force(&co, &flx));
    assert!(d.consistent_sets >= 2);
    assert_eq!(d.mean_rho.max, Some(1.0));
    assert_eq!(d.best_set, ["A0", "A1", "A2", "A3", "A4", "A5"]);
    let share = d.share_mean_rho_ge_0_5.unwrap();
    assert!(share > 0.0 && share < 1.0, "share {share}");
    let total: u64 = d.histogram.counts.iter().sum();
    assert_eq!(total + d.undefined, d.sets);
}

#[test]
fn permutation_baseline_is_centred_and_rarely_reaches_one_half() {
    let p = null::permutation_baseline(20_000);
    assert!(p.median.unwrap().abs() < 0.03, "median {:?}", p.median);
    let s = p.share_mean_rho_ge_0_5.unwrap();
    assert!(s < 0.005, "share {s}");
    assert_eq!(p.histogram.counts.iter().sum::<u64>(), 20_000);
    assert_eq!(p, null::permutation_baseline(20_000), "deterministic");
}

// ---- the rules ----

fn seq(names: &[&str]) -> Vec<String> {
    names.iter().map(|n| n.to_string()).collect()
}

/// A synthetic ensemble of 100 units in which every rule holds (`s` = +1) or every rule is
/// reversed (`s` = −1). Stratum = i mod 5; BDI rises (falls) with the stratum; episodes fall
/// with BDI and with Co within the stratum; the round head learns 15 episodes faster (slower)
/// in F0 and slower (faster) in F3–F4; the original and round heads are more (less) robust
/// than the vertical; form-and-position-stable sequences avoid (use) Don't-Care primitives; the
/// round head's solutions are (are not) the original's.
fn world(s: f64) -> Vec<Unit> {
    let flx_of = [
        Ratio::ZERO,
        Ratio::new(3, 36),
        Ratio::new(8, 36),
        Ratio::new(12, 36),
        Ratio::new(16, 36),
    ];
    (0..100)
        .map(|i| {
            let stratum = i % 5;
            let within = (i / 5) as f64 / 20.0;
            let co = Ratio::new(700 - 80 * stratum as u64 + 4 * (i / 5) as u64, 1000);
            let bdi = if s > 0.0 {
                5.0 + 5.0 * stratum as f64
            } else {
                25.0 - 5.0 * stratum as f64
            };
            let base = if s > 0.0 {
                120.0 - 2.0 * bdi - 8.0 * within
            } else {
                70.0 + 2.0 * bdi + 8.0 * within
            };
            let round_shift = match stratum {
                0 => -15.0 * s,
                3 | 4 => 15.0 * s,
                _ => 0.0,
            };
            let rob_v = 0.5 + s * 0.3 * (within - 0.5);
            let (fps, one_way) = if s > 0.0 {
                (seq(&["a", "b"]), seq(&["c", "d"]))
            } else {
                (seq(&["c", "d"]), seq(&["a", "b"]))
            };
            let positions4 = [Posture::Back, Posture::Head, Posture::Left, Posture::Right];
            let mut original = BTreeMap::new();
            let mut vertical = BTreeMap::new();
            for p in positions4 {
                original.insert(p, vec![fps.clone(), one_way.clone()]);
                vertical.insert(p, vec![fps.clone()]);
            }
            let mut round = BTreeMap::new();
            for p in [Posture::Back, Posture::Left] {
                let mut sols = vec![fps.clone()];
                if s < 0.0 {
                    sols.extend([seq(&["a"]), seq(&["b"]), seq(&["a", "a"])]);
                }
                round.insert(p, sols);
            }
            let head = |e: f64, rob: f64, solutions| HeadSpec {
                bdi,
                episodes: vec![Some(e.round() as usize); 4],
                rob: Some(rob),
                solutions,
            };
            unit(
                &format!("E{:04}", i + 1),
                co,
                flx_of[stratum],
                [
                    head(base, rob_v + 0.1 * s, original),
                    head(base, rob_v, vertical),
                    head(base + round_shift, rob_v + 0.1 * s, round),
                ],
            )
        })
        .collect()
}

#[test]
fn every_rule_is_supported_where_it_holds_and_contradicted_where_it_is_reversed() {
    for (s, expected) in [(1.0, "supported"), (-1.0, "contradicted")] {
        let units = world(s);
        let refs: Vec<&Unit> = units.iter().collect();
        let bootstrap = Bootstrap::new(&refs, 200);
        let (rules, side) = rules::all_rules(&refs, &bootstrap);
        assert_eq!(rules.len(), rules::RULES);
        assert_eq!(side.resting_positions["O"], 4);
        assert_eq!(side.resting_positions["R"], 2);
        for r in &rules {
            assert!(r.precondition_met, "{}: {}", r.id, r.precondition);
            assert_eq!(
                r.verdict, expected,
                "{} (s = {s}): estimate {:?}, interval {:?}, {:?}",
                r.id, r.estimate, r.interval, r.qualifier
            );
            if s < 0.0 {
                assert_eq!(r.qualifier.as_deref(), Some("reversed"), "{}", r.id);
            }
        }
        // The literal FPS claim: no FPS sequence with a Don't-Care where it holds.
        assert_eq!(side.fps_sequences_with_dont_care == 0, s > 0.0);
    }
}

#[test]
fn a_rule_with_too_few_units_is_inconclusive() {
    let units: Vec<Unit> = world(1.0).into_iter().take(30).collect();
    let refs: Vec<&Unit> = units.iter().collect();
    let (rules, _) = rules::all_rules(&refs, &Bootstrap::new(&refs, 100));
    let flx0 = rules.iter().find(|r| r.id == "positions_flx0").unwrap();
    // 6 units in F0: the precondition (>= 10) fails whatever the estimate.
    assert!(!flx0.precondition_met);
    assert_eq!(flx0.verdict, "inconclusive");
}

#[test]
fn verdicts_follow_the_pre_registered_thresholds() {
    // (estimate, interval, direction, θ₀, δ) → verdict, qualifier
    type Case = (
        f64,
        [f64; 2],
        f64,
        f64,
        f64,
        &'static str,
        Option<&'static str>,
    );
    let cases: [Case; 8] = [
        (0.35, [0.25, 0.45], 1.0, 0.0, 0.2, "supported", None),
        (0.15, [0.05, 0.25], 1.0, 0.0, 0.2, "inconclusive", None),
        (
            0.05,
            [-0.05, 0.15],
            1.0,
            0.0,
            0.2,
            "contradicted",
            Some("negligible"),
        ),
        (
            -0.3,
            [-0.4, -0.2],
            1.0,
            0.0,
            0.2,
            "contradicted",
            Some("reversed"),
        ),
        // Direction −1: a negative estimate is the paper's direction.
        (-20.0, [-30.0, -12.0], -1.0, 0.0, 10.0, "supported", None),
        // θ₀ = 1/2 for the subset share.
        (0.8, [0.7, 0.9], 1.0, 0.5, 0.1, "supported", None),
        (
            0.45,
            [0.35, 0.48],
            1.0,
            0.5,
            0.1,
            "contradicted",
            Some("reversed"),
        ),
        (
            0.45,
            [0.4, 0.5],
            1.0,
            0.5,
            0.1,
            "contradicted",
            Some("negligible"),
        ),
    ];
    for (e, i, d, t, m, verdict, qualifier) in cases {
        let v = decide(Some(e), Some(i), d, t, m);
        assert_eq!(v.verdict, verdict, "{e} {i:?}");
        if verdict != "inconclusive" {
            assert_eq!(v.qualifier.as_deref(), qualifier, "{e} {i:?}");
        }
    }
    assert_eq!(decide(None, None, 1.0, 0.0, 0.2).verdict, "inconclusive");
}

#[test]
fn the_bootstrap_is_deterministic() {
    let units = world(1.0);
    let refs: Vec<&Unit> = units.iter().collect();
    let a = Bootstrap::new(&refs, 50);
    let b = Bootstrap::new(&refs, 50);
    type Drawn = Vec<(String, Option<[Vec<usize>; 3]>)>;
    let names = |bs: &Bootstrap| -> Vec<Drawn> {
        bs.replicates
            .iter()
            .map(|s| {
                s.items
                    .iter()
                    .map(|i| (i.unit.name.clone(), i.seeds.clone()))
                    .collect()
            })
            .collect()
    };
    assert_eq!(names(&a), names(&b));
    let (ra, _) = rules::all_rules(&refs, &a);
    let (rb, _) = rules::all_rules(&refs, &b);
    assert_eq!(ra, rb);
    assert_eq!(rules::regression(&refs, &a), rules::regression(&refs, &b));
}

#[test]
fn regression_recovers_a_planted_co_effect() {
    // BDI planted as the within-stratum part of Co (Co also falls with the stratum, as Flx
    // rises): holding Flx fixed, Co predicts BDI's rank share, and the fit explains most of it.
    let mut units = world(1.0);
    for (i, u) in units.iter_mut().enumerate() {
        u.size = 6 + (i / 5) % 2;
        for h in &mut u.heads {
            h.bdi = 1.0 + (i / 5) as f64;
        }
    }
    let refs: Vec<&Unit> = units.iter().collect();
    let fits = rules::regression(&refs, &Bootstrap::new(&refs, 200));
    assert_eq!(fits.len(), 9);
    let bdi_o = fits
        .iter()
        .find(|f| f.head == "O" && f.outcome == "BDI")
        .unwrap();
    assert_eq!(bdi_o.n, 100);
    let co = &bdi_o.coefficients["co"];
    let [lo, _] = co.interval.unwrap();
    assert!(lo > 0.0, "co coefficient {co:?}");
    assert!(bdi_o.r2.unwrap() > 0.5, "R² {:?}", bdi_o.r2);
    assert!(bdi_o.co_flx_correlation.unwrap() < -0.5);
}

#[test]
fn small_statistics_by_hand() {
    assert_eq!(cliffs_delta(&[3.0, 4.0], &[1.0, 3.0]), Some(0.75));
    assert_eq!(cliffs_delta(&[], &[1.0]), None);
    // Keys (mean episodes, −rate): smaller is better; goodness is higher for better.
    let g = lp_goodness(&[(50.0, -0.5), (20.0, -0.4), (50.0, -0.5), (90.0, 0.0)]);
    assert_eq!(g, vec![1.5, 3.0, 1.5, 0.0]);
}
