//! The Behavioural-Diversity-Index BDI of Section 3, steps 1–5 (Eqs. 4–7), over the stand-up
//! sequences a search cell found.
//!
//! The paper leaves several choices open; docs/indices.md states the ones made here and works
//! the examples the tests check. In short: BDI per initial position, summed over positions;
//! groups share a first or a last primitive and have at least two members; n is the number of
//! legal sequences.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::robot::Posture;

/// A stand-up sequence: primitive names in execution order.
pub type Sequence = Vec<String>;

/// The solutions of one search cell, per initial position, each list in search order.
pub type SolutionSet = BTreeMap<Posture, Vec<Sequence>>;

/// W_nonmbr and W_mbr of Eq. 4.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Weights {
    /// W_nonmbr = W_mbr = 1, the paper's case study.
    Equal,
    /// Eqs. 6–7 with threshold N, taken literally: sin(4n/π) and cos(4n/π).
    Adaptive { threshold: f64 },
}

impl Weights {
    /// `(W_nonmbr(n), W_mbr(n))`.
    pub fn at(self, n: usize) -> (f64, f64) {
        match self {
            Weights::Equal => (1.0, 1.0),
            Weights::Adaptive { threshold } => {
                let n = n as f64;
                let arg = 4.0 * n / std::f64::consts::PI;
                if n < 1.0 {
                    (2.0, 1.0)
                } else if n < 2.0 * threshold {
                    (1.0 + arg.cos(), 1.0 + arg.sin())
                } else {
                    (1.0, 2.0)
                }
            }
        }
    }
}

/// One reading of the steps the paper leaves open. [`BdiReading::HEADLINE`] is the one this
/// code reports (docs/indices.md, "Choices"); the others are the defensible alternatives shown
/// beside it (docs/indices.md, "Other readings"), never chosen by agreement with the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BdiReading {
    pub weights: Weights,
    pub grouping: Grouping,
    pub lone_member: LoneMember,
    pub equal_steps: EqualSteps,
    /// The n of Eq. 4 and of the weights.
    pub n: SolutionCount,
}

impl BdiReading {
    pub const HEADLINE: BdiReading = BdiReading {
        weights: Weights::Equal,
        grouping: Grouping::FirstOrLast,
        lone_member: LoneMember::SharedStep,
        equal_steps: EqualSteps::AllAgree,
        n: SolutionCount::Legal,
    };
}

/// Step 2: what makes a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grouping {
    /// A shared first or last primitive, at least two members (headline).
    FirstOrLast,
    /// A shared first or last primitive, a single member enough.
    FirstOrLastWithSingles,
    /// Every shared prefix and every shared suffix (of any length), at least two members.
    EveryPrefixOrSuffix,
}

/// n_equal of a subgroup with one member.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoneMember {
    /// 1: the step that put it in the group (headline).
    SharedStep,
    /// l: all its steps equal themselves.
    AllSteps,
    /// 0: it has no peer to agree with.
    NoStep,
}

/// n_equal of a subgroup with several members.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EqualSteps {
    /// The steps at which all members agree (headline).
    AllAgree,
    /// The mean, over pairs of members, of the steps at which the pair agrees.
    MeanPairwise,
}

/// What "n: total amount of solutions" counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolutionCount {
    /// Step 1's legal sequences (headline).
    Legal,
    /// The solutions as listed, before step 1.
    Raw,
}

/// Why a solution set was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BdiError {
    #[error(
        "solution {index}{} is empty; a stand-up sequence has at least one primitive",
        .position.map(|p| format!(" for {p}")).unwrap_or_default()
    )]
    EmptySequence {
        /// `None` from [`bdi`], which does not know the position.
        position: Option<Posture>,
        /// 0-based, in search order.
        index: usize,
    },
    #[error("{0} is not an initial position; solutions start from Head, Left, Right or Back")]
    NotInitialPosition(Posture),
}

