//! The grammar of plausible MiniDog6M vocabularies, its checker and its seeded sampler: the
//! pre-registered design space of the ensemble (docs/ensemble.md).
//!
//! [`violations`] lists, in words, every rule G1–G9 a vocabulary breaks. [`sample`] draws
//! distinct vocabularies named E0001, E0002, … from the grammar, a pure function of (count,
//! seed, [`GRAMMAR_VERSION`]); the first K of a seed are the same whatever K is. [`to_yaml`]
//! writes vocabularies in the format of `experiments/vocabularies.yaml`, each with its Co and
//! Flx in a comment. No I/O here.
//!
//! Changing anything that changes a draw (the rules, the strata, the order of the classes, the
//! use of the generator) changes the pre-registered ensemble: bump [`GRAMMAR_VERSION`] and add
//! an amendment to docs/ensemble.md. `first_vocabulary_of_seed_1_is_pinned` guards this.

use std::collections::HashSet;
use std::fmt::Write as _;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::indices::{self, Ratio};
use super::{Level, NamedPrimitive, Primitive, Vocabularies, Vocabulary};
use crate::robot::{MOTORS, Motor};

/// Names the grammar, the strata and the sampling algorithm together. Part of every sampled
/// file's header; a different version is a different ensemble.
pub const GRAMMAR_VERSION: &str = "ensemble-grammar/1";

/// G1: the sizes a vocabulary may have.
pub const MIN_SIZE: usize = 6;
pub const MAX_SIZE: usize = 7;

/// G8: the home posture (all motors mid) must be reachable from any state in this many
/// primitives (the search looks at sequences of up to three; docs/ensemble.md).
pub const HOME_STEPS: usize = 2;

/// G9: Flx may be at most `FLX_BUDGET.0 / FLX_BUDGET.1`.
pub const FLX_BUDGET: (u64, u64) = (1, 2);

/// Flx strata F0–F4: F0 is Flx = 0, Fj (j ≥ 1) is ((j − 1)/8, j/8].
pub const STRATA: usize = 5;

/// The most vocabularies one call samples (docs/ensemble.md, "Limits").
pub const MAX_COUNT: usize = 100_000;

/// Draws of one vocabulary before the sampler gives up (never reached by the grammar's cells,
/// whose acceptance is at least 0.5%; a guard against a broken grammar, not a limit).
pub const MAX_ATTEMPTS: u64 = 1_000_000;

/// A rule of the grammar a vocabulary breaks, explained in words.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Violation {
    #[error("G1 size: {count} primitives; the grammar allows {MIN_SIZE} or {MAX_SIZE}")]
    Size { count: usize },
    #[error("G2 sets a motor: '{name}' is {motors}, all Don't-Care; it commands nothing")]
    SetsNothing { name: String, motors: Primitive },
    #[error("G3 distinct postures: '{first}' and '{second}' are both {motors}")]
    Duplicate {
        first: String,
        second: String,
        motors: Primitive,
    },
    #[error(
        "G4 coordinated legs: '{name}' ({motors}) sets legs but no parallel pair (front, hind, \
         left or right) to the same level"
    )]
    UncoordinatedLegs { name: String, motors: Primitive },
    #[error(
        "G5 mirror: '{name}' ({motors}) has no mirror image {mirror} (left and right legs \
         swapped, twist sign flipped) in the vocabulary"
    )]
    NoMirror {
        name: String,
        motors: Primitive,
        mirror: Primitive,
    },
    #[error("G6 twist: no primitive sets the twist to + or -, so nothing rolls the front half")]
    NoTwist,
    #[error("G7 legs act: no primitive sets a leg to + or -; the legs can only go home")]
    LegsNeverAct,
    #[error("G8 home: {}", home_text(.steps, .never_mid))]
    NoHome {
        /// Fewest primitives that reach home from every state; `None`: no sequence does.
        steps: Option<usize>,
        /// Motors no primitive sets to mid.
        never_mid: Vec<Motor>,
    },
    #[error("G9 Don't-Care budget: Flx {flx} is above 1/2")]
    DontCareBudget { flx: Ratio },
}

impl Violation {
    /// The rule's id, G1–G9, as docs/ensemble.md numbers them.
    pub fn rule(&self) -> &'static str {
        match self {
            Violation::Size { .. } => "G1",
            Violation::SetsNothing { .. } => "G2",
            Violation::Duplicate { .. } => "G3",
            Violation::UncoordinatedLegs { .. } => "G4",
            Violation::NoMirror { .. } => "G5",
            Violation::NoTwist => "G6",
            Violation::LegsNeverAct => "G7",
            Violation::NoHome { .. } => "G8",
            Violation::DontCareBudget { .. } => "G9",
        }
    }
}

fn home_text(steps: &Option<usize>, never_mid: &[Motor]) -> String {
    match *steps {
        Some(k) => format!(
            "the all-mid home posture takes {k} primitives from some states; the grammar allows \
             at most {HOME_STEPS}"
        ),
        None if !never_mid.is_empty() => {
            let names: Vec<String> = never_mid.iter().map(ToString::to_string).collect();
            format!(
                "no primitive sets {} to mid, so the home posture cannot be reached",
                names.join(", ")
            )
        }
        None => "no sequence of primitives brings every motor to mid at once".to_owned(),
    }
}

