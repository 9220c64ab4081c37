//! Why a registration was not accepted, with the numbers that decided it.

use serde::{Deserialize, Serialize};

use crate::mapping::IcpError;

/// A registration the mapper refused: the odometry pose (moved by the last accepted
/// correction) is kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Rejection {
    /// The ICP had no answer (too few points or correspondences, degenerate geometry, a
    /// direction the walls leave unconstrained).
    RegistrationFailed {
        /// What the ICP reported.
        error: IcpError,
    },
    /// The ICP stopped at its iteration limit without converging.
    NotConverged {
        /// Iterations carried out.
        iterations: usize,
    },
    /// Too few of the scan's points found a partner in the model.
    TooFewInliers {
        /// Fraction of the scan's points matched.
        inlier_ratio: f64,
        /// The least fraction accepted ([`MapperConfig::min_inlier_ratio`](super::MapperConfig)).
        min_inlier_ratio: f64,
    },
    /// The residual is too large for a trustworthy fit.
    RmsTooHigh {
        /// The RMS residual, m.
        rms_m: f64,
        /// The largest accepted ([`MapperConfig::max_rms_m`](super::MapperConfig)), m.
        max_rms_m: f64,
    },
    /// The scene moved the pose further than the prior allows: the registration disagrees
    /// with the odometry by more than its uncertainty explains (a wrong match).
    InconsistentWithPrior {
        /// The correction's squared Mahalanobis distance under the prior.
        chi2: f64,
        /// The largest accepted ([`MapperConfig::max_prior_chi2`](super::MapperConfig)).
        max_chi2: f64,
        /// The correction's translation, m.
        correction_m: f64,
        /// The correction's rotation, deg.
        correction_deg: f64,
    },
    /// The correction moves the prior further than odometry can drift between two scans.
    JumpTooLarge {
        /// The correction's translation, m.
        correction_m: f64,
        /// The correction's rotation, deg.
        correction_deg: f64,
        /// The largest accepted translation, m.
        max_jump_m: f64,
        /// The largest accepted rotation, deg.
        max_jump_deg: f64,
    },
    /// Accepted at first, then contradicted: once later scans were tied in, the pose graph
    /// could not place the scan where its registrations said, and every one of them was
    /// dropped (the scan moved with the odometry and the other scans' ties instead).
    ContradictedByLaterScans {
        /// The last dropped registration's squared Mahalanobis residual in the window.
        chi2: f64,
        /// The largest accepted ([`PoseGraphConfig::max_tie_chi2`](super::PoseGraphConfig)).
        max_chi2: f64,
        /// The registrations dropped.
        dropped: u32,
    },
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::RegistrationFailed { error } => write!(f, "registration failed: {error}"),
            Self::NotConverged { iterations } => {
                write!(f, "did not converge in {iterations} iterations")
            }
            Self::TooFewInliers {
                inlier_ratio,
                min_inlier_ratio,
            } => write!(
                f,
                "only {:.0} % of the scan's points matched the model (at least {:.0} % needed)",
                inlier_ratio * 100.0,
                min_inlier_ratio * 100.0
            ),
            Self::RmsTooHigh { rms_m, max_rms_m } => write!(
                f,
                "RMS {:.1} mm exceeds {:.1} mm",
                rms_m * 1e3,
                max_rms_m * 1e3
            ),
            Self::InconsistentWithPrior {
                chi2,
                max_chi2,
                correction_m,
                correction_deg,
            } => write!(
                f,
                "the correction ({:.0} mm, {correction_deg:.2} deg) disagrees with the odometry: \
                 chi2 {chi2:.1} under the prior exceeds {max_chi2:.1}",
                correction_m * 1e3
            ),
            Self::JumpTooLarge {
                correction_m,
                correction_deg,
                max_jump_m,
                max_jump_deg,
            } => write!(
                f,
                "the correction ({:.0} mm, {correction_deg:.1} deg) exceeds {:.0} mm / \
                 {max_jump_deg:.1} deg",
                correction_m * 1e3,
                max_jump_m * 1e3
            ),
            Self::ContradictedByLaterScans {
                chi2,
                max_chi2,
                dropped,
            } => write!(
                f,
                "later scans contradicted its {dropped} registration(s): chi2 {chi2:.1} in the \
                 pose graph exceeds {max_chi2:.1}"
            ),
        }
    }
}
