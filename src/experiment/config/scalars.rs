//! Validated scalars: newtypes whose deserialisers range-check the value where it is, so the
//! error names the value's line and column and the valid range.

use std::fmt;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};
use serde_saphyr::Location;

use super::LogLevel;
use super::ranges;
use super::wording::{shown, source_at};
use crate::robot::Head;

/// A YAML scalar read as a number, or an error that shows what was there instead.
pub(super) enum Num {
    Float(f64),
    Int(i128),
}

pub(super) struct NumVisitor;

impl<'de> serde::de::Visitor<'de> for NumVisitor {
    type Value = Num;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number")
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Num, E> {
        Ok(Num::Float(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Num, E> {
        Ok(Num::Int(v as i128))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Num, E> {
        Ok(Num::Int(v as i128))
    }
    // Integers beyond 64 bits (YAML allows any length): a number, so the range check says
    // "out of range" in the user's words (serde's default is "invalid type: … as u128").
    fn visit_i128<E: serde::de::Error>(self, v: i128) -> Result<Num, E> {
        Ok(Num::Int(v))
    }
    fn visit_u128<E: serde::de::Error>(self, v: u128) -> Result<Num, E> {
        Ok(Num::Int(i128::try_from(v).unwrap_or(i128::MAX)))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Num, E> {
        Err(E::custom(format!("'{}' is not a number", shown(v))))
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<Num, E> {
        Err(E::custom(format!("{v} is not a number")))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<Num, E> {
        Err(E::custom("an empty value is not a number"))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, _: A) -> Result<Num, A::Error> {
        Err(A::Error::custom("a list is not a number"))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, _: A) -> Result<Num, A::Error> {
        Err(A::Error::custom("a mapping is not a number"))
    }
}

/// A number, or an error in the user's words followed by `what` (the valid values).
pub(super) fn number<'de, D: Deserializer<'de>>(d: D, what: &str) -> Result<Num, D::Error> {
    d.deserialize_any(NumVisitor).map_err(|e| {
        let message = strip_location(&e.to_string());
        // serde-saphyr's own wordings of a non-finite float and a missing key.
        let message = if let Some(rest) = message.strip_prefix("non-finite float `") {
            let value = rest.split('`').next().unwrap_or("");
            format!("{} is not a finite number", shown(value))
        } else if let Some(rest) = message.strip_prefix("missing field `") {
            let field = rest.split('`').next().unwrap_or("");
            format!("the key '{field}' is missing; add it")
        } else {
            message
        };
        D::Error::custom(format!("{message}; {what}"))
    })
}

pub(super) fn finite_number<'de, D: Deserializer<'de>>(d: D, what: &str) -> Result<f64, D::Error> {
    let v = match number(d, what)? {
        Num::Float(v) => v,
        Num::Int(i) => i as f64,
    };
    if !v.is_finite() {
        return Err(D::Error::custom(format!("{v} is not finite; {what}")));
    }
    Ok(v)
}

/// Removes serde-saphyr's " at line L, column C" from a message (we print the location first).
pub(super) fn strip_location(message: &str) -> String {
    fn digits(s: &str) -> usize {
        s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len())
    }
    let mut out = message.to_owned();
    let mut from = 0;
    while let Some(found) = out[from..].find(" at line ") {
        let at = from + found;
        let mut end = at + " at line ".len();
        let n = digits(&out[end..]);
        end += n;
        let rest = &out[end..];
        let sep = [", column ", " column "]
            .into_iter()
            .find(|p| rest.starts_with(p));
        match sep {
            Some(p) if n > 0 && digits(&rest[p.len()..]) > 0 => {
                end += p.len() + digits(&rest[p.len()..]);
                out.replace_range(at..end, "");
            }
            _ => from = at + 1,
        }
    }
    out.trim_end().to_owned()
}

/// A positive, finite duration in seconds (whether it spans a control tick is checked once
/// the servo's period is known, see [`at_least_a_tick`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub(super) struct Seconds(pub(super) f64);

impl<'de> Deserialize<'de> for Seconds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let what = "valid: a positive, finite number of seconds";
        let v = finite_number(d, what)?;
        if v <= 0.0 {
            return Err(D::Error::custom(format!(
                "{} s is not positive; {what}",
                ranges::num(v)
            )));
        }
        Ok(Seconds(v))
    }
}

/// `physics.timestep`: the range of `<option timestep>` ([`crate::mujoco::TIMESTEP_RANGE`]),
/// so one quantity has one range whichever file sets it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub(super) struct Timestep(pub(super) f64);

impl<'de> Deserialize<'de> for Timestep {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let max = crate::mujoco::MAX_TIMESTEP_S;
        let what = format!(
            "valid: a positive number of seconds, at most {max}, as for <option timestep> \
             (MiniDog6M uses 0.002)"
        );
        let v = finite_number(d, &what)?;
        if !crate::mujoco::TIMESTEP_RANGE.admits(v) {
            let why = if v <= 0.0 {
                "is not positive"
            } else {
                "is too long"
            };
            return Err(D::Error::custom(format!(
                "timestep {} s {why}; {what}",
                ranges::num(v)
            )));
        }
        Ok(Timestep(v))
    }
}

/// A probability or rate in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub(super) struct Unit(pub(super) f64);

impl<'de> Deserialize<'de> for Unit {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let what = "valid: a number from 0 to 1";
        let v = finite_number(d, what)?;
        if !(0.0..=1.0).contains(&v) {
            return Err(D::Error::custom(format!(
                "{} is outside [0, 1]; {what}",
                ranges::num(v)
            )));
        }
        Ok(Unit(v))
    }
}

/// An integer within an inclusive range; `key` and `what` name it for the message.
pub(super) fn bounded<'de, D: Deserializer<'de>>(
    d: D,
    key: &str,
    lo: u64,
    hi: u64,
    what: &str,
) -> Result<u64, D::Error> {
    let valid = format!("valid: a whole number of {what} from {lo} to {hi}");
    let v = match number(d, &valid)? {
        Num::Int(i) => i,
        // A whole number written as a float (`1e3`) out of range is out of range, not a fraction.
        Num::Float(f) if f.fract() == 0.0 && (f < lo as f64 || f > hi as f64) => {
            return Err(D::Error::custom(format!(
                "{key} {} is out of range; {valid}",
                ranges::num(f)
            )));
        }
        Num::Float(f) => {
            let example = if f.is_finite() {
                ranges::num(f.round().clamp(lo as f64, hi as f64))
            } else {
                lo.to_string()
            };
            return Err(D::Error::custom(format!(
                "{key} must be a whole number, e.g. {example}; {valid}"
            )));
        }
    };
    if v < lo as i128 || v > hi as i128 {
        return Err(D::Error::custom(format!(
            "{key} {v} is out of range; {valid}"
        )));
    }
    Ok(v as u64)
}

macro_rules! bounded_int {
    ($name:ident, $key:expr, $lo:expr, $hi:expr, $what:expr) => {
        #[derive(Debug, Clone, Copy, PartialEq, Serialize)]
        #[serde(transparent)]
        pub(super) struct $name(pub(super) u64);
        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                bounded(d, $key, $lo, $hi, $what).map($name)
            }
        }
    };
}