/// The left–right mirror image: front-left ↔ front-right, hind-left ↔ hind-right, the twist's
/// sign flipped; the bend (a pitch joint) stays. `+x+xx+` ↔ `x+x+x-`; `--++xx` is its own.
pub fn mirror(p: &Primitive) -> Primitive {
    let l = p.levels();
    let twist = match l[5] {
        Level::Plus => Level::Minus,
        Level::Minus => Level::Plus,
        other => other,
    };
    Primitive::new([l[1], l[0], l[3], l[2], l[4], twist])
}

/// G4 for one primitive: the legs are all Don't-Care, or some parallel pair (front, hind, left
/// or right) is set to one level, i.e. Co(legs) > 0 (docs/indices.md).
pub fn legs_coordinated(p: &Primitive) -> bool {
    let legs = p.legs();
    legs.iter().all(|&l| l == Level::DontCare) || indices::legs_co_sixths(legs) > 0
}

fn is_extreme(l: Level) -> bool {
    matches!(l, Level::Plus | Level::Minus)
}

/// Bit `i` set when the primitive sets motor `i`.
fn set_mask(p: &Primitive) -> u8 {
    p.levels()
        .iter()
        .enumerate()
        .filter(|(_, l)| **l != Level::DontCare)
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// The fewest primitives whose sequence leaves every motor at mid from *any* state, or `None`.
///
/// A sequence homes every motor when, for each motor, the last primitive in it that sets the
/// motor sets it to mid. Built from the end: the last primitive may set only mid; each earlier
/// one may set anything on motors a later one sets, and only mid on the others. Breadth-first
/// over the set of motors already homed (64 states).
pub fn home_steps(primitives: &[Primitive]) -> Option<usize> {
    const ALL: u8 = 0b11_1111;
    let mut seen = [false; 64];
    seen[0] = true;
    let mut frontier = vec![0u8];
    for steps in 1..=MOTORS.len() {
        let mut next = Vec::new();
        for &done in &frontier {
            for p in primitives {
                let new = set_mask(p) & !done;
                let mid_only = (0..6)
                    .filter(|i| new & (1 << i) != 0)
                    .all(|i| p.levels()[i] == Level::Mid);
                if new == 0 || !mid_only {
                    continue;
                }
                let homed = done | new;
                if homed == ALL {
                    return Some(steps);
                }
                if !seen[usize::from(homed)] {
                    seen[usize::from(homed)] = true;
                    next.push(homed);
                }
            }
        }
        if next.is_empty() {
            return None;
        }
        frontier = next;
    }
    None
}

/// Flx of a list of primitives (Eq. 1); 0 for an empty list.
fn flx_of(primitives: &[Primitive]) -> Ratio {
    if primitives.is_empty() {
        return Ratio::ZERO;
    }
    let x: usize = primitives.iter().map(Primitive::dont_cares).sum();
    Ratio::new(x as u64, 6 * primitives.len() as u64)
}

/// Every rule of the grammar the vocabulary breaks, in rule order; empty when it lies in the
/// grammar's support.
pub fn violations(v: &Vocabulary) -> Vec<Violation> {
    violations_of(v.primitives())
}

/// [`violations`] for a list of named primitives, which need not make a valid [`Vocabulary`]
/// (e.g. two names for one posture).
pub fn violations_of(primitives: &[NamedPrimitive]) -> Vec<Violation> {
    let motors: Vec<Primitive> = primitives.iter().map(|p| p.motors).collect();
    let mut out = Vec::new();
    if !(MIN_SIZE..=MAX_SIZE).contains(&primitives.len()) {
        out.push(Violation::Size {
            count: primitives.len(),
        });
    }
    for p in primitives {
        if p.motors.dont_cares() == MOTORS.len() {
            out.push(Violation::SetsNothing {
                name: p.name.clone(),
                motors: p.motors,
            });
        }
    }
    for (i, p) in primitives.iter().enumerate() {
        if let Some(first) = primitives[..i].iter().find(|q| q.motors == p.motors) {
            out.push(Violation::Duplicate {
                first: first.name.clone(),
                second: p.name.clone(),
                motors: p.motors,
            });
        }
    }
    for p in primitives {
        if !legs_coordinated(&p.motors) {
            out.push(Violation::UncoordinatedLegs {
                name: p.name.clone(),
                motors: p.motors,
            });
        }
    }
    for p in primitives {
        let m = mirror(&p.motors);
        if !motors.contains(&m) {
            out.push(Violation::NoMirror {
                name: p.name.clone(),
                motors: p.motors,
                mirror: m,
            });
        }
    }
    if !motors.iter().any(|p| is_extreme(p.level(Motor::Twist))) {
        out.push(Violation::NoTwist);
    }
    if !motors.iter().any(|p| p.legs().into_iter().any(is_extreme)) {
        out.push(Violation::LegsNeverAct);
    }
    let steps = home_steps(&motors);
    if steps.is_none_or(|k| k > HOME_STEPS) {
        let never_mid = MOTORS
            .into_iter()
            .filter(|&m| !motors.iter().any(|p| p.level(m) == Level::Mid))
            .collect();
        out.push(Violation::NoHome { steps, never_mid });
    }
    let flx = flx_of(&motors);
    if flx > Ratio::new(FLX_BUDGET.0, FLX_BUDGET.1) {
        out.push(Violation::DontCareBudget { flx });
    }
    out
}

/// The Flx stratum F0–F4 of a value, `None` above the budget.
pub fn stratum_of(flx: Ratio) -> Option<usize> {
    if flx == Ratio::ZERO {
        return Some(0);
    }
    (1..STRATA).find(|&j| flx <= Ratio::new(j as u64, 8))
}

/// The Don't-Care counts T a vocabulary of `size` primitives has in stratum `stratum`:
/// Flx = T / (6 · size). F0: T = 0; Fj: 3·size·(j − 1) < 4T ≤ 3·size·j.
pub fn dont_care_range(stratum: usize, size: usize) -> (usize, usize) {
    assert!(stratum < STRATA, "stratum {stratum}");
    if stratum == 0 {
        return (0, 0);
    }
    (3 * size * (stratum - 1) / 4 + 1, 3 * size * stratum / 4)
}

/// Vocabulary `index` (0-based; E0001 is 0) gets stratum `index mod 5` and size
/// `6 + (index div 5) mod 2`: every block of ten covers each (stratum, size) once.
pub fn plan(index: usize) -> (usize, usize) {
    (index % STRATA, MIN_SIZE + (index / STRATA) % 2)
}

/// The canonical order of primitives: symbol by symbol in motor order, − < 0 < + < x.
fn canonical_key(p: &Primitive) -> [u8; 6] {
    p.levels().map(|l| match l {
        Level::Minus => 0,
        Level::Mid => 1,
        Level::Plus => 2,
        Level::DontCare => 3,
    })
}

/// A primitive's name in a sampled vocabulary: its motors with `-` as `m` and `+` as `p`
/// (`+-0x0+` → `pm0x0p`).
pub fn primitive_name(p: &Primitive) -> String {
    p.to_string()
        .chars()
        .map(|c| match c {
            '-' => 'm',
            '+' => 'p',
            other => other,
        })
        .collect()
}

/// The name of sampled vocabulary `index` (0-based): E0001, E0002, …
pub fn vocabulary_name(index: usize) -> String {
    format!("E{:04}", index + 1)
}

/// A uniform integer in `[0, m)` from whole `next_u64` draws: a draw `r` is kept when
/// `r < m · ⌊(2^64 − 1)/m⌋` and gives `r mod m`; otherwise the next draw is taken.
pub fn uniform(rng: &mut ChaCha8Rng, m: u64) -> u64 {
    assert!(m > 0, "uniform over an empty range");
    let limit = (u64::MAX / m) * m;
    loop {
        let r = rng.next_u64();
        if r < limit {
            return r % m;
        }
    }
}

fn binomial(n: usize, k: usize) -> u64 {
    if k > n {
        return 0;
    }
    let mut r: u128 = 1;
    for i in 0..k {
        r = r * (n - i) as u128 / (i + 1) as u128;
    }
    u64::try_from(r).expect("binomial fits in u64")
}

/// Orbits of the mirror on the primitive pool: one class per (kind, Don't-Cares per member).
/// Classes 0–5: self-mirror primitives with k = 0..5 Don't-Cares; classes 6–11: mirror pairs
/// whose members have k = 0..5 Don't-Cares each.
#[derive(Debug, Clone)]
struct OrbitClass {
    pair: bool,
    dont_cares: usize,
    /// In canonical order of their first member (a pair's canonically smaller member first).
    orbits: Vec<Vec<Primitive>>,
}

impl OrbitClass {
    fn members(&self) -> usize {
        if self.pair { 2 } else { 1 }
    }
}

/// Orbit classes: self-mirror with 0–5 Don't-Cares, then mirror pairs with 0–5 per member.
pub const CLASSES: usize = 12;

/// How many orbits of each class a vocabulary takes, and how many vocabularies that makes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Composition {
    /// Per class (self-mirror k = 0..5, then pairs k = 0..5).
    pub counts: [usize; CLASSES],
    /// Π C(orbits in class, count): the number of vocabularies of this composition.
    pub weight: u64,
}

