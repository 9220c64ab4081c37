//! Why the planner cannot work on a region.

use crate::ConfigError;

/// A region or map the planner cannot use.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlannerError {
    /// A setting out of its range.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The region at the voxel size would need more voxels than a map holds.
    #[error(
        "the region {size_m:?} m at {voxel_m} m voxels needs {voxels} voxels, more than the \
         {max} a coverage map holds: a larger voxel or a smaller region"
    )]
    TooManyVoxels {
        /// The region's size, m.
        size_m: [f64; 3],
        /// The voxel's edge, m.
        voxel_m: f64,
        /// The voxels it would need.
        voxels: u128,
        /// The most a map holds.
        max: usize,
    },
}