bounded_int!(Jobs, "jobs", 1, 512, "worker threads");
bounded_int!(Depth, "search.depth", 1, 12, "primitives per sequence");
// Seeds and episodes: whole runs of the learner; the long-run guard refuses what would take
// days long before these ends.
bounded_int!(Seeds, "learning.seeds", 1, 10_000, "learning runs");
bounded_int!(Episodes, "learning.episodes", 1, 1_000_000_000, "episodes");
// At most what `<size memory>` may ask (one range for one quantity).
bounded_int!(
    MemoryBytes,
    "memory_bytes",
    1024,
    crate::mujoco::MAX_ARENA_BYTES,
    "bytes"
);

/// A random seed: any whole number from 0 to 2^64 − 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub(super) struct Seed(pub(super) u64);

impl<'de> Deserialize<'de> for Seed {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let valid = format!("valid: a whole number from 0 to {}", u64::MAX);
        match number(d, &valid)? {
            Num::Int(i) if (0..=u64::MAX as i128).contains(&i) => Ok(Seed(i as u64)),
            Num::Int(i) => Err(D::Error::custom(format!("{i} is out of range; {valid}"))),
            Num::Float(f) => Err(D::Error::custom(format!(
                "seed must be a whole number, not {}; {valid}",
                ranges::num(f)
            ))),
        }
    }
}

