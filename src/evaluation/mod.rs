//! Evaluation: pure functions from a run's scan lines (with their truth) to its report.
//! The same code measures a direct run, a run through the drivers and a replay, so they
//! give the very same numbers.

mod coverage;
mod laser_gap;
mod mapping;
mod metrics;
mod references;
mod run_evaluation;
mod sensing;
mod shared_edges;
mod stairs;

pub use coverage::{
    COVERAGE_GRID_M, COVERAGE_RADIUS_M, Coverage, DENSITY_CELL_M, Density, FaceCoverage, FaceGrid,
    FaceShape, GridPoint, PointHash, covered_fraction, evaluate_coverage, face_grids,
    points_on_faces,
};
pub use laser_gap::{LASER_GAP_LIMIT_M, laser_gap_warnings};
pub use mapping::{MappingEvaluation, MethodMap, evaluate_mapping};
pub use metrics::{ate_rms_mm, percentile, rms, spearman};
pub use references::evaluate_references;
pub use run_evaluation::Evaluation;
pub use sensing::{SensingEvaluation, evaluate_sensing};
pub use shared_edges::{SeenPoint, without_shared_edges};
pub use stairs::evaluate_stairs;

#[cfg(test)]
mod tests;
