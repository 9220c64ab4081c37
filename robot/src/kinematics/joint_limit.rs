//! The limits of one arm joint, as the robot description states them.

/// Range, torque and speed limits of one revolute arm joint, from its URDF `<limit>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// The joint's name, one of [`ArmJoints::NAMES`](super::ArmJoints::NAMES).
    pub name: &'static str,
    /// Lowest allowed angle, rad.
    pub lower_rad: f64,
    /// Highest allowed angle, rad.
    pub upper_rad: f64,
    /// Largest torque the actuator may apply, N m.
    pub effort_nm: f64,
    /// Largest speed the actuator may reach, rad/s.
    pub velocity_radps: f64,
}

impl JointLimit {
    /// `true` when `angle_rad` lies within `lower_rad..=upper_rad`.
    pub fn contains(&self, angle_rad: f64) -> bool {
        (self.lower_rad..=self.upper_rad).contains(&angle_rad)
    }

    /// How far `angle_rad` lies outside the range, rad; zero inside it.
    pub fn violation_rad(&self, angle_rad: f64) -> f64 {
        (self.lower_rad - angle_rad)
            .max(angle_rad - self.upper_rad)
            .max(0.0)
    }
}
