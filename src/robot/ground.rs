//! Ground configurations: a plane through the origin, tilted by a slope angle in one of four
//! directions relative to the robot's heading (+x). One parametric generator, not nine files.

use std::fmt;
use std::str::FromStr;

use nalgebra::{Unit, UnitQuaternion, Vector3};

/// Which side of the robot is downhill.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum SlopeDirection {
    /// The robot faces uphill.
    Up,
    /// The robot faces downhill.
    Down,
    /// The robot's left side is downhill.
    Left,
    /// The robot's right side is downhill.
    Right,
}

impl SlopeDirection {
    pub const ALL: [SlopeDirection; 4] = [Self::Up, Self::Down, Self::Left, Self::Right];

    fn name(self) -> &'static str {
        match self {
            Self::Up => "up",
            Self::Down => "down",
            Self::Left => "left",
            Self::Right => "right",
        }
    }

    /// Horizontal unit vector pointing uphill, in world coordinates (robot heading +x, left +y).
    fn uphill(self) -> Vector3<f64> {
        match self {
            Self::Up => Vector3::x(),
            Self::Down => -Vector3::x(),
            Self::Left => -Vector3::y(),
            Self::Right => Vector3::y(),
        }
    }
}

/// A ground configuration. `slope_deg == 0` is flat whatever the direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    pub slope_deg: f64,
    pub direction: SlopeDirection,
}

impl Ground {
    pub const FLAT: Ground = Ground {
        slope_deg: 0.0,
        direction: SlopeDirection::Up,
    };

    /// The paper's nine configurations: flat, 22.5° and 30° in four directions.
    pub fn paper_set() -> Vec<Ground> {
        let mut all = vec![Ground::FLAT];
        for slope_deg in [22.5, 30.0] {
            all.extend(SlopeDirection::ALL.map(|direction| Ground {
                slope_deg,
                direction,
            }));
        }
        all
    }

    pub fn is_flat(&self) -> bool {
        self.slope_deg == 0.0
    }

    /// Rotation taking the world z axis to the ground normal.
    pub fn tilt(&self) -> UnitQuaternion<f64> {
        if self.is_flat() {
            return UnitQuaternion::identity();
        }
        // Rotating about uphill × z leans the normal away from the uphill direction.
        let axis = Unit::new_normalize(self.direction.uphill().cross(&Vector3::z()));
        UnitQuaternion::from_axis_angle(&axis, self.slope_deg.to_radians())
    }

    /// Unit normal of the ground plane, pointing up out of it.
    pub fn normal(&self) -> Vector3<f64> {
        self.tilt() * Vector3::z()
    }

    /// The MJCF of the ground plane, supplied to the robot file as `ground.xml`.
    pub fn mjcf(&self) -> String {
        let q = self.tilt();
        format!(
            "<mujoco>\n  <geom name=\"ground\" type=\"plane\" size=\"0 0 0.05\" quat=\"{} {} {} {}\" \
             contype=\"1\" conaffinity=\"1\" friction=\"1.0 0.005 0.0001\" rgba=\"0.55 0.6 0.55 1\"/>\n</mujoco>\n",
            q.w, q.i, q.j, q.k
        )
    }

    /// Canonical name: `flat`, or direction and angle, e.g. `up22` (22.5°), `left30`, `down15`.
    /// The canonical name: `flat`, or the direction and the angle in degrees, `22` meaning
    /// 22.5° (the paper's slopes) and so a 22° slope written `22.0`; other whole degrees without
    /// a decimal point, others with their shortest decimals (`up12.5`). Distinct grounds have
    /// distinct names, and every name parses back to its ground ([`Ground::from_str`] accepts
    /// canonical names only).
    pub fn name(&self) -> String {
        if self.is_flat() {
            return "flat".into();
        }
        format!("{}{}", self.direction.name(), angle_name(self.slope_deg))
    }
}

/// The angle part of a canonical ground name.
fn angle_name(deg: f64) -> String {
    if deg == 22.5 {
        "22".to_owned()
    } else if deg == 22.0 {
        "22.0".to_owned()
    } else if deg.fract() == 0.0 {
        format!("{deg:.0}")
    } else {
        format!("{deg}")
    }
}

pub const GROUND_HELP: &str = "valid grounds: flat, up22, down22, left22, right22, up30, down30, left30, right30 \
     (22 means 22.5°); any <up|down|left|right><degrees> with degrees above 0 and below 60, at \
     most three decimals, written without a sign, exponent, leading or trailing zeros (e.g. \
     up15 or left12.5; a 22° slope is up22.0)";

