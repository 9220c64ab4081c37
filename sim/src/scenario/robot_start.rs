//! The robot's description and start state.

use crawler_robot::ConfigError;
use serde::Deserialize;

/// Which robot, and where and how it starts.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotStart {
    /// Path of the URDF, relative to the scenario file's folder.
    pub urdf: String,
    /// base_link origin in the world at the start, m. The origin is on the plane of the
    /// track bottoms, so `z = 0` stands the robot on flat ground. Default: `[0, 0, 0]`.
    #[serde(default)]
    pub position_m: [f64; 3],
    /// base_link orientation at the start: roll, pitch, yaw (fixed axes, as URDF), deg.
    /// Default: level, facing +x.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    /// Arm joint angles at the start (shoulder, elbow, wrist), deg. Default: `[-60, 120,
    /// -60]`: elbow folded back over the body, sensor flat 180 mm above the upper surface.
    #[serde(default = "default_arm_deg")]
    pub arm_deg: [f64; 3],
}

fn default_arm_deg() -> [f64; 3] {
    [-60.0, 120.0, -60.0]
}

impl RobotStart {
    /// `Ok`, or the error naming the dotted field (`robot.rpy_deg`).
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_finite("robot.position_m", &self.position_m)?;
        ConfigError::check_finite("robot.rpy_deg", &self.rpy_deg)?;
        ConfigError::check_finite("robot.arm_deg", &self.arm_deg)
    }
}
