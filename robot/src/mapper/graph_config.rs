//! The settings of `icp_pose_graph`'s sliding window.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// How many scans the window holds, how many ties each new scan gets, and when a tie is
/// taken to be contradicted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PoseGraphConfig {
    /// Scans in the window; the oldest is held fixed, the others are revised by every new
    /// scan. Default 8 (3.2 m of the corridor at 40 cm a scan). At least 2.
    pub window_scans: usize,
    /// Each new scan is registered against this many of the latest earlier scans in the
    /// mapper's model window. Default 4. At least 1.
    pub registrations_per_scan: usize,
    /// After a solve, a registration whose residual under its own information (squared
    /// Mahalanobis distance) exceeds this is dropped as a wrong match, the worst first,
    /// and the window solved again. Default 16.27, the 99.9 % quantile of chi-squared with
    /// 3 degrees of freedom (planar); 22.46 is that of 6.
    pub max_tie_chi2: f64,
    /// How far the direction the sensor sees the robot travel may lie from the odometry's
    /// once the window's headings are in the odometry's travel (the sensor's mount yaw, a
    /// sideways slip of the tracks), deg: the standard
    /// deviation of the zero-mean prior on the angle the window estimates between them.
    /// Default 1, twice a 0.5 deg mounting tolerance.
    pub travel_angle_deg: f64,
}

impl Default for PoseGraphConfig {
    fn default() -> Self {
        Self {
            window_scans: 8,
            registrations_per_scan: 4,
            max_tie_chi2: 16.27,
            travel_angle_deg: 1.0,
        }
    }
}

impl PoseGraphConfig {
    /// An error naming the first field out of its range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_all_positive(&[
            ("max_tie_chi2", self.max_tie_chi2),
            ("travel_angle_deg", self.travel_angle_deg),
        ])?;
        if self.window_scans < 2 {
            return Err(ConfigError::new(
                "window_scans",
                self.window_scans as f64,
                "at least 2",
            ));
        }
        if self.registrations_per_scan == 0 {
            return Err(ConfigError::new(
                "registrations_per_scan",
                0.0,
                "at least 1",
            ));
        }
        Ok(())
    }
}
