//! The paper's 3D mapping (sec. VI): level scans taken at changing sensor heights while the
//! robot drives, registered by ICP against a model interpolated to the current height.
//!
//! The pipeline for one scan at height h_i: choose the earlier scans that bracket h_i
//! ([`choose_bracket`]), build the model at h_i from them ([`ModelScan::interpolate`]: the
//! sensor pose on the robot interpolated, the nearer scan lifted to h_i;
//! eq. 2-8), and register the scan onto it ([`register_icp`]: ICP, point-to-plane by
//! default or the classic point-to-point, usually [`Dof::Planar`]). When no pair of earlier
//! scans brackets h_i, the model is the nearest-height earlier scan
//! ([`PlacedScan::points_in_world_m`]). Everything is a pure function over value types, in
//! metres and radians, with frames in the names, returning its diagnostics
//! ([`IcpResult`]).

mod bracket;
mod correspondences;
mod distance_schedule;
mod dof;
mod error;
mod icp;
mod icp_config;
mod icp_context;
mod icp_error;
mod icp_result;
mod interpolation;
mod interpolation_error;
mod map_score;
mod metric;
mod model_scan;
mod nearest;
mod normals;
mod outlier_rejection;
pub(crate) mod pose_block;
mod range_noise;
mod robust_kernel;
mod scatter;
mod spread;
mod step;

pub use bracket::{Bracket, BracketError, choose_bracket, nearest_height};
pub use distance_schedule::DistanceSchedule;
pub use dof::Dof;
pub use error::MappingError;
pub use icp::{register_icp, register_icp_in};
pub use icp_config::IcpConfig;
pub use icp_context::IcpContext;
pub use icp_error::{IcpError, MAX_COORDINATE_M, PointSet};
pub use icp_result::IcpResult;
pub use interpolation::{interpolate_pose, interpolation_ratio};
pub use interpolation_error::{HeightRole, InterpolationError, ScanPose};
pub use map_score::{MapScore, MapScoreConfig};
pub use metric::Metric;
pub use model_scan::{InterpolatedModel, ModelScan, ModelSide, PlacedScan, VERTICAL_MATCH_M};
pub use outlier_rejection::OutlierRejection;
pub use range_noise::RangeNoise;
pub use robust_kernel::RobustKernel;

#[cfg(test)]
mod tests;
