//! The mapper's settings: the registration and the bounds past which a registration is
//! taken to have diverged.

use serde::{Deserialize, Serialize};

use super::{OdometryNoise, PoseGraphConfig};
use crate::ConfigError;
use crate::mapping::{IcpConfig, IcpError, InterpolatedModel, MapScoreConfig};

/// How scans are registered and when a registration is rejected. Every field has a
/// default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapperConfig {
    /// The ICP. Default [`IcpConfig::default`]: planar (x, y, yaw), point-to-plane. The
    /// paper's conventional point-to-point ICP is `metric = { kind = "point_to_point" }`;
    /// along the corridor's walls it stalls short of the answer (see the README).
    pub icp: IcpConfig,
    /// Planar ICP only: move the scan and its model onto the plane z = 0 before pairing
    /// them, so they pair by their outline whatever their heights. Default true; false
    /// pairs in 3-d, where a model from another height is "distant in a common surface".
    pub level_scans: bool,
    /// How `icp_interpolated` builds its model from the two bracketing scans: `arm_pose`
    /// (default: eq. 2-8 on the sensor's pose on the robot, the chosen scan lifted to the
    /// current height), `world_pose` (on the sensor's pose in the world: also a share of
    /// the travel between them) or `vertical_points` (each point with the other scan's
    /// point above or below it, interpolated; the paper's future work).
    pub interpolation: InterpolatedModel,
    /// A registration whose RMS residual exceeds this is rejected, m. Default 0.05.
    pub max_rms_m: f64,
    /// A registration that moves the odometry pose by more than this is rejected, m.
    /// Default 0.25: several times the odometry drift over one 40 cm scan interval.
    pub max_jump_m: f64,
    /// ... or turns it by more than this, deg. Default 10.
    pub max_jump_deg: f64,
    /// A registration in which fewer than this fraction of the scan's points found a
    /// correspondence is rejected: the scan and its model see too little in common (other
    /// heights, other obstacles) for a trustworthy fit. Default 0.5.
    pub min_inlier_ratio: f64,
    /// How far the odometry and tilt may err between scans: the prior each registration is
    /// combined with, by information, so that what the scene cannot fix (a corridor's
    /// length) stays with the odometry. Default [`OdometryNoise::default`].
    pub odometry_noise: OdometryNoise,
    /// Only earlier scans whose base stood within this distance of the new scan's prior
    /// can be its model, m. Default 2.0: a scan from further back shares little of the
    /// scene within the URG-04LX's 4 m guaranteed range, and less where walls are seen at
    /// grazing incidence (measured on the corridor: 4-36 % of the points matched a model
    /// 3-5 m back).
    pub model_window_m: f64,
    /// `icp_local_map`: how many of the latest scans in the window make its model.
    /// Default 4. At least 1.
    pub local_map_scans: usize,
    /// A registration whose correction lies further than this under the prior (squared
    /// Mahalanobis distance) is rejected as a wrong match. Default 16.27, the 99.9 %
    /// quantile of chi-squared with 3 degrees of freedom (planar); 22.46 is that of 6.
    pub max_prior_chi2: f64,
    /// How each map's sharpness is scored without the truth (how far apart the scans put
    /// the same surface, the walls' thickness, the mean map entropy). Default
    /// [`MapScoreConfig::default`].
    pub map_score: MapScoreConfig,
    /// `icp_pose_graph`: its window and when a registration is dropped. Default
    /// [`PoseGraphConfig::default`].
    pub pose_graph: PoseGraphConfig,
}

impl Default for MapperConfig {
    fn default() -> Self {
        Self {
            icp: IcpConfig::default(),
            level_scans: true,
            interpolation: InterpolatedModel::ArmPose,
            max_rms_m: 0.05,
            max_jump_m: 0.25,
            max_jump_deg: 10.0,
            min_inlier_ratio: 0.5,
            odometry_noise: OdometryNoise::default(),
            model_window_m: 2.0,
            local_map_scans: 4,
            max_prior_chi2: 16.27,
            map_score: MapScoreConfig::default(),
            pose_graph: PoseGraphConfig::default(),
        }
    }
}

impl MapperConfig {
    /// Checks the bounds and the ICP settings; the error names the field within the
    /// mapper's table (`max_rms_m`, `icp.max_iterations`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_all_positive(&[
            ("max_rms_m", self.max_rms_m),
            ("max_jump_m", self.max_jump_m),
            ("max_jump_deg", self.max_jump_deg),
            ("min_inlier_ratio", self.min_inlier_ratio),
            ("max_prior_chi2", self.max_prior_chi2),
            ("model_window_m", self.model_window_m),
        ])?;
        if self.local_map_scans == 0 {
            return Err(ConfigError::new("local_map_scans", 0.0, "at least 1"));
        }
        self.pose_graph
            .validate()
            .map_err(|err| err.in_table("pose_graph"))?;
        self.map_score
            .validate()
            .map_err(|err| err.in_table("map_score"))?;
        self.odometry_noise
            .validate()
            .map_err(|err| err.in_table("odometry_noise"))?;
        self.icp.validate().map_err(|err| {
            match err {
                IcpError::InvalidConfig {
                    field,
                    value,
                    expected,
                } => ConfigError::new(field, value, expected),
                other => ConfigError::without_value("", format!("usable ICP settings ({other})")),
            }
            .in_table("icp")
        })
    }
}
