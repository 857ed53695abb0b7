//! A motor primitive: one target level per motor, or Don't-Care to keep the motor where the last
//! primitive that set it left it (paper, Section 2).
//!
//! Written compactly as six symbols in motor order (front-left, front-right, hind-left,
//! hind-right, bend, twist): `-` minimum, `0` mid, `+` maximum, `x` Don't-Care. `"+-00x0"` is
//! FL +, FR −, HL 0, HR 0, bend kept, twist 0.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::robot::{MOTORS, Motor, MotorTargets};

/// One motor's entry in a primitive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Level {
    /// The minimum of the motor's range (`-`).
    Minus,
    /// The middle of the range, the home posture (`0`).
    Mid,
    /// The maximum of the range (`+`).
    Plus,
    /// Keep the target the motor already has (`x`).
    DontCare,
}

impl Level {
    pub const ALL: [Level; 4] = [Level::Minus, Level::Mid, Level::Plus, Level::DontCare];

    pub fn symbol(self) -> char {
        match self {
            Level::Minus => '-',
            Level::Mid => '0',
            Level::Plus => '+',
            Level::DontCare => 'x',
        }
    }

    pub fn from_symbol(symbol: char) -> Option<Level> {
        Level::ALL.into_iter().find(|l| l.symbol() == symbol)
    }

    /// The level as `RobotModel::position` takes it (−1, 0, +1); `None` for Don't-Care, which
    /// names no position.
    pub fn sign(self) -> Option<i8> {
        match self {
            Level::Minus => Some(-1),
            Level::Mid => Some(0),
            Level::Plus => Some(1),
            Level::DontCare => None,
        }
    }
}

/// Why a compact primitive string was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PrimitiveError {
    #[error(
        "motor primitive '{input}' has {found} symbols; it needs exactly 6, one per motor in the \
         order front-left, front-right, hind-left, hind-right, bend, twist"
    )]
    WrongLength { input: String, found: usize },
    #[error(
        "motor primitive '{input}': symbol '{symbol}' at position {position} ({motor}) is not \
         valid; use '-' (minimum), '0' (mid), '+' (maximum) or 'x' (don't care)"
    )]
    InvalidSymbol {
        input: String,
        /// 1-based, as people count.
        position: usize,
        motor: Motor,
        symbol: char,
    },
}

/// A target posture for the six motors, indexed by `Motor as usize`.
///
/// Serialised as its compact string, so YAML files read like the paper's tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Primitive([Level; 6]);

impl Primitive {
    pub const fn new(levels: [Level; 6]) -> Primitive {
        Primitive(levels)
    }

    pub fn levels(&self) -> [Level; 6] {
        self.0
    }

    pub fn level(&self, motor: Motor) -> Level {
        self.0[motor.index()]
    }

    /// The four leg motors in motor order (FL, FR, HL, HR).
    pub fn legs(&self) -> [Level; 4] {
        [self.0[0], self.0[1], self.0[2], self.0[3]]
    }

    /// How many motors this primitive leaves as they are.
    pub fn dont_cares(&self) -> usize {
        self.0.iter().filter(|&&l| l == Level::DontCare).count()
    }

    /// The levels after this primitive: its own where it sets one, `current` where it does not
    /// care. A Don't-Care in `current` (never set yet) stays one.
    pub fn apply_levels(&self, current: [Level; 6]) -> [Level; 6] {
        std::array::from_fn(|i| match self.0[i] {
            Level::DontCare => current[i],
            set => set,
        })
    }

    /// The motor targets after this primitive. `position` maps a motor and a level −1/0/+1 to an
    /// angle, e.g. `|m, l| model.position(m, l)`; Don't-Care motors keep `current`.
    pub fn apply_angles(
        &self,
        current: MotorTargets,
        position: impl Fn(Motor, i8) -> f64,
    ) -> MotorTargets {
        MOTORS.map(|m| match self.level(m).sign() {
            Some(sign) => position(m, sign),
            None => current[m.index()],
        })
    }
}

impl FromStr for Primitive {
    type Err = PrimitiveError;

    fn from_str(input: &str) -> Result<Primitive, PrimitiveError> {
        let symbols: Vec<char> = input.chars().collect();
        if symbols.len() != MOTORS.len() {
            return Err(PrimitiveError::WrongLength {
                input: input.to_owned(),
                found: symbols.len(),
            });
        }
        let mut levels = [Level::DontCare; 6];
        for (i, (&symbol, motor)) in symbols.iter().zip(MOTORS).enumerate() {
            levels[i] =
                Level::from_symbol(symbol).ok_or_else(|| PrimitiveError::InvalidSymbol {
                    input: input.to_owned(),
                    position: i + 1,
                    motor,
                    symbol,
                })?;
        }
        Ok(Primitive(levels))
    }
}

impl TryFrom<String> for Primitive {
    type Error = PrimitiveError;