/// What makes a group: a shared first or a shared last primitive.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum GroupKey {
    Begins(String),
    Ends(String),
    /// [`Grouping::EveryPrefixOrSuffix`]: a shared prefix or suffix of any length.
    Prefix(Vec<String>),
    Suffix(Vec<String>),
}

/// Step 3: the members of a group that have one length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Subgroup {
    pub length: usize,
    /// Indices into [`Bdi::legal`].
    pub members: Vec<usize>,
    /// Steps all members agree on; for a lone member, 1 (the step that put it in the group).
    /// Fractional only under [`EqualSteps::MeanPairwise`].
    pub n_equal: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Group {
    /// Usually one; two when the sequences sharing a beginning are exactly those sharing an end.
    pub keys: Vec<GroupKey>,
    /// Indices into [`Bdi::legal`], in search order.
    pub members: Vec<usize>,
    /// By increasing length.
    pub subgroups: Vec<Subgroup>,
    /// Eq. 4.
    pub d: f64,
}

/// The BDI of one list of solutions, with its intermediate steps for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bdi {
    /// Step 1's survivors in search order; their count is n_total (and n).
    pub legal: Vec<Sequence>,
    /// Sequences step 1 deleted (a shorter solution is their ending), and repeats.
    pub removed: Vec<Sequence>,
    pub groups: Vec<Group>,
    /// Eq. 5.
    pub bdi: f64,
}

/// The BDI of a search cell: per initial position and their sum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellBdi {
    pub per_position: BTreeMap<Posture, Bdi>,
    pub total: f64,
}

/// Steps 1–5 for the solutions from one initial position.
///
/// An empty sequence is an error: it would be every other sequence's ending and delete them all.
pub fn bdi(solutions: &[Sequence], weights: Weights) -> Result<Bdi, BdiError> {
    bdi_read(
        solutions,
        &BdiReading {
            weights,
            ..BdiReading::HEADLINE
        },
    )
}

/// [`bdi`] under any reading of the open steps.
pub fn bdi_read(solutions: &[Sequence], reading: &BdiReading) -> Result<Bdi, BdiError> {
    if let Some(index) = solutions.iter().position(Vec::is_empty) {
        return Err(BdiError::EmptySequence {
            position: None,
            index,
        });
    }
    let (legal, removed) = legal_sequences(solutions);
    let n = match reading.n {
        SolutionCount::Legal => legal.len(),
        SolutionCount::Raw => solutions.len(),
    };
    let (w_nonmbr, w_mbr) = reading.weights.at(n);
    let groups: Vec<Group> = groups(&legal, reading.grouping)
        .into_iter()
        .map(|(keys, members)| {
            let subgroups = subgroups(&legal, &members, reading);
            let nf = n as f64;
            let within: f64 = subgroups
                .iter()
                .map(|s| s.members.len() as f64 / nf * (1.0 - s.n_equal / s.length as f64))
                .sum();
            let d = w_nonmbr * (1.0 - members.len() as f64 / nf) + w_mbr * within;
            Group {
                keys,
                members,
                subgroups,
                d,
            }
        })
        .collect();
    // No group: the set is one empty group, every solution a non-member, so D = W_nonmbr.
    let mean_d = if groups.is_empty() {
        w_nonmbr
    } else {
        groups.iter().map(|g| g.d).sum::<f64>() / groups.len() as f64
    };
    let n_total = legal.len();
    let bdi = if n_total == 0 {
        0.0
    } else {
        n_total as f64 * mean_d
    };
    Ok(Bdi {
        legal,
        removed,
        groups,
        bdi,
    })
}

/// [`bdi`] for every initial position of a cell; the cell's BDI is their sum, since each
/// position is its own stand-up task and a learner meets all of them.
pub fn cell_bdi(set: &SolutionSet, weights: Weights) -> Result<CellBdi, BdiError> {
    let mut per_position = BTreeMap::new();
    for (&position, solutions) in set {
        if !Posture::FALLEN.contains(&position) {
            return Err(BdiError::NotInitialPosition(position));
        }
        let b = bdi(solutions, weights).map_err(|e| match e {
            BdiError::EmptySequence { index, .. } => BdiError::EmptySequence {
                position: Some(position),
                index,
            },
            other => other,
        })?;
        per_position.insert(position, b);
    }
    let total = per_position.values().map(|b| b.bdi).sum();
    Ok(CellBdi {
        per_position,
        total,
    })
}

