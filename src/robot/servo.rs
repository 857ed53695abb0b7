//! The hobby-servo model: each control tick the position setpoint moves towards the commanded
//! target at most at the servo's speed; MuJoCo's position actuator (kp, kv, torque limit) then
//! tracks the setpoint. Postures are therefore reached over time, never instantly.

use super::MotorTargets;

/// Servo timing, shared by all six motors.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoParams {
    /// Maximum setpoint speed, rad/s (a hobby servo's "0.15 s per 60°" is 6.98 rad/s).
    pub speed_rad_s: f64,
    /// Control period, s (100 Hz).
    pub control_period_s: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        ServoParams {
            speed_rad_s: 60f64.to_radians() / 0.15,
            control_period_s: 0.01,
        }
    }
}

/// Commanded targets and the slew-limited setpoints that follow them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servos {
    pub target: MotorTargets,
    pub setpoint: MotorTargets,
}

impl Servos {
    pub fn at(angles: MotorTargets) -> Servos {
        Servos {
            target: angles,
            setpoint: angles,
        }
    }

    /// Advances the setpoints by one control period.
    pub fn tick(&mut self, params: &ServoParams) {
        let max_move = params.speed_rad_s * params.control_period_s;
        for (setpoint, target) in self.setpoint.iter_mut().zip(self.target) {
            *setpoint += (target - *setpoint).clamp(-max_move, max_move);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn setpoint_is_slew_limited_and_arrives_exactly() {
        let params = ServoParams::default();
        let mut s = Servos::at([0.0; 6]);
        s.target = [1.0, -1.0, 0.0, 0.05, 2.0, -0.3];
        s.tick(&params);
        let step = params.speed_rad_s * params.control_period_s;
        assert_eq!(
            s.setpoint,
            [step, -step, 0.0, 0.05, step, (-0.3f64).max(-step)]
        );
        for _ in 0..100 {
            s.tick(&params);
        }
        assert_eq!(s.setpoint, s.target);
    }
}
