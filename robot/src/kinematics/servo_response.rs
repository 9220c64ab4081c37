//! How an RC servo approaches its command: at its error over a time constant, and at no
//! more than its rated speed. The twin moves its servos' setpoints by it, and a host
//! without angle feedback predicts its arm by it.

use serde::{Deserialize, Serialize};

use super::{ArmJoints, JointLimit};

/// The servos' approach to a command: the error closes as `de/dt = -clamp(e / tau, ±v)`,
/// `v` the joint's rated speed (URDF `velocity`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ServoResponse {
    /// The time constant `tau`, s; 0: the servo runs at its rated speed until it arrives.
    pub time_constant_s: f64,
}

impl ServoResponse {
    /// About an analog RC servo's: it corrects its error in proportion to it once per 20 ms
    /// control frame, so over about one frame (an estimate from the frame, not a
    /// measurement of a servo).
    pub const RC_ANALOG_S: f64 = 0.02;

    /// The response with time constant `time_constant_s`, s.
    pub fn new(time_constant_s: f64) -> Self {
        Self { time_constant_s }
    }

    /// The error left after `dt_s` from `error_rad` with rated speed `velocity_radps`:
    /// the exact solution, so a path does not depend on how it is stepped.
    pub fn error_after(&self, error_rad: f64, dt_s: f64, velocity_radps: f64) -> f64 {
        let dt_s = dt_s.max(0.0);
        let speed = velocity_radps.max(0.0);
        let magnitude = error_rad.abs();
        if speed == 0.0 {
            return error_rad;
        }
        let tau = self.time_constant_s.max(0.0);
        // Beyond `speed * tau` of error the servo runs at its rated speed.
        let proportional_rad = speed * tau;
        let run_s = (magnitude - proportional_rad).max(0.0) / speed;
        let left = if dt_s <= run_s {
            magnitude - speed * dt_s
        } else if tau > 0.0 {
            magnitude.min(proportional_rad) * (-(dt_s - run_s) / tau).exp()
        } else {
            0.0
        };
        left.copysign(error_rad)
    }

    /// The angles `duration_s` after `from`, the servos following `command`.
    pub fn advance(
        &self,
        from: ArmJoints,
        command: ArmJoints,
        duration_s: f64,
        limits: &[JointLimit; 3],
    ) -> ArmJoints {
        let from = from.to_array();
        let command = command.to_array();
        ArmJoints::from_array([0, 1, 2].map(|i| {
            command[i]
                - self.error_after(command[i] - from[i], duration_s, limits[i].velocity_radps)
        }))
    }
}

/// The twin's default: at the rated speed until the command is reached.
impl Default for ServoResponse {
    fn default() -> Self {
        Self::new(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form against a fine explicit integration of the same law.
    fn integrated(response: ServoResponse, error_rad: f64, dt_s: f64, speed: f64) -> f64 {
        let steps = 200_000;
        let h = dt_s / f64::from(steps);
        let mut e = error_rad;
        for _ in 0..steps {
            let rate = if response.time_constant_s > 0.0 {
                (e / response.time_constant_s).clamp(-speed, speed)
            } else {
                speed.copysign(e).min(e.abs() / h).copysign(e)
            };
            e -= rate * h;
        }
        e
    }

    #[test]
    fn the_closed_form_follows_the_law_at_and_below_the_rated_speed() {
        let speed = 5.2;
        for tau in [0.0, 0.01, 0.02, 0.1] {
            let response = ServoResponse::new(tau);
            for error in [-1.0, -0.05, 0.0, 0.02, 0.3, 2.0] {
                for dt in [0.001, 0.01, 0.05, 0.3] {
                    let closed = response.error_after(error, dt, speed);
                    let fine = integrated(response, error, dt, speed);
                    assert!(
                        (closed - fine).abs() < 1e-4,
                        "tau {tau} error {error} dt {dt}: {closed} against {fine}"
                    );
                }
            }
        }
    }

    #[test]
    fn stepping_in_pieces_gives_the_path_of_one_step() {
        let response = ServoResponse::new(ServoResponse::RC_ANALOG_S);
        let (error, speed) = (0.8, 5.2);
        let whole = response.error_after(error, 0.2, speed);
        let mut pieces = error;
        for _ in 0..25 {
            pieces = response.error_after(pieces, 0.008, speed);
        }
        assert!((whole - pieces).abs() < 1e-12, "{whole} against {pieces}");
        // A servo with no rated speed does not move.
        assert_eq!(response.error_after(0.3, 1.0, 0.0), 0.3);
    }
}