/// Step 1: drop repeats, then every sequence that ends with another, shorter solution (it is
/// that solution with senseless actions before it). Ending-with is transitive, so testing
/// against the whole set equals deleting one at a time.
fn legal_sequences(solutions: &[Sequence]) -> (Vec<Sequence>, Vec<Sequence>) {
    let mut unique: Vec<&Sequence> = Vec::new();
    let mut removed = Vec::new();
    for s in solutions {
        if unique.contains(&s) {
            removed.push(s.clone());
        } else {
            unique.push(s);
        }
    }
    let mut legal = Vec::new();
    for &s in &unique {
        if unique.iter().any(|t| t.len() < s.len() && s.ends_with(t)) {
            removed.push(s.clone());
        } else {
            legal.push(s.clone());
        }
    }
    (legal, removed)
}

/// Step 1's survivors of `solutions`, in search order: repeats and sequences whose ending is a
/// shorter solution of the same list dropped (for reports comparing legal lists).
pub(crate) fn legal(solutions: &[Sequence]) -> Vec<Sequence> {
    legal_sequences(solutions).0
}

/// Step 2: the sequences sharing a first primitive, and those sharing a last one, where at
/// least two share it (or as `grouping` reads it). Keys in order of first appearance;
/// identical member sets are one group.
fn groups(legal: &[Sequence], grouping: Grouping) -> Vec<(Vec<GroupKey>, Vec<usize>)> {
    let mut keyed: Vec<(GroupKey, Vec<usize>)> = Vec::new();
    for (i, s) in legal.iter().enumerate() {
        let keys: Vec<GroupKey> = match grouping {
            Grouping::FirstOrLast | Grouping::FirstOrLastWithSingles => {
                let (Some(first), Some(last)) = (s.first(), s.last()) else {
                    continue;
                };
                vec![
                    GroupKey::Begins(first.clone()),
                    GroupKey::Ends(last.clone()),
                ]
            }
            Grouping::EveryPrefixOrSuffix => (1..=s.len())
                .flat_map(|k| {
                    [
                        GroupKey::Prefix(s[..k].to_vec()),
                        GroupKey::Suffix(s[s.len() - k..].to_vec()),
                    ]
                })
                .collect(),
        };
        for key in keys {
            match keyed.iter_mut().find(|(k, _)| *k == key) {
                Some((_, members)) => members.push(i),
                None => keyed.push((key, vec![i])),
            }
        }
    }
    let least = match grouping {
        Grouping::FirstOrLastWithSingles => 1,
        Grouping::FirstOrLast | Grouping::EveryPrefixOrSuffix => 2,
    };
    let mut groups: Vec<(Vec<GroupKey>, Vec<usize>)> = Vec::new();
    for (key, members) in keyed.into_iter().filter(|(_, m)| m.len() >= least) {
        match groups.iter_mut().find(|(_, m)| *m == members) {
            Some((keys, _)) => keys.push(key),
            None => groups.push((vec![key], members)),
        }
    }
    groups
}

