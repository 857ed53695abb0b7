//! The six servos and their three primitive positions (−, 0, +) taken from each motor's range.

use std::fmt;

/// The six motors, in the order used everywhere (postures, targets, logs). By name
/// (`front_left`, …, `twist`) in experiment files (a learner's state features).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Motor {
    FrontLeft,
    FrontRight,
    HindLeft,
    HindRight,
    Bend,
    Twist,
}

pub const MOTORS: [Motor; 6] = [
    Motor::FrontLeft,
    Motor::FrontRight,
    Motor::HindLeft,
    Motor::HindRight,
    Motor::Bend,
    Motor::Twist,
];

/// Target angles (radians) for the six motors, indexed by `Motor as usize`.
pub type MotorTargets = [f64; 6];

impl Motor {
    /// Joint and actuator name in the MJCF.
    pub fn joint_name(self) -> &'static str {
        match self {
            Motor::FrontLeft => "fl_shoulder",
            Motor::FrontRight => "fr_shoulder",
            Motor::HindLeft => "hl_hip",
            Motor::HindRight => "hr_hip",
            Motor::Bend => "bend",
            Motor::Twist => "twist",
        }
    }

    pub fn is_leg(self) -> bool {
        (self as usize) < 4
    }

    pub fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Motor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.joint_name())
    }
}
