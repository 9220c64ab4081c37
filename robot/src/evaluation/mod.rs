//! Evaluation of a point cloud against known geometry, as the paper evaluates the map:
//! reference points measured like the corners of a machined part, and the rise and run of
//! stairs.
//!
//! The pipeline for one feature: pick the cloud points of each face with a rectangular
//! region of interest ([`Face::select`]), fit a plane to them by total least squares with
//! outlier rejection ([`fit_plane_robust_with`]), and intersect the planes
//! ([`measure_reference`]) or measure their separations ([`measure_stairs`]).
//! [`ReferenceRow`] turns a measured point into a row of the paper's table;
//! [`read_off_cloud`] is the paper's own way of measuring a point, beside the plane fit. Everything is a
//! pure function over value types, in the map frame, in metres (the table in mm), returning
//! its diagnostics (points used, RMS, eigenvalue ratios, iterations).

mod cloud_point;
mod error;
mod face;
mod face_fit;
mod fit_error;
mod measure_config;
mod measure_reference;
mod plane;
mod plane_fit;
mod reference_error;
mod reference_feature;
mod reference_row;
mod robust_fit;
mod stairs;
mod stairs_config;
mod stairs_error;

pub use crate::ConfigError;
pub use cloud_point::{read_off_cloud, read_on_face};
pub use error::EvaluationError;
pub use face::{Face, FaceError};
pub use face_fit::{FaceFailure, FaceFit};
pub use fit_error::FitError;
pub use measure_config::MeasureConfig;
pub use measure_reference::{FeatureKind, ReferenceMeasurement, measure_reference};
pub use plane::Plane;
pub use plane_fit::{
    MAX_ORIENTED_THICKNESS, MIN_ORIENTED_ASPECT, PlaneFit, PlaneFitConfig, fit_plane,
    fit_plane_with,
};
pub use reference_error::ReferenceError;
pub use reference_feature::ReferenceFeature;
pub use reference_row::{Distances, ReferenceRow, RowError};
pub use robust_fit::{
    RobustFitConfig, RobustPlaneFit, RobustStop, fit_plane_robust, fit_plane_robust_with,
};
pub use stairs::{StairsMeasurement, StepMeasurement, measure_stairs};
pub use stairs_config::StairsConfig;
pub use stairs_error::{MissingValue, StairsError};

#[cfg(test)]
mod tests;
