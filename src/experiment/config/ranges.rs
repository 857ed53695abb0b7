//! The valid range of every number an experiment file sets (the gait, servo, knockdown, criteria
//! and learning parameters), checked at load so a value that would make the simulation
//! meaningless (NaN, a zero frequency, a push of 1e308 N, a hold shorter than one control tick)
//! is refused with its location instead of running to a silent "ok".
//!
//! Ranges are physical where physics decides (joint ranges of `mjcf/minidog6m.xml`, tilts up to
//! a right angle), and generous where a larger value only costs time: how long to simulate is
//! bounded by 10^6 s here and, far below that, by the long-run guard of `runner check`.
//! `markdown_table` writes the table of docs/reliability.md from this one list.

use std::fmt;

pub use crate::interval::{End, Interval, num};

/// What a field holds and which values are valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// One number in `range`, in `unit`.
    Real { unit: &'static str, range: Interval },
    /// A duration in seconds: at least one control tick (shorter ones would simulate nothing),
    /// at most `max`.
    Duration { max: f64 },
    /// `[low, high]`, a range drawn from uniformly: `lo <= low <= high <= hi`, in `unit`.
    Span {
        unit: &'static str,
        lo: f64,
        hi: f64,
    },
    /// `[linear, angular]` speed thresholds: m/s from 0 to `linear`, rad/s from 0 to `angular`.
    Speeds { linear: f64, angular: f64 },
    /// A whole number from `lo` to `hi`.
    Whole { lo: u64, hi: u64 },
    /// One of these words.
    Choice(&'static [&'static str]),
}

/// Longest duration any field may ask to simulate, s (11.6 days; the long-run guard refuses
/// runs far shorter than that unless asked).
pub const LONGEST_S: f64 = 1e6;

/// A field of a parameter section, with its rule and why the range is what it is.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// `section.field` as written in an experiment file (`gait.<legs>.…` for the four legs).
    pub path: &'static str,
    pub rule: Rule,
    pub why: &'static str,
}

const fn real(unit: &'static str, lo: End, hi: End) -> Rule {
    Rule::Real {
        unit,
        range: Interval { lo, hi },
    }
}

use End::{Closed, Open};