/// The grammar's primitive pool, its orbit classes and the compositions of every (size, T).
#[derive(Debug, Clone)]
pub struct Sampler {
    classes: Vec<OrbitClass>,
    /// `table[size - MIN_SIZE][t]`, canonical order.
    table: Vec<Vec<Vec<Composition>>>,
}

impl Default for Sampler {
    fn default() -> Self {
        Sampler::new()
    }
}

impl Sampler {
    pub fn new() -> Sampler {
        let classes = orbit_classes();
        let table = (MIN_SIZE..=MAX_SIZE)
            .map(|size| {
                let (_, hi) = dont_care_range(STRATA - 1, size);
                (0..=hi).map(|t| compositions(&classes, size, t)).collect()
            })
            .collect();
        Sampler { classes, table }
    }

    /// Orbits per class: self-mirror k = 0..5, then pairs k = 0..5.
    pub fn class_sizes(&self) -> [usize; CLASSES] {
        std::array::from_fn(|c| self.classes[c].orbits.len())
    }

    /// The compositions of vocabularies of `size` primitives with `t` Don't-Cares, in the
    /// order the sampler walks them.
    pub fn compositions(&self, size: usize, t: usize) -> &[Composition] {
        &self.table[size - MIN_SIZE][t]
    }

    /// `count` distinct vocabularies E0001… from `seed` (docs/ensemble.md, "The sampling
    /// distribution"). Distinct from each other and from the built-in V1–V6.
    pub fn sample(&self, count: usize, seed: u64) -> Result<Vec<Vocabulary>, SampleError> {
        if count == 0 {
            return Err(SampleError::ZeroCount);
        }
        if count > MAX_COUNT {
            return Err(SampleError::TooMany { count });
        }
        let mut seen: HashSet<Vec<Primitive>> = Vocabularies::builtin()
            .all()
            .iter()
            .map(|v| canonical_set(v.primitives().iter().map(|p| p.motors).collect()))
            .collect();
        (0..count)
            .map(|index| {
                let primitives = self.draw(index, seed, &seen)?;
                seen.insert(canonical_set(primitives.clone()));
                let named = primitives
                    .iter()
                    .map(|p| NamedPrimitive {
                        name: primitive_name(p),
                        motors: *p,
                    })
                    .collect();
                Ok(Vocabulary::new(vocabulary_name(index), named)
                    .expect("a sampled vocabulary is a valid vocabulary"))
            })
            .collect()
    }