/// Step 3, with n_equal: the positions where all members of a length agree (or as `reading`
/// reads it).
fn subgroups(legal: &[Sequence], members: &[usize], reading: &BdiReading) -> Vec<Subgroup> {
    let mut by_length: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &i in members {
        by_length.entry(legal[i].len()).or_default().push(i);
    }
    by_length
        .into_iter()
        .map(|(length, members)| {
            let n_equal = if members.len() == 1 {
                match reading.lone_member {
                    LoneMember::SharedStep => 1.0,
                    LoneMember::AllSteps => length as f64,
                    LoneMember::NoStep => 0.0,
                }
            } else {
                let agree =
                    |a: &Sequence, b: &Sequence| (0..length).filter(|&k| a[k] == b[k]).count();
                match reading.equal_steps {
                    EqualSteps::AllAgree => {
                        let first = &legal[members[0]];
                        (0..length)
                            .filter(|&k| members.iter().all(|&i| legal[i][k] == first[k]))
                            .count() as f64
                    }
                    EqualSteps::MeanPairwise => {
                        let (mut sum, mut pairs) = (0usize, 0usize);
                        for (x, &i) in members.iter().enumerate() {
                            for &j in &members[x + 1..] {
                                sum += agree(&legal[i], &legal[j]);
                                pairs += 1;
                            }
                        }
                        sum as f64 / pairs as f64
                    }
                }
            };
            Subgroup {
                length,
                members,
                n_equal,
            }
        })
        .collect()
}

/// "A B / C A B" → [[A, B], [C, A, B]]: sequences separated by '/', steps by spaces (the
/// notation of docs/indices.md's worked examples, for tests).
#[cfg(test)]
pub(crate) fn seqs(text: &str) -> Vec<Sequence> {
    text.split('/')
        .map(|s| {
            s.split_whitespace()
                .map(str::to_owned)
                .collect::<Sequence>()
        })
        .filter(|s| !s.is_empty())
        .collect()
}