/// A yes/no setting: `true` or `false`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub(super) struct Flag(pub(super) bool);

pub(super) struct FlagVisitor;

pub(super) const FLAG_RULE: &str = "valid: true, false";

impl<'de> serde::de::Visitor<'de> for FlagVisitor {
    type Value = Flag;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("true or false")
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<Flag, E> {
        Ok(Flag(v))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Flag, E> {
        Err(E::custom(format!(
            "'{}' is not true or false; {FLAG_RULE}",
            shown(v)
        )))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Flag, E> {
        Err(E::custom(format!("{v} is not true or false; {FLAG_RULE}")))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Flag, E> {
        Err(E::custom(format!("{v} is not true or false; {FLAG_RULE}")))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Flag, E> {
        Err(E::custom(format!("{v} is not true or false; {FLAG_RULE}")))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<Flag, E> {
        Err(E::custom(format!(
            "an empty value is not true or false; {FLAG_RULE}"
        )))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, _: A) -> Result<Flag, A::Error> {
        Err(A::Error::custom(format!(
            "a list is not true or false; {FLAG_RULE}"
        )))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, _: A) -> Result<Flag, A::Error> {
        Err(A::Error::custom(format!(
            "a mapping is not true or false; {FLAG_RULE}"
        )))
    }
}

impl<'de> Deserialize<'de> for Flag {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(FlagVisitor)
    }
}

/// A name that is safe as a file-name component: letters, digits, `_`, `-`, `.`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(transparent)]
pub(super) struct Name(pub(super) String);

/// Longest name, in characters (names become file names).
pub(super) const NAME_MAX: usize = 100;

pub(super) const NAME_RULE: &str =
    "valid: letters, digits, '_', '-' and '.', not starting with '.'";

pub(super) fn check_name(s: &str) -> Result<(), String> {
    if s.chars().count() > NAME_MAX {
        return Err(format!(
            "'{}' is too long for a name; valid: at most {NAME_MAX} characters",
            shown(s)
        ));
    }
    let ok = !s.is_empty()
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(format!("'{}' is not a usable name; {NAME_RULE}", shown(s)))
    }
}

impl<'de> Deserialize<'de> for Name {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // serde-saphyr hands a plain scalar's source text to a string (so `1e3` stays "1e3").
        let s = String::deserialize(d)?;
        check_name(&s).map_err(D::Error::custom)?;
        Ok(Name(s))
    }
}

/// A word from a fixed list, read without serde's enum machinery so every wrong value (a list,
/// a number, another word) gets the same message listing the valid words.
pub(super) struct WordVisitor {
    pub(super) what: &'static str,
    pub(super) words: &'static [&'static str],
}

impl WordVisitor {
    fn wrong<E: serde::de::Error>(&self, written: impl fmt::Display) -> E {
        E::custom(format!(
            "{written} is not {}; valid: {}",
            self.what,
            self.words.join(", ")
        ))
    }
}

impl<'de> serde::de::Visitor<'de> for WordVisitor {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.what)
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<usize, E> {
        self.words
            .iter()
            .position(|w| *w == v)
            .ok_or_else(|| self.wrong(format!("'{}'", shown(v))))
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<usize, E> {
        Err(self.wrong(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<usize, E> {
        Err(self.wrong(v))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<usize, E> {
        Err(self.wrong(v))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<usize, E> {
        Err(self.wrong(v))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<usize, E> {
        Err(self.wrong("an empty value"))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, _: A) -> Result<usize, A::Error> {
        Err(self.wrong("a list"))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, _: A) -> Result<usize, A::Error> {
        Err(self.wrong("a mapping"))
    }
}

/// A head name as written (`grid.heads`, `physics.heads`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct HeadName(pub(super) Head);

impl<'de> Deserialize<'de> for HeadName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        const WORDS: &[&str] = &["original", "vertical", "round"];
        let i = d.deserialize_any(WordVisitor {
            what: "a head",
            words: WORDS,
        })?;
        Ok(HeadName(Head::ALL[i]))
    }
}

/// `logging:` as written.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct LogLevelFile(pub(super) LogLevel);

impl<'de> Deserialize<'de> for LogLevelFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let i = d.deserialize_any(WordVisitor {
            what: "a logging level",
            words: &["none", "solutions", "all"],
        })?;
        Ok(LogLevelFile(
            [LogLevel::None, LogLevel::Solutions, LogLevel::All][i],
        ))
    }
}

/// A parameter value as written, for the range table ([`ranges`]): any scalar, list or
/// mapping is accepted here (a non-finite float too), so the message about it can name its
/// field and valid range.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Written(pub(super) ranges::Value);

pub(super) struct WrittenVisitor;

impl<'de> serde::de::Visitor<'de> for WrittenVisitor {
    type Value = ranges::Value;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a value")
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<ranges::Value, E> {
        Ok(ranges::Value::Bool(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ranges::Value, E> {
        Ok(ranges::Value::Number(v as f64))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ranges::Value, E> {
        Ok(ranges::Value::Number(v as f64))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<ranges::Value, E> {
        Ok(ranges::Value::Number(v))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<ranges::Value, E> {
        Ok(ranges::Value::Text(v.to_owned()))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<ranges::Value, E> {
        Ok(ranges::Value::Null)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> Result<ranges::Value, A::Error> {
        let mut items = Vec::new();
        while let Some(Written(v)) = seq.next_element()? {
            items.push(v);
        }
        Ok(ranges::Value::List(items))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut map: A,
    ) -> Result<ranges::Value, A::Error> {
        while map
            .next_entry::<serde::de::IgnoredAny, serde::de::IgnoredAny>()?
            .is_some()
        {}
        Ok(ranges::Value::Map)
    }
}

impl<'de> Deserialize<'de> for Written {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match d.deserialize_any(WrittenVisitor) {
            Ok(v) => Ok(Written(v)),
            // serde-saphyr refuses `.nan`/`.inf` where any type may come, after reading the
            // scalar; keep it as a number that no range admits.
            Err(e) if e.to_string().starts_with("non-finite float") => {
                Ok(Written(ranges::Value::Number(f64::NAN)))
            }
            Err(e) => Err(e),
        }
    }
}

impl Written {
    /// As JSON, for a parameter struct (whole numbers as integers, for count fields).
    pub(super) fn to_json(&self) -> serde_json::Value {
        fn json(v: &ranges::Value) -> serde_json::Value {
            match v {
                ranges::Value::Number(n) if n.fract() == 0.0 && n.abs() < 9e15 => {
                    serde_json::json!(*n as i64)
                }
                ranges::Value::Number(n) => serde_json::json!(*n),
                ranges::Value::Text(t) => serde_json::json!(t),
                ranges::Value::Bool(b) => serde_json::json!(b),
                ranges::Value::Null => serde_json::Value::Null,
                ranges::Value::List(items) => items.iter().map(json).collect(),
                ranges::Value::Map => serde_json::json!({}),
            }
        }
        json(&self.0)
    }
}

/// A field's value checked against its rule of [`ranges::FIELDS`]: `Err` is the message,
/// `path value [unit] problem; valid: …`, with the value as the user wrote it.
pub(super) fn check_field(
    text: &str,
    at: Location,
    path: &str,
    field: &ranges::Field,
    value: &ranges::Value,
    tick: f64,
) -> Result<(), String> {
    field.rule.check(value, tick).map_err(|problem| {
        let written = shown(&source_at(text, at));
        if written.is_empty() {
            return format!("{path} has no value; valid: {}", field.rule.valid(tick));
        }
        let unit = match (field.rule.unit(), value) {
            (Some(u), ranges::Value::Number(n)) if n.is_finite() => format!(" {u}"),
            _ => String::new(),
        };
        format!(
            "{path} {written}{unit} {problem}; valid: {}",
            field.rule.valid(tick)
        )
    })
}