/// Every number of the search's hold, the servo, criteria, knockdown and gait sections (the
/// learning numbers and `search.depth` are checked by their types in `config`).
pub const FIELDS: &[Field] = &[
    Field {
        path: "search.hold_s",
        rule: Rule::Duration { max: LONGEST_S },
        why: "shorter than a tick would simulate nothing and find no solutions",
    },
    Field {
        path: "servo.speed_rad_s",
        rule: real("rad/s", Open(0.0), Closed(1000.0)),
        why: "0 would never move; at 1000 rad/s a setpoint crosses any joint range in one tick",
    },
    Field {
        path: "servo.control_period_s",
        rule: real("s", Closed(0.001), Closed(0.1)),
        why: "at least a physics step's scale; slower than 10 Hz cannot follow the 3.8 Hz gait",
    },
    Field {
        path: "criteria.settle_s",
        rule: Rule::Duration { max: LONGEST_S },
        why: "shorter than a tick would judge before any settling",
    },
    Field {
        path: "criteria.still_for_s",
        rule: Rule::Duration { max: LONGEST_S },
        why: "at most 32 ticks, what the robot remembers of its motion (checked separately)",
    },
    Field {
        path: "criteria.still_speed",
        rule: Rule::Speeds {
            linear: 10.0,
            angular: 100.0,
        },
        why: "speeds below which the root counts as still; [0, 0] never counts as still",
    },
    Field {
        path: "criteria.max_tilt_deg",
        rule: real("degrees", Open(0.0), Closed(90.0)),
        why: "0 can never be met; beyond 90 degrees the robot lies on its side",
    },
    Field {
        path: "criteria.min_height_m",
        rule: real("m", Closed(0.0), Closed(1.0)),
        why: "the torso stands 0.108 m high with the legs at mid; 1 m is far above any pose",
    },
    Field {
        path: "criteria.run_s",
        rule: Rule::Duration { max: LONGEST_S },
        why: "shorter than a tick would never run the gait",
    },
    Field {
        path: "criteria.run_max_tilt_deg",
        rule: real("degrees", Open(0.0), Closed(90.0)),
        why: "as max_tilt_deg",
    },
    Field {
        path: "knockdown.run_before_push_s",
        rule: Rule::Span {
            unit: "s",
            lo: 0.0,
            hi: LONGEST_S,
        },
        why: "a time drawn uniformly; 0 pushes at once",
    },
    Field {
        path: "knockdown.force_n",
        rule: Rule::Span {
            unit: "N",
            lo: 0.0,
            hi: 1000.0,
        },
        why: "the robot weighs 11 N (1.12 kg); 1000 N is far beyond any knockdown",
    },
    Field {
        path: "knockdown.push_duration_s",
        rule: Rule::Duration { max: 10.0 },
        why: "a push, not a steady force; shorter than a tick would push nothing",
    },
    Field {
        path: "knockdown.elevation_deg",
        rule: Rule::Span {
            unit: "degrees",
            lo: -90.0,
            hi: 90.0,
        },
        why: "elevation above the ground plane: straight down to straight up",
    },
    Field {
        path: "knockdown.fall_tilt_deg",
        rule: real("degrees", Open(0.0), Closed(180.0)),
        why: "0 would count every trial as falling at once; 180 is upside down",
    },
    Field {
        path: "knockdown.reflex",
        rule: Rule::Choice(&["mid", "hold_gait"]),
        why: "what the motors do once the fall is detected",
    },
    Field {
        path: "knockdown.max_run_after_push_s",
        rule: Rule::Duration { max: LONGEST_S },
        why: "shorter than a tick would never see the push act",
    },
    Field {
        path: "knockdown.max_pushes",
        rule: Rule::Whole { lo: 1, hi: 1000 },
        why: "at least one push; a robot still up after 1000 is not going to fall",
    },
    Field {
        path: "knockdown.max_settle_s",
        rule: Rule::Duration { max: LONGEST_S },
        why: "shorter than a tick would never settle",
    },
    Field {
        path: "knockdown.still_speed",
        rule: Rule::Speeds {
            linear: 10.0,
            angular: 100.0,
        },
        why: "as criteria.still_speed",
    },
    Field {
        path: "knockdown.still_for_s",
        rule: Rule::Duration { max: 60.0 },
        why: "a stillness window; shorter than a tick is always met",
    },
    Field {
        path: "knockdown.nudge_n",
        rule: real("N", Closed(0.0), Closed(100.0)),
        why: "a small disturbance; 0 disables the nudge",
    },
    Field {
        path: "knockdown.nudge_s",
        rule: Rule::Duration { max: 10.0 },
        why: "shorter than a tick would nudge nothing",
    },
    Field {
        path: "gait.<legs>.amplitude_deg",
        rule: real("degrees", Closed(0.0), Closed(270.0)),
        why: "at most the leg joints' span (-135 to 135 degrees in mjcf/minidog6m.xml)",
    },
    Field {
        path: "gait.bend.amplitude_deg",
        rule: real("degrees", Closed(0.0), Closed(90.0)),
        why: "at most the bend joint's span (-45 to 45 degrees)",
    },
    Field {
        path: "gait.twist.amplitude_deg",
        rule: real("degrees", Closed(0.0), Closed(180.0)),
        why: "at most the twist joint's span (-90 to 90 degrees)",
    },
    Field {
        path: "gait.<motor>.frequency_hz",
        rule: real("Hz", Open(0.0), Closed(20.0)),
        why: "0 is no gait; 20 Hz is 5 ticks per period at 100 Hz control",
    },
    Field {
        path: "gait.<legs>.offset_deg",
        rule: real("degrees", Closed(-135.0), Closed(135.0)),
        why: "within the leg joints' range",
    },
    Field {
        path: "gait.bend.offset_deg",
        rule: real("degrees", Closed(-45.0), Closed(45.0)),
        why: "within the bend joint's range",
    },
    Field {
        path: "gait.twist.offset_deg",
        rule: real("degrees", Closed(-90.0), Closed(90.0)),
        why: "within the twist joint's range",
    },
    Field {
        path: "gait.<motor>.phase_deg",
        rule: real("degrees", Closed(-360.0), Closed(360.0)),
        why: "one turn either way says every phase",
    },
];