    fn try_from(s: String) -> Result<Primitive, PrimitiveError> {
        s.parse()
    }
}

impl From<Primitive> for String {
    fn from(p: Primitive) -> String {
        p.to_string()
    }
}

impl fmt::Display for Primitive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.iter().try_for_each(|l| write!(f, "{}", l.symbol()))
    }
}

/// A primitive with the name a vocabulary gives it (the action a sequence refers to).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPrimitive {
    pub name: String,
    pub motors: Primitive,
}

#[cfg(test)]
mod tests {
    use super::*;
    use Level::*;

    #[test]
    fn parses_and_prints_compact_strings() {
        let cases: [(&str, [Level; 6]); 3] = [
            ("+-00x0", [Plus, Minus, Mid, Mid, DontCare, Mid]),
            ("000000", [Mid; 6]),
            (
                "xxxx-+",
                [DontCare, DontCare, DontCare, DontCare, Minus, Plus],
            ),
        ];
        for (text, levels) in cases {
            let p: Primitive = text.parse().unwrap();
            assert_eq!(p.levels(), levels, "{text}");
            assert_eq!(p.to_string(), text);
        }
    }

    #[test]
    fn level_reads_by_motor() {
        let p: Primitive = "+-0x-+".parse().unwrap();
        let expected = [Plus, Minus, Mid, DontCare, Minus, Plus];
        for m in MOTORS {
            assert_eq!(p.level(m), expected[m.index()], "{m}");
        }
        assert_eq!(p.legs(), [Plus, Minus, Mid, DontCare]);
        assert_eq!(p.dont_cares(), 1);
    }

    #[test]
    fn rejects_invalid_input_and_says_where() {
        let cases: [(&str, PrimitiveError); 4] = [
            (
                "00000",
                PrimitiveError::WrongLength {
                    input: "00000".into(),
                    found: 5,
                },
            ),
            (
                "0000000",
                PrimitiveError::WrongLength {
                    input: "0000000".into(),
                    found: 7,
                },
            ),
            (
                "00a000",
                PrimitiveError::InvalidSymbol {
                    input: "00a000".into(),
                    position: 3,
                    motor: Motor::HindLeft,
                    symbol: 'a',
                },
            ),
            (
                "00000X",
                PrimitiveError::InvalidSymbol {
                    input: "00000X".into(),
                    position: 6,
                    motor: Motor::Twist,
                    symbol: 'X',
                },
            ),
        ];
        for (text, expected) in cases {
            assert_eq!(text.parse::<Primitive>(), Err(expected), "{text}");
        }
        // Length counts characters, not bytes: six symbols with a multi-byte one is a symbol error.
        assert!(matches!(
            "00000−".parse::<Primitive>(),
            Err(PrimitiveError::InvalidSymbol { position: 6, .. })
        ));
        let msg = "00a000".parse::<Primitive>().unwrap_err().to_string();
        assert!(
            msg.contains("position 3")
                && msg.contains("hl_hip")
                && msg.contains("'x' (don't care)"),
            "{msg}"
        );
    }

    #[test]
    fn dont_care_keeps_the_last_level_set() {
        let first: Primitive = "++--00".parse().unwrap();
        let second: Primitive = "x0x0x+".parse().unwrap();
        let after_first = first.apply_levels([DontCare; 6]);
        assert_eq!(after_first, first.levels());
        assert_eq!(
            second.apply_levels(after_first),
            [Plus, Mid, Minus, Mid, Mid, Plus]
        );
        // Never set: Don't-Care stays unknown.
        assert_eq!(second.apply_levels([DontCare; 6])[0], DontCare);
    }

    #[test]
    fn apply_angles_sets_positions_and_keeps_dont_cares() {
        // A stand-in for RobotModel::position: motor index * 10 + level.
        let position = |m: Motor, level: i8| m.index() as f64 * 10.0 + f64::from(level);
        let current = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5];
        let p: Primitive = "+x-0x+".parse().unwrap();
        assert_eq!(
            p.apply_angles(current, position),
            [1.0, 1.5, 19.0, 30.0, 4.5, 51.0]
        );
    }

    #[test]
    fn yaml_round_trip_and_errors() {
        let named: NamedPrimitive =
            serde_saphyr::from_str("name: roll\nmotors: \"+-+-x-\"\n").unwrap();
        assert_eq!(named.name, "roll");
        assert_eq!(named.motors.to_string(), "+-+-x-");
        let err = serde_saphyr::from_str::<NamedPrimitive>("name: roll\nmotors: \"+-+-y-\"\n")
            .unwrap_err();
        assert!(err.to_string().contains("position 5"), "{err}");
        assert!(
            serde_saphyr::from_str::<NamedPrimitive>("name: a\nmotors: \"000000\"\nspeed: 1\n")
                .is_err()
        );
    }
}
