//! Joint angles of the sensor arm.

use super::JointLimit;

/// The three arm joint angles, radians; zero is the arm straight up with the sensor flat,
/// positive leans forward / pitches the sensor nose-down.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmJoints {
    /// Shoulder (body to first link), rad.
    pub shoulder_rad: f64,
    /// Elbow (first to second link), rad.
    pub elbow_rad: f64,
    /// Wrist (second link to the sensor), rad.
    pub wrist_rad: f64,
}

impl ArmJoints {
    /// Joint names in the robot description, in chain order.
    pub const NAMES: [&'static str; 3] = ["shoulder_pitch", "elbow_pitch", "wrist_pitch"];

    /// From angles in chain order, rad.
    pub const fn from_array([shoulder_rad, elbow_rad, wrist_rad]: [f64; 3]) -> Self {
        Self {
            shoulder_rad,
            elbow_rad,
            wrist_rad,
        }
    }

    /// From angles in chain order, degrees.
    pub fn from_degrees(degrees: [f64; 3]) -> Self {
        Self::from_array(degrees.map(f64::to_radians))
    }

    /// Angles in chain order, rad.
    pub const fn to_array(self) -> [f64; 3] {
        [self.shoulder_rad, self.elbow_rad, self.wrist_rad]
    }

    /// Angles in chain order, degrees.
    pub fn to_degrees(self) -> [f64; 3] {
        self.to_array().map(f64::to_degrees)
    }

    /// How long the move from here to `to` takes, s: its slowest joint at its rated speed
    /// (`limits`, in chain order), the servos turning together.
    pub fn move_time_s(self, to: Self, limits: &[JointLimit; 3]) -> f64 {
        self.to_array()
            .iter()
            .zip(to.to_array())
            .zip(limits)
            .map(|((from, to), limit)| (to - from).abs() / limit.velocity_radps.max(1e-6))
            .fold(0.0, f64::max)
    }

    /// The largest absolute difference to `other`, rad.
    pub fn max_abs_diff(self, other: Self) -> f64 {
        self.to_array()
            .iter()
            .zip(other.to_array())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}
