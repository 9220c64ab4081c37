//! Why a registration has no answer.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

/// Which point set an [`IcpError`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointSet {
    /// The source points (the scan being registered), in the source frame.
    Source,
    /// The target points (the model), in the target frame.
    Target,
    /// The source points of the correspondences of one iteration, in the target frame.
    MatchedSource,
    /// The target points of the correspondences of one iteration.
    MatchedTarget,
}

impl std::fmt::Display for PointSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Source => "source",
            Self::Target => "target",
            Self::MatchedSource => "matched source",
            Self::MatchedTarget => "matched target",
        })
    }
}

/// A registration that failed: bad input, bad settings, or geometry that does not fix the
/// pose. Never a pose with NaN in it.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IcpError {
    /// A point set has fewer points than an iteration needs correspondences.
    #[error("{set} has {count} points, the registration needs at least {needed}")]
    TooFewPoints {
        /// Which set.
        set: PointSet,
        /// Points given.
        count: usize,
        /// Points needed ([`IcpConfig::needed_correspondences`](super::IcpConfig)).
        needed: usize,
    },
    /// A coordinate is NaN or infinite, or beyond [`MAX_COORDINATE_M`].
    #[error("{set} point {index} ({x}, {y}, {z}) m is not finite or beyond {MAX_COORDINATE_M:e} m")]
    NonFinitePoint {
        /// Which set.
        set: PointSet,
        /// Index of the first offending point.
        index: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
        /// Its z, m.
        z: f64,
    },
    /// The prior's information is not finite, symmetric and positive semi-definite, or the
    /// sensor position is not finite.
    #[error("the prior is invalid: {reason}")]
    InvalidPrior {
        /// What is wrong with it.
        reason: String,
    },
    /// The initial guess has a non-finite translation or rotation.
    #[error("the initial guess target_from_source {guess} is not finite")]
    NonFiniteGuess {
        /// The guess, formatted.
        guess: String,
    },
    /// An iteration found too few correspondences within the distance: the guess is too
    /// far off, or the scans do not overlap.
    #[error(
        "iteration {iteration}: {found} correspondences within {max_distance_m} m (after \
         outlier rejection), at least {needed} needed: the guess is too far off or the point \
         sets do not overlap"
    )]
    TooFewCorrespondences {
        /// The iteration (1-based; the iterations carried out + 1 for the final pass at
        /// the returned pose).
        iteration: usize,
        /// Correspondences kept.
        found: usize,
        /// Correspondences needed.
        needed: usize,
        /// The correspondence distance of that iteration, m.
        max_distance_m: f64,
    },
    /// A point set is (nearly) collinear or a single point: the translation along the line
    /// (and, in 3-d, the rotation about it) is unobservable.
    #[error(
        "iteration {iteration}: the {set} points are degenerate (collinear or coincident): \
         spread ratio {spread_ratio:.3e} is below {min_spread_ratio:.3e}; a straight wall \
         alone does not fix the position along it: keep the odometry pose"
    )]
    Degenerate {
        /// Which set.
        set: PointSet,
        /// The iteration (1-based), 0 for the checks before the first.
        iteration: usize,
        /// The narrow over the wide variance of the set (see
        /// [`IcpConfig::min_spread_ratio`](super::IcpConfig)).
        spread_ratio: f64,
        /// The smallest ratio accepted.
        min_spread_ratio: f64,
    },
    /// [`Metric::PointToPlane`](super::Metric): the matched points' normals leave a
    /// direction unconstrained (parallel walls with nothing across them: the position along
    /// them is free).
    #[error(
        "iteration {iteration}: the matched normals leave a direction unconstrained: \
         constraint ratio {constraint_ratio:.3e} is below {min_constraint_ratio:.3e}; \
         parallel walls alone do not fix the position along them: keep the odometry pose"
    )]
    Unconstrained {
        /// The iteration (1-based).
        iteration: usize,
        /// Weakest over strongest eigenvalue of the normal equations.
        constraint_ratio: f64,
        /// The smallest ratio accepted.
        min_constraint_ratio: f64,
    },
    /// The alignment step had no finite answer (the SVD or eigen-decomposition did not
    /// converge, or a sum overflowed). Not expected for finite input within the coordinate
    /// limit.
    #[error("iteration {iteration}: the alignment step has no finite answer")]
    NumericalFailure {
        /// The iteration (1-based); 0 if the k-d tree could not be built (more than
        /// `u32::MAX` target points).
        iteration: usize,
    },
    /// A setting is out of its range.
    #[error("icp config field {field} = {value} is invalid: expected {expected}")]
    InvalidConfig {
        /// The field, as named in [`IcpConfig`](super::IcpConfig).
        field: Cow<'static, str>,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: Cow<'static, str>,
    },
}

/// Largest coordinate magnitude accepted, m (1000 km): far beyond any map, and small
/// enough that coordinate differences keep sub-micrometre resolution in f64.
pub const MAX_COORDINATE_M: f64 = 1e6;