/// Equal up to rounding, for the worked examples' fractions.
#[cfg(test)]
pub(crate) fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Example {
        name: &'static str,
        solutions: &'static str,
        weights: Weights,
        legal: usize,
        groups: usize,
        /// Expected D per group, in group order.
        d: &'static [f64],
        bdi: f64,
    }

    /// The worked examples of docs/indices.md, computed there by hand.
    const EXAMPLES: &[Example] = &[
        Example {
            name: "empty",
            solutions: "",
            weights: Weights::Equal,
            legal: 0,
            groups: 0,
            d: &[],
            bdi: 0.0,
        },
        Example {
            name: "single",
            solutions: "A B",
            weights: Weights::Equal,
            legal: 1,
            groups: 0,
            d: &[],
            bdi: 1.0,
        },
        Example {
            name: "repeat",
            solutions: "A B / A B",
            weights: Weights::Equal,
            legal: 1,
            groups: 0,
            d: &[],
            bdi: 1.0,
        },
        Example {
            name: "unrelated",
            solutions: "A B / C D",
            weights: Weights::Equal,
            legal: 2,
            groups: 0,
            d: &[],
            bdi: 2.0,
        },
        Example {
            name: "prefix removal",
            solutions: "A B / C A B / D C A B / C B",
            weights: Weights::Equal,
            legal: 2,
            groups: 1,
            d: &[0.5],
            bdi: 1.0,
        },
        Example {
            name: "same beginning and same ending",
            solutions: "A B / A C / D C / E F",
            weights: Weights::Equal,
            legal: 4,
            groups: 2,
            d: &[0.75, 0.75],
            bdi: 3.0,
        },
        Example {
            name: "lengths differ",
            solutions: "A B / A C / A D E",
            weights: Weights::Equal,
            legal: 3,
            groups: 1,
            d: &[5.0 / 9.0],
            bdi: 5.0 / 3.0,
        },
        Example {
            name: "groups coincide",
            solutions: "A X B / A Y B",
            weights: Weights::Equal,
            legal: 2,
            groups: 1,
            d: &[1.0 / 3.0],
            bdi: 2.0 / 3.0,
        },
        Example {
            name: "adaptive, n at 2N",
            solutions: "A B / A C / D C / E F",
            weights: Weights::Adaptive { threshold: 2.0 },
            legal: 4,
            groups: 2,
            d: &[1.0, 1.0],
            bdi: 4.0,
        },
    ];

    #[test]
    fn worked_examples() {
        for e in EXAMPLES {
            let b = bdi(&seqs(e.solutions), e.weights).unwrap();
            assert_eq!(b.legal.len(), e.legal, "{}: legal", e.name);
            assert_eq!(b.groups.len(), e.groups, "{}: groups", e.name);
            let d: Vec<f64> = b.groups.iter().map(|g| g.d).collect();
            assert!(
                d.len() == e.d.len() && d.iter().zip(e.d).all(|(a, b)| close(*a, *b)),
                "{}: D {d:?}",
                e.name
            );
            assert!(close(b.bdi, e.bdi), "{}: BDI {} ≠ {}", e.name, b.bdi, e.bdi);
        }
    }

    #[test]
    fn prefix_removal_keeps_the_shortest_ending() {
        let b = bdi(&seqs("A B / C A B / D C A B / C B / B A"), Weights::Equal).unwrap();
        assert_eq!(b.legal, seqs("A B / C B / B A"));
        assert_eq!(b.removed, seqs("C A B / D C A B"));
    }

    #[test]
    fn groups_report_keys_subgroups_and_equal_steps() {
        let b = bdi(&seqs("A B / A C / D C / E F"), Weights::Equal).unwrap();
        let keys: Vec<&[GroupKey]> = b.groups.iter().map(|g| g.keys.as_slice()).collect();
        assert_eq!(
            keys,
            [
                &[GroupKey::Begins("A".into())][..],
                &[GroupKey::Ends("C".into())][..]
            ]
        );
        assert_eq!(b.groups[0].members, [0, 1]);
        assert_eq!(b.groups[1].members, [1, 2]);

        let c = bdi(&seqs("A X B / A Y B"), Weights::Equal).unwrap();
        assert_eq!(
            c.groups[0].keys,
            [GroupKey::Begins("A".into()), GroupKey::Ends("B".into())]
        );
        assert_eq!(
            c.groups[0].subgroups,
            [Subgroup {
                length: 3,
                members: vec![0, 1],
                n_equal: 2.0
            }]
        );

        let e = bdi(&seqs("A B / A C / A D E"), Weights::Equal).unwrap();
        let lengths: Vec<(usize, usize, f64)> = e.groups[0]
            .subgroups
            .iter()
            .map(|s| (s.length, s.members.len(), s.n_equal))
            .collect();
        assert_eq!(lengths, [(2, 2, 1.0), (3, 1, 1.0)]);
    }

    /// docs/indices.md, "Other readings", examples 9 and 10: the steps behind the numbers.
    #[test]
    fn readings_by_hand() {
        let read = |grouping, lone_member, equal_steps, n| BdiReading {
            grouping,
            lone_member,
            equal_steps,
            n,
            ..BdiReading::HEADLINE
        };
        use EqualSteps::*;
        use Grouping::*;
        use LoneMember::*;
        use SolutionCount::*;
        let nine = seqs("A B / A C / C A C / A D E");
        let singles = bdi_read(
            &nine,
            &read(FirstOrLastWithSingles, SharedStep, AllAgree, Legal),
        );
        let d: Vec<f64> = singles.unwrap().groups.iter().map(|g| g.d).collect();
        let want = [5.0 / 9.0, 5.0 / 6.0, 5.0 / 6.0, 8.0 / 9.0];
        assert!(d.iter().zip(want).all(|(a, b)| close(*a, b)), "{d:?}");
        let raw = bdi_read(&nine, &read(FirstOrLast, SharedStep, AllAgree, Raw)).unwrap();
        assert!(close(raw.groups[0].d, 2.0 / 3.0) && close(raw.bdi, 2.0));
        for (lone, n_equal) in [(SharedStep, 1.0), (AllSteps, 3.0), (NoStep, 0.0)] {
            let b = bdi_read(&nine, &read(FirstOrLast, lone, AllAgree, Legal)).unwrap();
            assert_eq!(b.groups[0].subgroups[1].n_equal, n_equal, "{lone:?}");
        }
        let ten = seqs("A B C / A B D / A E D");
        let pairwise = bdi_read(&ten, &read(FirstOrLast, SharedStep, MeanPairwise, Legal)).unwrap();
        assert!(close(pairwise.groups[0].subgroups[0].n_equal, 5.0 / 3.0));
        let every = bdi_read(
            &ten,
            &read(EveryPrefixOrSuffix, SharedStep, AllAgree, Legal),
        )
        .unwrap();
        let keys: Vec<&[GroupKey]> = every.groups.iter().map(|g| g.keys.as_slice()).collect();
        let k = |s: &str| s.split(' ').map(str::to_owned).collect::<Vec<_>>();
        assert_eq!(
            keys,
            [
                &[GroupKey::Prefix(k("A"))][..],
                &[GroupKey::Prefix(k("A B"))][..],
                &[GroupKey::Suffix(k("D"))][..]
            ]
        );
        assert!(close(every.bdi, 16.0 / 9.0));
        assert_eq!(
            bdi_read(&ten, &BdiReading::HEADLINE),
            bdi(&ten, Weights::Equal),
            "the headline is bdi()"
        );
    }

    #[test]
    fn adaptive_weights_follow_eqs_6_and_7_literally() {
        let w = Weights::Adaptive { threshold: 3.0 };
        assert_eq!(w.at(0), (2.0, 1.0));
        assert_eq!(w.at(6), (1.0, 2.0));
        let arg = 4.0 * 4.0 / std::f64::consts::PI;
        let (nonmbr, mbr) = w.at(4);
        assert!(close(nonmbr, 1.0 + arg.cos()) && close(mbr, 1.0 + arg.sin()));
        // Literally, W_mbr dips to about 0.07 at n = 4: sin(16/π) ≈ −0.928.
        assert!(mbr < 0.1);
        // Between: D = W_nonmbr·1/2 + W_mbr·1/4 for both groups of the four-sequence example.
        let b = bdi(&seqs("A B / A C / D C / E F"), w).unwrap();
        assert!(close(b.bdi, 4.0 * (nonmbr / 2.0 + mbr / 4.0)), "{}", b.bdi);
    }

    #[test]
    fn cell_bdi_sums_positions_and_checks_input() {
        let mut set = SolutionSet::new();
        set.insert(Posture::Head, seqs("A B"));
        set.insert(Posture::Left, seqs("A B / C A B / D C A B / C B"));
        set.insert(Posture::Right, Vec::new());
        set.insert(Posture::Back, seqs("A B / A C / D C / E F"));
        let cell = cell_bdi(&set, Weights::Equal).unwrap();
        let per: Vec<f64> = cell.per_position.values().map(|b| b.bdi).collect();
        assert_eq!(per, [1.0, 1.0, 0.0, 3.0]);
        assert!(close(cell.total, 5.0));

        set.insert(Posture::Left, vec![vec!["A".into()], Vec::new()]);
        assert_eq!(
            cell_bdi(&set, Weights::Equal),
            Err(BdiError::EmptySequence {
                position: Some(Posture::Left),
                index: 1
            })
        );
        let msg = cell_bdi(&set, Weights::Equal).unwrap_err().to_string();
        assert!(msg.starts_with("solution 1 for Left is empty"), "{msg}");
        assert_eq!(bdi(&seqs("A B"), Weights::Equal).map(|b| b.bdi), Ok(1.0));
        let mut upright = SolutionSet::new();
        upright.insert(Posture::Upright, seqs("A"));
        assert_eq!(
            cell_bdi(&upright, Weights::Equal),
            Err(BdiError::NotInitialPosition(Posture::Upright))
        );
    }

    #[test]
    fn more_unrelated_solutions_raise_the_bdi() {
        let mut previous = 0.0;
        for k in 1..6 {
            let text: Vec<String> = (0..k).map(|i| format!("A{i} B{i}")).collect();
            let b = bdi(&seqs(&text.join(" / ")), Weights::Equal).unwrap();
            assert!(b.bdi > previous, "{k}: {}", b.bdi);
            previous = b.bdi;
        }
    }
}