/// The four leg motors of the gait file (they share their ranges).
pub const LEGS: [&str; 4] = ["front_left", "front_right", "hind_left", "hind_right"];

/// The rule of `section.field` (for the gait: `gait.<motor>.<field>`), if it has one.
pub fn rule(path: &str) -> Option<&'static Field> {
    if let Some(rest) = path.strip_prefix("gait.") {
        let (motor, field) = rest.split_once('.')?;
        let class = if LEGS.contains(&motor) {
            "<legs>"
        } else if motor == "bend" || motor == "twist" {
            motor
        } else {
            return None;
        };
        return FIELDS.iter().find(|f| {
            f.path == format!("gait.{class}.{field}") || f.path == format!("gait.<motor>.{field}")
        });
    }
    FIELDS.iter().find(|f| f.path == path)
}

impl Rule {
    /// What is valid, after "valid: ". `tick` is one control tick, s.
    pub fn valid(&self, tick: f64) -> String {
        match *self {
            Rule::Real { unit, range } => format!("a number {}", range.words(unit)),
            Rule::Duration { max } => format!(
                "at least one control tick ({} s, servo.control_period_s) and at most {} s",
                num(tick),
                num(max)
            ),
            Rule::Span { unit, lo, hi } => format!(
                "[low, high] with {} <= low <= high <= {} {unit}",
                num(lo),
                num(hi)
            ),
            Rule::Speeds { linear, angular } => format!(
                "[linear, angular]: a speed from 0 to {} m/s and one from 0 to {} rad/s",
                num(linear),
                num(angular)
            ),
            Rule::Whole { lo, hi } => format!("a whole number from {lo} to {hi}"),
            Rule::Choice(words) => words.join(", "),
        }
    }

    /// The unit written after a single value in a message ("0 Hz"), if any.
    pub fn unit(&self) -> Option<&'static str> {
        match *self {
            Rule::Real { unit, .. } => Some(unit),
            Rule::Duration { .. } => Some("s"),
            _ => None,
        }
    }

    /// Whether `value` is valid; the problem in words otherwise (without the value itself,
    /// which the caller shows as the user wrote it).
    pub fn check(&self, value: &Value, tick: f64) -> Result<(), String> {
        let what = |v: &Value| match v {
            Value::Number(_) => "a number",
            Value::Text(_) => "a text",
            Value::Bool(_) => "a yes/no value",
            Value::Null => "empty",
            Value::List(_) => "a list",
            Value::Map => "a mapping",
        };
        if let Value::Number(v) = value
            && !v.is_finite()
        {
            return Err("is not a finite number".into());
        }
        match (*self, value) {
            (Rule::Real { range, .. }, Value::Number(v)) => {
                if range.admits(*v) {
                    Ok(())
                } else {
                    Err("is out of range".into())
                }
            }
            (Rule::Duration { max }, Value::Number(v)) => {
                if *v <= 0.0 {
                    Err("is not positive".into())
                } else if *v < tick {
                    Err(format!(
                        "is shorter than one control tick ({} s, servo.control_period_s)",
                        num(tick)
                    ))
                } else if *v >= tick && *v <= max {
                    Ok(())
                } else {
                    Err("is out of range".into())
                }
            }
            (Rule::Span { lo, hi, .. }, Value::List(items)) => match items.as_slice() {
                [Value::Number(a), Value::Number(b)] if *a > *b => {
                    Err("is not a range: low is above high".into())
                }
                [Value::Number(a), Value::Number(b)] => {
                    let range = Interval::closed(lo, hi);
                    if range.admits(*a) && range.admits(*b) {
                        Ok(())
                    } else {
                        Err("is out of range".into())
                    }
                }
                _ => Err("is not two numbers".into()),
            },
            (Rule::Speeds { linear, angular }, Value::List(items)) => match items.as_slice() {
                [Value::Number(a), Value::Number(b)] => {
                    if Interval::non_negative(linear).admits(*a)
                        && Interval::non_negative(angular).admits(*b)
                    {
                        Ok(())
                    } else {
                        Err("is out of range".into())
                    }
                }
                _ => Err("is not two numbers".into()),
            },
            (Rule::Whole { lo, hi }, Value::Number(v)) => {
                if v.fract() != 0.0 {
                    Err(format!("must be a whole number, e.g. {}", num(v.round())))
                } else if *v >= lo as f64 && *v <= hi as f64 {
                    Ok(())
                } else {
                    Err("is out of range".into())
                }
            }
            (Rule::Choice(words), Value::Text(t)) => {
                if words.contains(&t.as_str()) {
                    Ok(())
                } else {
                    Err(format!("is not one of {}", words.join(", ")))
                }
            }
            (Rule::Choice(_), other) => Err(format!("is {}, not a word", what(other))),
            (Rule::Span { .. } | Rule::Speeds { .. }, other) => {
                Err(format!("is {}, not a list of two numbers", what(other)))
            }
            (_, other) => Err(format!("is {}, not a number", what(other))),
        }
    }
}

