//! The mapper of paper sec. VI: every scan placed by odometry, then (for the ICP methods)
//! corrected by registering it against a model built from earlier scans; the map is all
//! scans at their corrected poses. The methods share the code so that one run compares
//! them: odometry only, ICP against the nearest-height earlier scan, ICP against the
//! paper's interpolated model scan (eq. 2-8), ICP against the last few scans together, and
//! ICP against each of them in a sliding window of poses solved together.
//! Every ICP method combines its registration with an odometry prior by information, so
//! what the scene cannot fix stays with the odometry.
//!
//! [`Mapper`] is incremental (one [`Mapper::add_scan`] per scan, as the robot takes them),
//! so the same mapper runs online on the robot; [`map_scans`] is the batch loop over it.

mod batch;
mod config;
mod graph_config;
mod graph_window;
mod method;
mod online;
mod outcome;
mod pose_graph;
mod prior;
mod registration;
mod rejection;

pub use batch::{MapResult, map_scans};
pub use config::MapperConfig;
pub use graph_config::PoseGraphConfig;
pub use method::MappingMethod;
pub use online::{AddedScan, MappedScan, Mapper};
pub use outcome::{ModelError, ModelUsed, Registration, ScanOutcome, SceneShare};
pub use prior::OdometryNoise;
pub use rejection::Rejection;

#[cfg(test)]
mod tests;
