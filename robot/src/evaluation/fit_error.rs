//! Why a set of points gives no plane.

use super::ConfigError;

/// A plane fit that has no answer: too few points, points on a line, or bad numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer points than the fit needs (3 at least, or the configured minimum).
    #[error("{count} points, a plane fit needs at least {needed}")]
    TooFewPoints {
        /// Points given.
        count: usize,
        /// Points needed.
        needed: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point {index} ({x}, {y}, {z}) m is not finite")]
    NonFinite {
        /// Index of the first offending point.
        index: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
        /// Its z, m.
        z: f64,
    },
    /// The coordinates are so large that their covariance overflows.
    #[error("the {count} points are too far out to fit (their covariance overflows f64)")]
    OutOfRange {
        /// Points given.
        count: usize,
    },
    /// The points lie (nearly) on a line or on one point: the spread across the main
    /// direction is too small for a plane to be defined.
    #[error(
        "the {count} points are degenerate (collinear or coincident): in-plane variance ratio \
         {aspect_ratio:.3e} is below {min_aspect_ratio:.3e}"
    )]
    Degenerate {
        /// Points given.
        count: usize,
        /// Second-smallest over largest eigenvalue of their covariance (0 on a line).
        aspect_ratio: f64,
        /// The smallest ratio accepted.
        min_aspect_ratio: f64,
    },
    /// The symmetric eigen-solver did not converge (not expected for finite input).
    #[error("the eigen-decomposition of the covariance of {count} points did not converge")]
    NoConvergence {
        /// Points given.
        count: usize,
    },
    /// A fit parameter is out of its range.
    #[error("plane fit: {0}")]
    InvalidConfig(#[from] ConfigError),
}
