//! The Flexibility-Index Flx (Eq. 1) and the Coherence-Index Co (Table 1, Eqs. 2–3) of
//! primitives and vocabularies, and the table `runner indices` prints.
//!
//! Values are exact fractions ([`Ratio`]) so that ties, which Table 2's ranks depend on, are
//! ties and not rounding accidents. Interpretation of Table 1: docs/indices.md.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Div, Mul};

use serde::{Serialize, Serializer};

use super::{Level, Primitive, Vocabularies, Vocabulary};

/// A non-negative exact fraction, kept in lowest terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Ratio {
    num: u64,
    den: u64,
}

impl Ratio {
    pub const ZERO: Ratio = Ratio { num: 0, den: 1 };
    pub const ONE: Ratio = Ratio { num: 1, den: 1 };

    /// Panics on a zero denominator: every index here divides by a count that is never zero.
    pub fn new(num: u64, den: u64) -> Ratio {
        assert!(den != 0, "ratio {num}/0");
        let g = gcd(num, den);
        Ratio {
            num: num / g,
            den: den / g,
        }
    }

    pub fn num(self) -> u64 {
        self.num
    }

    pub fn den(self) -> u64 {
        self.den
    }

    pub fn value(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a.max(1) } else { gcd(b, a % b) }
}

impl Ord for Ratio {
    fn cmp(&self, other: &Ratio) -> Ordering {
        (u128::from(self.num) * u128::from(other.den))
            .cmp(&(u128::from(other.num) * u128::from(self.den)))
    }
}

impl PartialOrd for Ratio {
    fn partial_cmp(&self, other: &Ratio) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Add for Ratio {
    type Output = Ratio;
    fn add(self, o: Ratio) -> Ratio {
        Ratio::new(self.num * o.den + o.num * self.den, self.den * o.den)
    }
}

impl Mul<u64> for Ratio {
    type Output = Ratio;
    fn mul(self, k: u64) -> Ratio {
        Ratio::new(self.num * k, self.den)
    }
}

impl Div<u64> for Ratio {
    type Output = Ratio;
    // Dividing a fraction multiplies its denominator.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, k: u64) -> Ratio {
        Ratio::new(self.num, self.den * k)
    }
}

impl std::iter::Sum for Ratio {
    fn sum<I: Iterator<Item = Ratio>>(iter: I) -> Ratio {
        iter.fold(Ratio::ZERO, Add::add)
    }
}

impl fmt::Display for Ratio {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.den {
            1 => write!(f, "{}", self.num),
            den => write!(f, "{}/{den}", self.num),
        }
    }
}

/// JSON readers want a number; the exact fraction is in the text table.
impl Serialize for Ratio {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.value())
    }
}

/// Motors per primitive: the `n` of Eq. 2 and the maximum number of Don't-Cares in Eq. 1.
const MOTOR_COUNT: u64 = 6;

/// Eq. 1 for one primitive: its Don't-Cares over the six it could have.
pub fn flx(p: &Primitive) -> Ratio {
    Ratio::new(p.dont_cares() as u64, MOTOR_COUNT)
}

/// Eq. 1 for a vocabulary: all its Don't-Cares over six per primitive.
pub fn vocabulary_flx(v: &Vocabulary) -> Ratio {
    let x: usize = v.primitives().iter().map(|p| p.motors.dont_cares()).sum();
    Ratio::new(x as u64, MOTOR_COUNT * v.primitives().len() as u64)
}

/// Table 1 for a single-motor cluster (bend, twist): compared with the root posture only.
/// Don't-Care scores the probability that the kept level is mid, 1/3.
pub fn single_motor_co(level: Level) -> Ratio {
    match level {
        Level::Mid => Ratio::ONE,
        Level::DontCare => Ratio::new(1, 3),
        Level::Minus | Level::Plus => Ratio::ZERO,
    }
}

/// The two ways to split the legs (FL, FR, HL, HR indices) into pairs that can move in
/// parallel: front and hind pairs, left and right pairs. Diagonals are not parallel movement.
const PAIRINGS: [[(usize, usize); 2]; 2] = [[(0, 1), (2, 3)], [(0, 2), (1, 3)]];

/// Table 1 for the legs, in sixths (0–6), for any of the 256 patterns (docs/indices.md).
///
/// Symmetry first: σ = 3 if all four legs are set alike, 2 if both pairs of a pairing are set
/// alike but differ, 1 if one pair is, 0 if none (a Don't-Care never counts as alike: its level
/// is unknown). Mid second: μ = 1 if an alike pair is at mid. Score 2σ − 1 + μ, or 0 when
/// σ = 0, taking the better of the two pairings.
pub fn legs_co_sixths(legs: [Level; 4]) -> u64 {
    PAIRINGS
        .iter()
        .map(|pairing| {
            let pairs = pairing.map(|(a, b)| (legs[a], legs[b]));
            let alike = pairs.map(|(a, b)| a == b && a != Level::DontCare);
            let sigma = match alike {
                [true, true] if pairs[0] == pairs[1] => 3,
                [true, true] => 2,
                [false, false] => return 0,
                _ => 1,
            };
            let mu = pairs
                .iter()
                .zip(alike)
                .any(|(&(a, _), al)| al && a == Level::Mid);
            2 * sigma - 1 + u64::from(mu)
        })
        .max()
        .unwrap_or(0)
}