    /// The primitives of vocabulary `index`, in action order.
    fn draw(
        &self,
        index: usize,
        seed: u64,
        seen: &HashSet<Vec<Primitive>>,
    ) -> Result<Vec<Primitive>, SampleError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index as u64);
        let (stratum, size) = plan(index);
        let (lo, hi) = dont_care_range(stratum, size);
        let t = lo + uniform(&mut rng, (hi - lo + 1) as u64) as usize;
        let comps = self.compositions(size, t);
        let total: u64 = comps.iter().map(|c| c.weight).sum();
        for _ in 0..MAX_ATTEMPTS {
            let mut r = uniform(&mut rng, total);
            let comp = comps
                .iter()
                .find(|c| {
                    if r < c.weight {
                        true
                    } else {
                        r -= c.weight;
                        false
                    }
                })
                .expect("r < total");
            let mut primitives = Vec::with_capacity(size);
            for (class, &n) in self.classes.iter().zip(&comp.counts) {
                let mut left: Vec<usize> = (0..class.orbits.len()).collect();
                for _ in 0..n {
                    let k = uniform(&mut rng, left.len() as u64) as usize;
                    primitives.extend_from_slice(&class.orbits[left.remove(k)]);
                }
            }
            let primitives = canonical_set(primitives);
            if !violations_of(&named_by_motors(&primitives)).is_empty()
                || seen.contains(&primitives)
            {
                continue;
            }
            let mut order = primitives;
            for j in (1..order.len()).rev() {
                let k = uniform(&mut rng, (j + 1) as u64) as usize;
                order.swap(j, k);
            }
            return Ok(order);
        }
        Err(SampleError::Exhausted {
            index,
            attempts: MAX_ATTEMPTS,
        })
    }
}

/// `count` distinct vocabularies E0001… from `seed`: [`Sampler::sample`].
pub fn sample(count: usize, seed: u64) -> Result<Vec<Vocabulary>, SampleError> {
    Sampler::new().sample(count, seed)
}

/// Why no ensemble was sampled.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SampleError {
    #[error("an ensemble needs at least one vocabulary; the count is 0")]
    ZeroCount,
    #[error(
        "{count} vocabularies are more than the sampler draws at once ({MAX_COUNT} at most; \
         docs/ensemble.md, \"Limits\")"
    )]
    TooMany { count: usize },
    #[error(
        "vocabulary {}: no new vocabulary of the grammar in {attempts} draws",
        vocabulary_name_ref(.index)
    )]
    Exhausted { index: usize, attempts: u64 },
}

fn vocabulary_name_ref(index: &usize) -> String {
    vocabulary_name(*index)
}

fn canonical_set(mut primitives: Vec<Primitive>) -> Vec<Primitive> {
    primitives.sort_by_key(canonical_key);
    primitives
}

fn named_by_motors(primitives: &[Primitive]) -> Vec<NamedPrimitive> {
    primitives
        .iter()
        .map(|p| NamedPrimitive {
            name: primitive_name(p),
            motors: *p,
        })
        .collect()
}

/// The pool: every primitive but `xxxxxx` whose legs are coordinated (G2, G4), in canonical
/// order, grouped into mirror orbits.
fn orbit_classes() -> Vec<OrbitClass> {
    let mut classes: Vec<OrbitClass> = (0..CLASSES)
        .map(|c| OrbitClass {
            pair: c >= 6,
            dont_cares: c % 6,
            orbits: Vec::new(),
        })
        .collect();
    for i in 0..4usize.pow(6) {
        let p = Primitive::new(std::array::from_fn(|k| {
            Level::ALL[(i >> (2 * (5 - k))) & 3]
        }));
        if p.dont_cares() == MOTORS.len() || !legs_coordinated(&p) {
            continue;
        }
        let m = mirror(&p);
        let k = p.dont_cares();
        if m == p {
            classes[k].orbits.push(vec![p]);
        } else if canonical_key(&p) < canonical_key(&m) {
            classes[6 + k].orbits.push(vec![p, m]);
        }
    }
    classes
}

