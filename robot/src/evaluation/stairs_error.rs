//! Why stairs, or one of their values, could not be measured.

use super::{ConfigError, FaceFailure};

/// Stairs that cannot be measured at all: the input does not describe a staircase.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StairsError {
    /// The configuration is out of range.
    #[error("stairs: {0}")]
    Config(#[from] ConfigError),
    /// Fewer than two treads (the floor and one step): there is no rise.
    #[error("stairs: {count} treads given, need the floor and at least one step (2)")]
    TooFewTreads {
        /// Treads given.
        count: usize,
    },
    /// Not one riser per step.
    #[error(
        "stairs: {treads} treads (the floor and {steps} steps) need {steps} risers, {risers} \
         given",
        steps = .treads.saturating_sub(1)
    )]
    RiserCount {
        /// Treads given (floor included).
        treads: usize,
        /// Risers given.
        risers: usize,
    },
}

/// Why one rise or run of a staircase has no value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MissingValue {
    /// A face it needs has no fitted plane.
    #[error(transparent)]
    Face(#[from] FaceFailure),
    /// The top step has no riser after it to measure its run against.
    #[error("step {step} is the top step: no riser after it to measure its run")]
    NoNextRiser {
        /// The step (1-based).
        step: usize,
    },
    /// No common direction to measure along: the faces' fitted normals cancel out (faces
    /// declared with opposite normals) or their pooled scatter has no eigen-decomposition.
    #[error("the fitted normals give no common direction to measure along")]
    NoCommonDirection,
    /// A face's fitted normal is too far from the common direction: it is not parallel
    /// to the other faces of its kind.
    #[error(
        "face '{face}': its fitted normal is {angle_deg:.1} deg from the common direction \
         (at most {max_angle_deg} deg)"
    )]
    TiltedFace {
        /// The face.
        face: String,
        /// Angle between its fitted normal and the common direction, deg.
        angle_deg: f64,
        /// The largest angle accepted, deg.
        max_angle_deg: f64,
    },
}