/// Decimals a ground's angle may have.
const ANGLE_DECIMALS: usize = 3;

impl FromStr for Ground {
    type Err = String;
    /// Canonical names only ([`Ground::name`]), so that a cell's key and record name exactly
    /// the ground simulated: `up22.5` (which would be stored as `up22`), `up022`, `up+5` or
    /// `up1e-320` are refused with the canonical form where there is one.
    fn from_str(s: &str) -> Result<Ground, String> {
        if s == "flat" {
            return Ok(Ground::FLAT);
        }
        let err = || format!("unknown ground '{s}'; {GROUND_HELP}");
        let direction = SlopeDirection::ALL
            .into_iter()
            .find(|d| s.starts_with(d.name()))
            .ok_or_else(err)?;
        let angle = &s[direction.name().len()..];
        let plain = {
            let (whole, decimals) = angle.split_once('.').unwrap_or((angle, ""));
            !whole.is_empty()
                && whole.bytes().all(|b| b.is_ascii_digit())
                && decimals.bytes().all(|b| b.is_ascii_digit())
                && decimals.len() <= ANGLE_DECIMALS
        };
        if !plain {
            return Err(err());
        }
        let slope_deg = match angle {
            "22" => 22.5,
            other => other.parse::<f64>().map_err(|_| err())?,
        };
        if !(slope_deg.is_finite() && slope_deg > 0.0 && slope_deg < 60.0) {
            return Err(err());
        }
        let ground = Ground {
            slope_deg,
            direction,
        };
        let canonical = ground.name();
        if canonical != s {
            return Err(format!(
                "ground '{s}' is written '{canonical}' (one name per ground, so that the cell's \
                 key names exactly the slope simulated{}); {GROUND_HELP}",
                if slope_deg == 22.5 {
                    ": 22 means 22.5°"
                } else {
                    ""
                }
            ));
        }
        Ok(ground)
    }
}

impl fmt::Display for Ground {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl serde::Serialize for Ground {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Ground {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Ground, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let names: Vec<String> = Ground::paper_set().iter().map(Ground::name).collect();
        assert_eq!(
            names,
            [
                "flat", "up22", "down22", "left22", "right22", "up30", "down30", "left30",
                "right30"
            ]
        );
        for n in &names {
            assert_eq!(&n.parse::<Ground>().unwrap().name(), n);
        }
        assert!(
            "sideways"
                .parse::<Ground>()
                .unwrap_err()
                .contains("valid grounds")
        );
        assert!("up90".parse::<Ground>().is_err());
    }

    #[test]
    fn only_canonical_names_parse_and_distinct_grounds_have_distinct_names() {
        for (name, deg) in [
            ("up22", 22.5),
            ("up22.0", 22.0),
            ("left12.5", 12.5),
            ("down15", 15.0),
            ("right0.125", 0.125),
            ("up59.999", 59.999),
        ] {
            let g: Ground = name.parse().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(g.slope_deg, deg, "{name}");
            assert_eq!(g.name(), name);
        }
        for (name, canonical) in [
            ("up22.5", Some("up22")),
            ("up022", Some("up22.0")),
            ("up15.0", Some("up15")),
            ("left12.50", Some("left12.5")),
            ("up+5", None),
            ("up1e-320", None),
            ("up0", None),
            ("up0.0001", None),
            ("up60", None),
            ("up", None),
            ("up.5", None),
            ("up5.", Some("up5")),
            ("upinf", None),
            ("up NaN", None),
        ] {
            let e = name.parse::<Ground>().unwrap_err();
            match canonical {
                Some(c) => assert!(e.contains(&format!("is written '{c}'")), "{name}: {e}"),
                None => assert!(e.contains("unknown ground"), "{name}: {e}"),
            }
        }
        assert_ne!(
            Ground {
                slope_deg: 22.0,
                direction: SlopeDirection::Up
            }
            .name(),
            Ground {
                slope_deg: 22.5,
                direction: SlopeDirection::Up
            }
            .name()
        );
    }

    #[test]
    fn normals_lean_away_from_uphill() {
        let up: Ground = "up30".parse().unwrap();
        let n = up.normal();
        // Facing uphill, the normal leans back (towards -x) by 30°.
        assert!((n.z - 30f64.to_radians().cos()).abs() < 1e-12);
        assert!((n.x + 30f64.to_radians().sin()).abs() < 1e-12);
        let left: Ground = "left22".parse().unwrap();
        // Left side downhill: the normal leans left (+y).
        assert!(left.normal().y > 0.3);
    }
}