/// Every way to take `size` primitives with `t` Don't-Cares in all as whole orbits, counts
/// ascending class by class (lexicographic in the count vector).
fn compositions(classes: &[OrbitClass], size: usize, t: usize) -> Vec<Composition> {
    fn walk(
        classes: &[OrbitClass],
        c: usize,
        size: usize,
        t: usize,
        counts: &mut [usize; CLASSES],
        out: &mut Vec<Composition>,
    ) {
        if c == classes.len() {
            if size == 0 && t == 0 {
                let weight = classes
                    .iter()
                    .zip(counts.iter())
                    .map(|(cl, &n)| binomial(cl.orbits.len(), n))
                    .try_fold(1u64, u64::checked_mul)
                    .expect("composition weight fits in u64");
                if weight > 0 {
                    out.push(Composition {
                        counts: *counts,
                        weight,
                    });
                }
            }
            return;
        }
        let class = &classes[c];
        let (w, x) = (class.members(), class.members() * class.dont_cares);
        let mut n = 0;
        while n * w <= size && n * x <= t && n <= class.orbits.len() {
            counts[c] = n;
            walk(classes, c + 1, size - n * w, t - n * x, counts, out);
            n += 1;
        }
        counts[c] = 0;
    }
    let mut out = Vec::new();
    walk(classes, 0, size, t, &mut [0; CLASSES], &mut out);
    out
}

/// The header of a sampled file: what made it and how to read it.
pub fn sample_header(count: usize, seed: u64, include_paper: bool) -> Vec<String> {
    let paper = if include_paper {
        " --include-paper"
    } else {
        ""
    };
    vec![
        format!("Vocabularies sampled from the pre-registered grammar {GRAMMAR_VERSION}"),
        "(docs/ensemble.md, src/primitives/grammar.rs) by".to_owned(),
        format!("  runner ensemble sample --count {count} --seed {seed}{paper}"),
        "The same count, seed and grammar version give this file byte for byte; do not edit it."
            .to_owned(),
        "Motors in the order front-left, front-right, hind-left, hind-right, bend, twist;"
            .to_owned(),
        "- minimum, 0 mid, + maximum, x don't care. A sampled primitive's name spells its motors"
            .to_owned(),
        "(m for -, p for +). Above each vocabulary: its Co and Flx (docs/indices.md) and its Flx"
            .to_owned(),
        "stratum F0-F4 (docs/ensemble.md). The order of the primitives is the action numbering."
            .to_owned(),
    ]
}

/// `count` vocabularies from `seed`, after V1–V6 when `include_paper`, as YAML text.
pub fn sample_yaml(count: usize, seed: u64, include_paper: bool) -> Result<String, SampleError> {
    let mut all = if include_paper {
        Vocabularies::builtin().all().to_vec()
    } else {
        Vec::new()
    };
    all.extend(sample(count, seed)?);
    let vocabularies =
        Vocabularies::new(all).expect("sampled names E0001… differ from each other and from V1–V6");
    Ok(to_yaml(
        &vocabularies,
        &sample_header(count, seed, include_paper),
    ))
}

/// A YAML double-quoted scalar.
fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