pub fn legs_co(legs: [Level; 4]) -> Ratio {
    Ratio::new(legs_co_sixths(legs), 6)
}

/// Eq. 2: the clusters' coherences weighted by their motor counts (legs 4, bend 1, twist 1).
pub fn co(p: &Primitive) -> Ratio {
    let l = p.levels();
    let clusters = [
        (legs_co(p.legs()), 4),
        (single_motor_co(l[4]), 1),
        (single_motor_co(l[5]), 1),
    ];
    clusters.into_iter().map(|(c, n)| c * n).sum::<Ratio>() / MOTOR_COUNT
}

/// Eq. 3: summed coherence over its maximum, one per primitive.
pub fn vocabulary_co(v: &Vocabulary) -> Ratio {
    v.primitives().iter().map(|p| co(&p.motors)).sum::<Ratio>() / v.primitives().len() as u64
}

/// Table 2's ordering of an index: rank 1 for the least value, ties share a rank, and a value's
/// rank is 1 + the number of values strictly smaller than it.
pub fn ranks<T: PartialOrd>(values: &[T]) -> Vec<usize> {
    values
        .iter()
        .map(|v| 1 + values.iter().filter(|w| *w < v).count())
        .collect()
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrimitiveIndices {
    pub name: String,
    pub motors: Primitive,
    pub co: Ratio,
    pub flx: Ratio,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VocabularyIndices {
    pub name: String,
    pub co: Ratio,
    pub flx: Ratio,
    /// Among the vocabularies of the table, by [`ranks`].
    pub co_rank: usize,
    pub flx_rank: usize,
    pub primitives: Vec<PrimitiveIndices>,
}

/// Co and Flx of every vocabulary and primitive, for `runner indices [--json]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IndexTable {
    pub vocabularies: Vec<VocabularyIndices>,
}

pub fn table(vocabularies: &Vocabularies) -> IndexTable {
    let all = vocabularies.all();
    let cos: Vec<Ratio> = all.iter().map(vocabulary_co).collect();
    let flxs: Vec<Ratio> = all.iter().map(vocabulary_flx).collect();
    let (co_ranks, flx_ranks) = (ranks(&cos), ranks(&flxs));
    let rows = all.iter().enumerate().map(|(i, v)| VocabularyIndices {
        name: v.name().to_owned(),
        co: cos[i],
        flx: flxs[i],
        co_rank: co_ranks[i],
        flx_rank: flx_ranks[i],
        primitives: v
            .primitives()
            .iter()
            .map(|p| PrimitiveIndices {
                name: p.name.clone(),
                motors: p.motors,
                co: co(&p.motors),
                flx: flx(&p.motors),
            })
            .collect(),
    });
    IndexTable {
        vocabularies: rows.collect(),
    }
}

/// Plain text: one summary line per vocabulary, then its primitives.
impl fmt::Display for IndexTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<12} {:>5}  {:>6} {:>9} {:>4}  {:>6} {:>9} {:>4}",
            "vocabulary", "prims", "Co", "", "rank", "Flx", "", "rank"
        )?;
        for v in &self.vocabularies {
            writeln!(
                f,
                "{:<12} {:>5}  {:>6.3} {:>9} {:>4}  {:>6.3} {:>9} {:>4}",
                v.name,
                v.primitives.len(),
                v.co.value(),
                format!("({})", v.co),
                v.co_rank,
                v.flx.value(),
                format!("({})", v.flx),
                v.flx_rank
            )?;
        }
        for v in &self.vocabularies {
            writeln!(f, "\n{}", v.name)?;
            for p in &v.primitives {
                writeln!(
                    f,
                    "  {:<16} {}  Co {:.3}  Flx {:.3}",
                    p.name,
                    p.motors,
                    p.co.value(),
                    p.flx.value()
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::NamedPrimitive;
    use Level::*;

    fn legs(s: &str) -> [Level; 4] {
        let p: Primitive = format!("{s}00").parse().unwrap();
        p.legs()
    }

    fn prim(s: &str) -> Primitive {
        s.parse().unwrap()
    }

    /// All 256 leg patterns.
    fn all_legs() -> impl Iterator<Item = [Level; 4]> {
        (0..256).map(|i| std::array::from_fn(|k| Level::ALL[(i >> (2 * k)) & 3]))
    }

    /// A permutation of leg positions: `out[k] = legs[perm[k]]`.
    fn permute(l: [Level; 4], perm: [usize; 4]) -> [Level; 4] {
        perm.map(|k| l[k])
    }

    // Square symmetries of the legs laid out as  FL FR / HL HR.
    const LEFT_RIGHT: [usize; 4] = [1, 0, 3, 2];
    const FRONT_HIND: [usize; 4] = [2, 3, 0, 1];
    const TRANSPOSE: [usize; 4] = [0, 2, 1, 3];
    const ANTI_TRANSPOSE: [usize; 4] = [3, 1, 2, 0];
    const ROTATE: [usize; 4] = [2, 0, 3, 1];

    #[test]
    fn table_1_legs() {
        // Each listed pattern of Table 1, rows front/hind, columns left/right (docs/indices.md).
        let cases = [
            ("0000", 6, "all mid"),
            ("++++", 5, "all extreme, all parallel"),
            ("----", 5, "all extreme, all parallel"),
            ("0+0+", 4, "0 * / 0 * with the * pair parallel"),
            ("0-0-", 4, "0 * / 0 * with the * pair parallel"),
            ("+-+-", 3, "+ - / + -"),
            ("0+0-", 2, "0 * / 0 * with the * pair not parallel"),
            ("+x+x", 1, "* x / * x"),
            ("xxxx", 0, "all don't care"),
        ];
        for (pattern, sixths, what) in cases {
            assert_eq!(legs_co_sixths(legs(pattern)), sixths, "{pattern}: {what}");
        }
        assert_eq!(legs_co(legs("0000")).value(), 1.0);
        assert!((legs_co(legs("++++")).value() - 0.833).abs() < 5e-4);
        assert!((legs_co(legs("+x+x")).value() - 0.167).abs() < 5e-4);
    }

    #[test]
    fn table_1_bend_twist() {
        let cases = [
            (Mid, Ratio::ONE),
            (DontCare, Ratio::new(1, 3)),
            (Plus, Ratio::ZERO),
            (Minus, Ratio::ZERO),
        ];
        for (level, expected) in cases {
            assert_eq!(single_motor_co(level), expected, "{level:?}");
        }
    }

    #[test]
    fn legs_co_has_the_symmetries_of_the_square_and_of_mid() {
        for l in all_legs() {
            let c = legs_co_sixths(l);
            for perm in [LEFT_RIGHT, FRONT_HIND, TRANSPOSE, ANTI_TRANSPOSE, ROTATE] {
                assert_eq!(legs_co_sixths(permute(l, perm)), c, "{l:?} under {perm:?}");
            }
            let mirrored = l.map(|x| match x {
                Plus => Minus,
                Minus => Plus,
                other => other,
            });
            assert_eq!(legs_co_sixths(mirrored), c, "{l:?} with + and - swapped");
        }
    }

    #[test]
    fn diagonal_pairs_are_not_parallel() {
        // Swapping only the front legs is no symmetry of the body: it moves a pair onto a diagonal.
        let changed = all_legs()
            .filter(|&l| legs_co_sixths(permute(l, [1, 0, 2, 3])) != legs_co_sixths(l))
            .count();
        assert!(changed > 0);
        assert_eq!(legs_co_sixths(legs("+00+")), 0);
        assert_eq!(legs_co_sixths(legs("+--+")), 0);
    }

    #[test]
    fn dont_care_never_adds_coherence() {
        for l in all_legs() {
            for k in 0..4 {
                let mut y = l;
                y[k] = DontCare;
                assert!(legs_co_sixths(y) <= legs_co_sixths(l), "{l:?} → {y:?}");
            }
        }
    }

    #[test]
    fn homing_the_extremes_never_lowers_coherence() {
        for l in all_legs() {
            let homed = l.map(|x| if x == DontCare { x } else { Mid });
            assert!(legs_co_sixths(homed) >= legs_co_sixths(l), "{l:?}");
        }
    }

    #[test]
    fn symmetry_outranks_mid() {
        // Classes by symmetry alone: all four alike, two alike pairs, one alike pair, none.
        let alike = |l: [Level; 4], a: usize, b: usize| l[a] == l[b] && l[a] != DontCare;
        let class = |l: [Level; 4]| {
            let pairs = [(0, 1), (2, 3), (0, 2), (1, 3)].map(|(a, b)| alike(l, a, b));
            if pairs.iter().all(|&p| p) {
                3
            } else if (pairs[0] && pairs[1]) || (pairs[2] && pairs[3]) {
                2
            } else if pairs.iter().any(|&p| p) {
                1
            } else {
                0
            }
        };
        for a in all_legs() {
            for b in all_legs() {
                if class(a) > class(b) {
                    assert!(legs_co_sixths(a) > legs_co_sixths(b), "{a:?} vs {b:?}");
                }
            }
        }
        assert!(all_legs().all(|l| legs_co_sixths(l) <= 6));
    }

    #[test]
    fn primitive_indices_worked_examples() {
        // docs/indices.md, "Worked examples".
        let cases = [
            ("000000", Ratio::ONE, Ratio::ZERO),
            ("++++00", Ratio::new(8, 9), Ratio::ZERO),
            ("+-+-x+", Ratio::new(7, 18), Ratio::new(1, 6)),
            ("+x+xx+", Ratio::new(1, 6), Ratio::new(1, 2)),
            ("0000x-", Ratio::new(13, 18), Ratio::new(1, 6)),
            ("xxxxxx", Ratio::new(1, 9), Ratio::ONE),
        ];
        for (text, co_expected, flx_expected) in cases {
            let p = prim(text);
            assert_eq!(co(&p), co_expected, "Co {text}");
            assert_eq!(flx(&p), flx_expected, "Flx {text}");
        }
    }

    #[test]
    fn vocabulary_indices_average_over_primitives() {
        let v = Vocabulary::new(
            "T",
            ["000000", "++++00", "+-+-x+", "0000x-"]
                .iter()
                .enumerate()
                .map(|(i, m)| NamedPrimitive {
                    name: format!("p{i}"),
                    motors: prim(m),
                })
                .collect(),
        )
        .unwrap();
        // (18 + 16 + 7 + 13)/18 / 4 and (0 + 0 + 1 + 1)/24.
        assert_eq!(vocabulary_co(&v), Ratio::new(54, 72));
        assert_eq!(vocabulary_flx(&v), Ratio::new(2, 24));
    }

    #[test]
    fn ranks_share_ties() {
        assert_eq!(ranks(&[3, 1, 2]), [3, 1, 2]);
        assert_eq!(ranks(&[5, 5, 5, 0, 1, 2]), [4, 4, 4, 1, 2, 3]);
        assert_eq!(ranks(&[2, 1, 1]), [3, 1, 1]);
        assert_eq!(ranks::<u8>(&[]), Vec::<usize>::new());
    }

    #[test]
    fn builtin_vocabularies_rank_as_table_2() {
        let t = table(&Vocabularies::builtin());
        let names: Vec<&str> = t.vocabularies.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["V1", "V2", "V3", "V4", "V5", "V6"]);
        let co_ranks: Vec<usize> = t.vocabularies.iter().map(|v| v.co_rank).collect();
        let flx_ranks: Vec<usize> = t.vocabularies.iter().map(|v| v.flx_rank).collect();
        assert_eq!(co_ranks, [1, 2, 5, 3, 4, 6], "Table 2, column Co");
        assert_eq!(flx_ranks, [4, 4, 4, 1, 2, 3], "Table 2, column Flx");
    }

    #[test]
    fn table_rows_match_the_index_functions() {
        let vocs = Vocabularies::builtin();
        let t = table(&vocs);
        for (row, v) in t.vocabularies.iter().zip(vocs.all()) {
            assert_eq!(row.co, vocabulary_co(v));
            assert_eq!(row.flx, vocabulary_flx(v));
            assert_eq!(row.primitives.len(), v.primitives().len());
            for (pr, p) in row.primitives.iter().zip(v.primitives()) {
                assert_eq!(
                    (pr.name.as_str(), pr.co, pr.flx),
                    (p.name.as_str(), co(&p.motors), flx(&p.motors))
                );
            }
        }
        let text = t.to_string();
        assert!(
            text.contains("V1") && text.contains("(1/3)") && text.contains("+x+xx+"),
            "{text}"
        );
        let json = serde_json::to_value(&t).unwrap();
        assert_eq!(json["vocabularies"][0]["flx"].as_f64(), Some(1.0 / 3.0));
        assert_eq!(
            json["vocabularies"][0]["primitives"][1]["motors"].as_str(),
            Some("+x+xx+")
        );
    }

    #[test]
    fn ratio_orders_exactly() {
        assert_eq!(Ratio::new(2, 24), Ratio::new(3, 36));
        assert!(Ratio::new(1, 3) > Ratio::new(333_333, 1_000_000));
        assert_eq!(Ratio::new(1, 6) + Ratio::new(1, 3), Ratio::new(1, 2));
        assert_eq!((Ratio::new(2, 3) * 3 / 4).to_string(), "1/2");
        assert_eq!(Ratio::new(0, 5), Ratio::ZERO);
        assert_eq!(
            (Ratio::new(0, 5).to_string(), Ratio::new(4, 4).to_string()),
            ("0".into(), "1".into())
        );
    }
}