/// A value as written in YAML, in the terms the rules speak of.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Text(String),
    Bool(bool),
    Null,
    List(Vec<Value>),
    Map,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let valid = match *self {
            Rule::Duration { max } => format!("one control tick to {} s", num(max)),
            other => other.valid(0.01),
        };
        f.write_str(&valid)
    }
}

/// The unit column of the table.
fn unit_of(rule: &Rule) -> &'static str {
    match *rule {
        Rule::Real { unit, .. } | Rule::Span { unit, .. } => unit,
        Rule::Duration { .. } => "s",
        Rule::Speeds { .. } => "m/s, rad/s",
        Rule::Whole { .. } | Rule::Choice(_) => "",
    }
}

/// The table of docs/reliability.md: field, unit, valid range, default, why. `defaults` gives a
/// field's default as text (by path).
pub fn markdown_table(defaults: &dyn Fn(&str) -> String) -> String {
    let mut out = String::from("| field | unit | valid | default | why |\n|---|---|---|---|---|\n");
    for f in FIELDS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            f.path,
            unit_of(&f.rule),
            f.rule,
            defaults(f.path),
            f.why
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::gait::GaitParams;
    use crate::robot::knockdown::KnockdownParams;
    use crate::robot::servo::ServoParams;
    use crate::robot::stand::StandCriteria;

    fn to_value(v: &serde_json::Value) -> Value {
        match v {
            serde_json::Value::Number(n) => Value::Number(n.as_f64().unwrap()),
            serde_json::Value::String(s) => Value::Text(s.clone()),
            serde_json::Value::Bool(b) => Value::Bool(*b),
            serde_json::Value::Null => Value::Null,
            serde_json::Value::Array(items) => Value::List(items.iter().map(to_value).collect()),
            serde_json::Value::Object(_) => Value::Map,
        }
    }

    /// (path, default) of every parameter field, from the structs themselves.
    fn defaults() -> Vec<(String, serde_json::Value)> {
        let mut out = Vec::new();
        let sections = [
            (
                "servo",
                serde_json::to_value(ServoParams::default()).unwrap(),
            ),
            (
                "criteria",
                serde_json::to_value(StandCriteria::default()).unwrap(),
            ),
            (
                "knockdown",
                serde_json::to_value(KnockdownParams::default()).unwrap(),
            ),
            ("gait", serde_json::to_value(GaitParams::builtin()).unwrap()),
        ];
        for (section, value) in sections {
            for (key, v) in value.as_object().unwrap() {
                match (section, v) {
                    ("gait", serde_json::Value::Object(fields)) => {
                        for (f, n) in fields {
                            out.push((format!("gait.{key}.{f}"), n.clone()));
                        }
                    }
                    _ => out.push((format!("{section}.{key}"), v.clone())),
                }
            }
        }
        out
    }

    #[test]
    fn every_parameter_has_a_rule_its_default_meets() {
        let tick = ServoParams::default().control_period_s;
        for (path, default) in defaults() {
            let field = rule(&path).unwrap_or_else(|| panic!("{path} has no rule"));
            assert_eq!(
                field.rule.check(&to_value(&default), tick),
                Ok(()),
                "{path} = {default}"
            );
        }
        // And no rule is for a field that does not exist.
        let paths: Vec<String> = defaults().into_iter().map(|(p, _)| p).collect();
        for f in FIELDS {
            if f.path == "search.hold_s" {
                continue;
            }
            assert!(
                paths
                    .iter()
                    .any(|p| rule(p).is_some_and(|g| g.path == f.path)),
                "{} matches no field",
                f.path
            );
        }
    }

    #[test]
    fn rules_refuse_what_the_probe_found() {
        let tick = 0.01;
        let check = |path: &str, v: Value| rule(path).unwrap().rule.check(&v, tick);
        let n = Value::Number;
        for bad in [f64::NAN, f64::INFINITY, 0.0, -1.0, 1e9] {
            assert!(
                check("gait.front_left.frequency_hz", n(bad)).is_err(),
                "{bad}"
            );
        }
        assert!(check("gait.bend.amplitude_deg", n(1e308)).is_err());
        assert!(check("gait.twist.offset_deg", n(f64::INFINITY)).is_err());
        assert!(check("gait.bend.offset_deg", n(45.0)).is_ok());
        assert!(check("gait.bend.offset_deg", n(46.0)).is_err());
        assert_eq!(
            check("search.hold_s", n(1e-300)).unwrap_err(),
            "is shorter than one control tick (0.01 s, servo.control_period_s)"
        );
        assert!(check("search.hold_s", n(0.01)).is_ok());
        assert!(check("servo.speed_rad_s", n(0.0)).is_err());
        assert!(check("servo.control_period_s", n(1.0)).is_err());
        assert!(
            check("knockdown.max_pushes", n(1.5))
                .unwrap_err()
                .contains("e.g. 2")
        );
        assert!(check("knockdown.reflex", Value::Text("hold_gait".into())).is_ok());
        assert!(check("knockdown.reflex", n(5.0)).is_err());
        let pair = |a, b| Value::List(vec![n(a), n(b)]);
        assert!(check("knockdown.force_n", pair(80.0, 20.0)).is_err());
        assert!(check("knockdown.force_n", pair(1e308, 1e308)).is_err());
        // Speeds are a (linear, angular) pair, not a range: the second may be smaller.
        assert!(check("criteria.still_speed", pair(0.05, 0.01)).is_ok());
        assert!(check("criteria.still_speed", pair(-0.05, 0.01)).is_err());
        assert!(check("criteria.max_tilt_deg", Value::Text("30".into())).is_err());
    }

    /// docs/reliability.md holds this table; `SHOW_TABLE=1 cargo test --lib ranges -- --nocapture`
    /// prints it.
    #[test]
    fn the_table_lists_every_field() {
        let defaults = defaults();
        let gait = |path: &str| -> String {
            let (motor, field) = path["gait.".len()..].split_once('.').unwrap();
            let motors: Vec<&str> = match motor {
                "<legs>" => LEGS.to_vec(),
                "<motor>" => LEGS.iter().copied().chain(["bend", "twist"]).collect(),
                m => vec![m],
            };
            let mut values: Vec<String> = motors
                .iter()
                .filter_map(|m| {
                    defaults
                        .iter()
                        .find(|(p, _)| *p == format!("gait.{m}.{field}"))
                        .map(|(_, v)| v.to_string())
                })
                .collect();
            values.dedup();
            values.join(", ")
        };
        let default = |path: &str| -> String {
            if path.starts_with("gait.") {
                return gait(path);
            }
            defaults
                .iter()
                .find(|(p, _)| p == path)
                .map_or_else(|| "(required)".to_owned(), |(_, v)| v.to_string())
        };
        let table = markdown_table(&default);
        assert_eq!(table.lines().count(), FIELDS.len() + 2);
        if std::env::var_os("SHOW_TABLE").is_some() {
            println!("{table}");
        }
        let docs = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/reliability.md"),
        )
        .unwrap();
        assert!(
            docs.contains(table.trim()),
            "docs/reliability.md's ranges table is not this one; replace it with the output of \
             SHOW_TABLE=1 cargo test --lib ranges -- --nocapture"
        );
    }
}