/// The vocabularies in the format of `experiments/vocabularies.yaml` (which has no field for
/// the indices, and denies unknown ones): `header` as comment lines, then each vocabulary
/// after a comment with its size, Co, Flx and Flx stratum.
pub fn to_yaml(vocabularies: &Vocabularies, header: &[String]) -> String {
    let mut out = String::new();
    for line in header {
        if line.is_empty() {
            out.push_str("#\n");
        } else {
            let _ = writeln!(out, "# {line}");
        }
    }
    out.push_str("vocabularies:\n");
    for (i, v) in vocabularies.all().iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        let (co, flx) = (indices::vocabulary_co(v), indices::vocabulary_flx(v));
        let stratum = stratum_of(flx).map_or("above the budget".to_owned(), |s| format!("F{s}"));
        let _ = writeln!(
            out,
            "  # {}: {} primitives, Co {:.3} ({co}), Flx {:.3} ({flx}), stratum {stratum}",
            v.name(),
            v.primitives().len(),
            co.value(),
            flx.value(),
        );
        let _ = writeln!(out, "  - name: {}\n    primitives:", quoted(v.name()));
        let width = v
            .primitives()
            .iter()
            .map(|p| quoted(&p.name).chars().count() + 1)
            .max()
            .unwrap_or(0);
        for p in v.primitives() {
            let _ = writeln!(
                out,
                "      - {{ name: {:<width$} motors: \"{}\" }}",
                format!("{},", quoted(&p.name)),
                p.motors
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(s: &str) -> Primitive {
        s.parse().unwrap()
    }

    /// Named primitives from motor strings, named after their position (a, b, c, …).
    fn named(motors: &str) -> Vec<NamedPrimitive> {
        motors
            .split_whitespace()
            .enumerate()
            .map(|(i, m)| NamedPrimitive {
                name: ((b'a' + i as u8) as char).to_string(),
                motors: prim(m),
            })
            .collect()
    }

    #[test]
    fn mirror_worked_examples() {
        let cases = [
            ("+x+xx+", "x+x+x-"), // V1 left_back ↔ right_back
            ("+-+-x+", "-+-+x-"), // V1 roll_right ↔ roll_left
            ("--++xx", "--++xx"), // self-mirror: left and right alike, twist kept
            ("0000x+", "0000x-"),
            ("++++-0", "++++-0"),
        ];
        for (p, m) in cases {
            assert_eq!(mirror(&prim(p)), prim(m), "{p}");
            assert_eq!(
                mirror(&prim(m)),
                prim(p),
                "{m}: the mirror is an involution"
            );
        }
    }

    /// The support test: the paper's six as built here lie in the grammar, rule by rule as the
    /// table in docs/ensemble.md checks them by hand.
    #[test]
    fn v1_to_v6_satisfy_every_rule() {
        // (name, size, home steps, Flx, stratum)
        let expected = [
            ("V1", 7, 1, Ratio::new(1, 3), 3),
            ("V2", 6, 1, Ratio::new(1, 3), 3),
            ("V3", 7, 2, Ratio::new(1, 3), 3),
            ("V4", 6, 1, Ratio::ZERO, 0),
            ("V5", 6, 1, Ratio::new(1, 18), 1),
            ("V6", 7, 1, Ratio::new(5, 42), 1),
        ];
        let builtin = Vocabularies::builtin();
        for (name, size, home, flx, stratum) in expected {
            let v = builtin.get(name).unwrap();
            assert_eq!(violations(v), vec![], "{name}");
            let motors: Vec<Primitive> = v.primitives().iter().map(|p| p.motors).collect();
            assert_eq!(motors.len(), size, "{name}");
            assert_eq!(home_steps(&motors), Some(home), "{name}");
            assert_eq!(indices::vocabulary_flx(v), flx, "{name}");
            assert_eq!(stratum_of(flx), Some(stratum), "{name}");
        }
    }

    #[test]
    fn each_rule_refuses_its_counterexample() {
        // Each row breaks exactly one rule (docs/ensemble.md, "Counterexamples").
        let cases: Vec<(&str, &str, Vec<Violation>)> = vec![
            (
                "G1: V4 without head_off",
                "000000 +-+-0+ -+-+0- --++-+ --++--",
                vec![Violation::Size { count: 5 }],
            ),
            (
                "G1: eight primitives",
                "000000 ++++-0 +-+-0+ -+-+0- --++-+ --++-- ----00 ++++00",
                vec![Violation::Size { count: 8 }],
            ),
            (
                "G2: V4 with an all-x primitive",
                "000000 ++++-0 +-+-0+ -+-+0- --++-+ --++-- xxxxxx",
                vec![Violation::SetsNothing {
                    name: "g".into(),
                    motors: prim("xxxxxx"),
                }],
            ),
            (
                "G3: V4 with home twice",
                "000000 ++++-0 +-+-0+ -+-+0- --++-+ --++-- 000000",
                vec![Violation::Duplicate {
                    first: "a".into(),
                    second: "g".into(),
                    motors: prim("000000"),
                }],
            ),
            (
                "G4: V4 with diagonal rolls",
                "000000 ++++-0 +-0+0+ -++00- --++-+ --++--",
                vec![
                    Violation::UncoordinatedLegs {
                        name: "c".into(),
                        motors: prim("+-0+0+"),
                    },
                    Violation::UncoordinatedLegs {
                        name: "d".into(),
                        motors: prim("-++00-"),
                    },
                ],
            ),
            (
                "G5: V4 with roll_left replaced",
                "000000 ++++-0 +-+-0+ ----00 --++-+ --++--",
                vec![Violation::NoMirror {
                    name: "c".into(),
                    motors: prim("+-+-0+"),
                    mirror: prim("-+-+0-"),
                }],
            ),
            (
                "G6: V4 without twist",
                "000000 ++++-0 +-+-00 -+-+00 --++-0 ----00",
                vec![Violation::NoTwist],
            ),
            (
                "G7: the legs only go home",
                "000000 0000-0 0000+0 00000+ 00000- 0000++ 0000+-",
                vec![Violation::LegsNeverAct],
            ),
            (
                "G8: V3 with the bend never homed",
                "0000xx ++++xx ----xx --++xx xxxx+0 0000x+ 0000x-",
                vec![Violation::NoHome {
                    steps: None,
                    never_mid: vec![Motor::Bend],
                }],
            ),
            (
                "G8: home takes three primitives",
                "00xxxx xx00xx xxxx00 ++++x+ ++++x- --++xx",
                vec![Violation::NoHome {
                    steps: Some(3),
                    never_mid: vec![],
                }],
            ),
            (
                "G8: every motor has a mid, never all at once",
                "00++00 ++0000 +-+-0+ -+-+0- --++-+ --++--",
                vec![Violation::NoHome {
                    steps: None,
                    never_mid: vec![],
                }],
            ),
            (
                "G9: two thirds Don't-Care",
                "xxxx00 0000xx xxxxx+ xxxxx- +x+xxx x+x+xx",
                vec![Violation::DontCareBudget {
                    flx: Ratio::new(2, 3),
                }],
            ),
        ];
        for (what, motors, expected) in cases {
            let got = violations_of(&named(motors));
            assert_eq!(got, expected, "{what}");
            for v in &got {
                assert!(v.to_string().starts_with(v.rule()), "{what}: {v}");
            }
        }
        // G3 cannot reach a Vocabulary at all: the parser refuses one posture twice.
        assert!(
            Vocabulary::new(
                "T",
                named("000000 ++++-0 +-+-0+ -+-+0- --++-+ --++-- 000000")
            )
            .is_err()
        );
        let msg = violations_of(&named("00xxxx xx00xx xxxx00 ++++x+ ++++x- --++xx"))[0].to_string();
        assert!(msg.contains("takes 3 primitives"), "{msg}");
        let msg = violations_of(&named("0000xx ++++xx ----xx --++xx xxxx+0 0000x+ 0000x-"))[0]
            .to_string();
        assert!(msg.contains("no primitive sets bend to mid"), "{msg}");
    }

    #[test]
    fn strata_and_their_dont_care_counts() {
        // (stratum, size) → T range, as docs/ensemble.md tabulates it.
        let cases = [
            (0, 6, (0, 0)),
            (1, 6, (1, 4)),
            (2, 6, (5, 9)),
            (3, 6, (10, 13)),
            (4, 6, (14, 18)),
            (0, 7, (0, 0)),
            (1, 7, (1, 5)),
            (2, 7, (6, 10)),
            (3, 7, (11, 15)),
            (4, 7, (16, 21)),
        ];
        for (stratum, size, range) in cases {
            assert_eq!(
                dont_care_range(stratum, size),
                range,
                "F{stratum}, size {size}"
            );
            for t in range.0..=range.1 {
                let flx = Ratio::new(t as u64, 6 * size as u64);
                assert_eq!(stratum_of(flx), Some(stratum), "T {t}, size {size}");
            }
        }
        assert_eq!(stratum_of(Ratio::new(19, 36)), None);
        assert_eq!(plan(0), (0, 6));
        assert_eq!(plan(4), (4, 6));
        assert_eq!(plan(5), (0, 7));
        assert_eq!(plan(13), (3, 6));
    }

    #[test]
    fn pool_classes_and_the_worked_composition() {
        let s = Sampler::new();
        // Orbits: self-mirror k = 0..5 Don't-Cares, then pairs k = 0..5.
        assert_eq!(
            s.class_sizes(),
            [27, 36, 27, 24, 9, 4, 270, 441, 252, 54, 6, 1]
        );
        let pool: usize = s.classes.iter().map(|c| c.orbits.len() * c.members()).sum();
        assert_eq!(pool, 2175);
        // docs/ensemble.md's worked step: size 6, T = 0.
        let comps = s.compositions(6, 0);
        let summary: Vec<(usize, usize, u64)> = comps
            .iter()
            .map(|c| (c.counts[0], c.counts[6], c.weight))
            .collect();
        assert_eq!(
            summary,
            [
                (0, 3, 3_244_140),
                (2, 2, 12_746_565),
                (4, 1, 4_738_500),
                (6, 0, 296_010)
            ]
        );
        assert_eq!(comps.iter().map(|c| c.weight).sum::<u64>(), 21_025_215);
        // The largest cell still fits the u64 draw with room to spare.
        let largest = (0..=21)
            .map(|t| s.compositions(7, t).iter().map(|c| c.weight).sum::<u64>())
            .max()
            .unwrap();
        assert_eq!(largest, 60_453_702_594);
    }

    #[test]
    fn compositions_count_what_brute_force_counts() {
        // Mirror-closed sets of 2 and 3 pool primitives, counted by listing orbit subsets.
        let s = Sampler::new();
        let orbits: Vec<&Vec<Primitive>> = s.classes.iter().flat_map(|c| &c.orbits).collect();
        for size in [2usize, 3] {
            let mut by_t = vec![0u64; 6 * size + 1];
            let mut count = |chosen: &[&Vec<Primitive>]| {
                let n: usize = chosen.iter().map(|o| o.len()).sum();
                if n == size {
                    let t: usize = chosen
                        .iter()
                        .flat_map(|o| o.iter())
                        .map(|p| p.dont_cares())
                        .sum();
                    by_t[t] += 1;
                }
            };
            for a in 0..orbits.len() {
                count(&[orbits[a]]);
                for b in a + 1..orbits.len() {
                    count(&[orbits[a], orbits[b]]);
                    if size == 3 && orbits[a].len() + orbits[b].len() == 2 {
                        for c in b + 1..orbits.len() {
                            count(&[orbits[a], orbits[b], orbits[c]]);
                        }
                    }
                }
            }
            for (t, &n) in by_t.iter().enumerate() {
                let total: u64 = compositions(&s.classes, size, t)
                    .iter()
                    .map(|c| c.weight)
                    .sum();
                assert_eq!(total, n, "size {size}, T {t}");
            }
        }
    }

    #[test]
    fn uniform_stays_in_range_and_takes_one_draw_when_it_can() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for m in [1u64, 2, 3, 7, 1000, u64::MAX / 3 + 1] {
            for _ in 0..50 {
                assert!(uniform(&mut rng, m) < m);
            }
        }
        // A power of two rejects only the top m of 2^64 values: one draw, reduced mod m.
        let (mut a, mut b) = (ChaCha8Rng::seed_from_u64(8), ChaCha8Rng::seed_from_u64(8));
        for m in [1u64, 2, 8, 1024] {
            assert_eq!(uniform(&mut a, m), b.next_u64() % m);
        }
    }

    #[test]
    fn sampling_is_deterministic_and_prefix_stable() {
        let s = Sampler::new();
        let a = s.sample(12, 1).unwrap();
        assert_eq!(a, s.sample(12, 1).unwrap());
        assert_eq!(a[..5], s.sample(5, 1).unwrap()[..]);
        let b = s.sample(12, 2).unwrap();
        assert!(
            a.iter()
                .zip(&b)
                .all(|(x, y)| x.primitives() != y.primitives())
        );
        assert_eq!(
            sample_yaml(3, 9, true).unwrap(),
            sample_yaml(3, 9, true).unwrap()
        );
        assert_ne!(
            sample_yaml(3, 9, false).unwrap(),
            sample_yaml(3, 10, false).unwrap()
        );
    }

    /// The pre-registered ensemble is the seed-1 sequence: a change to the algorithm shows here
    /// first. If this fails, the change alters every ensemble: bump GRAMMAR_VERSION and record
    /// an amendment in docs/ensemble.md before updating the expectation.
    #[test]
    fn first_vocabulary_of_seed_1_is_pinned() {
        let v = sample(1, 1).unwrap();
        let motors: Vec<String> = v[0]
            .primitives()
            .iter()
            .map(|p| p.motors.to_string())
            .collect();
        assert_eq!(motors, PINNED_E0001, "{GRAMMAR_VERSION}");
    }

    /// E0001 of seed 1, as the independent re-implementation of docs/ensemble.md also draws it.
    const PINNED_E0001: [&str; 6] = ["++-00+", "++0-0-", "00++0-", "00++0+", "000000", "-----0"];

    #[test]
    fn a_sample_is_distinct_valid_and_spans_the_strata() {
        let k = 60;
        let sampled = sample(k, 1).unwrap();
        let builtin = Vocabularies::builtin();
        let mut sets: Vec<Vec<Primitive>> = builtin
            .all()
            .iter()
            .map(|v| canonical_set(v.primitives().iter().map(|p| p.motors).collect()))
            .collect();
        let mut per_stratum = [0usize; STRATA];
        for (i, v) in sampled.iter().enumerate() {
            assert_eq!(v.name(), vocabulary_name(i));
            assert_eq!(violations(v), vec![], "{}", v.name());
            let (stratum, size) = plan(i);
            assert_eq!(v.primitives().len(), size, "{}", v.name());
            assert_eq!(
                stratum_of(indices::vocabulary_flx(v)),
                Some(stratum),
                "{}",
                v.name()
            );
            per_stratum[stratum] += 1;
            for p in v.primitives() {
                assert_eq!(p.name, primitive_name(&p.motors));
            }
            let set = canonical_set(v.primitives().iter().map(|p| p.motors).collect());
            assert!(!sets.contains(&set), "{} repeats a vocabulary", v.name());
            sets.push(set);
        }
        assert_eq!(per_stratum, [k / STRATA; STRATA]);
        assert_eq!(vocabulary_name(0), "E0001");
        assert_eq!(primitive_name(&prim("+-0x0+")), "pm0x0p");
    }

    #[test]
    fn counts_out_of_range_are_refused() {
        assert_eq!(sample(0, 1), Err(SampleError::ZeroCount));
        assert_eq!(
            sample(MAX_COUNT + 1, 1),
            Err(SampleError::TooMany {
                count: MAX_COUNT + 1
            })
        );
    }

    #[test]
    fn yaml_round_trip() {
        let mut all = Vocabularies::builtin().all().to_vec();
        all.extend(sample(10, 3).unwrap());
        let vocabularies = Vocabularies::new(all).unwrap();
        let text = to_yaml(&vocabularies, &sample_header(10, 3, true));
        assert_eq!(Vocabularies::from_yaml(&text).unwrap(), vocabularies);
        assert!(text.starts_with("# Vocabularies sampled"), "{text}");
        assert!(
            text.contains("  # V4: 6 primitives, Co 0.565 (61/108), Flx 0.000 (0), stratum F0\n"),
            "{text}"
        );
        assert_eq!(
            Vocabularies::from_yaml(&sample_yaml(4, 3, false).unwrap())
                .unwrap()
                .all(),
            &sample(4, 3).unwrap()[..]
        );
        // Names are quoted, so odd characters survive.
        let odd = Vocabulary::new(
            "q\"uote\\d",
            named("000000 ++++-0 +-+-0+ -+-+0- --++-+ --++--"),
        )
        .unwrap();
        let odd = Vocabularies::new(vec![odd]).unwrap();
        assert_eq!(Vocabularies::from_yaml(&to_yaml(&odd, &[])).unwrap(), odd);
    }
}
