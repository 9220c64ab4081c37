//! How far a point set is from collinear: the ratio of its narrow to its wide variance.
//!
//! Point-to-point ICP cannot fix the translation along a line of points (nor, in 3-d, the
//! rotation about it): a single straight wall slides along itself. The ratio is 0 on a line
//! or a single point and 1 for an isotropic spread.

use nalgebra::{Matrix3, Point3};

use super::Dof;
use super::scatter::{PrincipalAxes, covariance};

/// The spread ratio of `points_m` for `dof`: for [`Dof::Planar`] the smaller over the
/// larger eigenvalue of the x-y covariance, for [`Dof::Full6`] the middle over the largest
/// eigenvalue of the 3-d covariance. 0 for an empty set, a single point, or a covariance
/// without a finite eigen-decomposition; never NaN.
pub(super) fn spread_ratio(points_m: impl Iterator<Item = Point3<f64>> + Clone, dof: Dof) -> f64 {
    let Some(covariance) = covariance(points_m) else {
        return 0.0;
    };
    let ratio = match dof {
        Dof::Planar => planar_ratio(covariance[(0, 0)], covariance[(0, 1)], covariance[(1, 1)]),
        Dof::Full6 => spatial_ratio(covariance),
    };
    if ratio.is_finite() {
        ratio.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Smaller over larger eigenvalue of the symmetric 2x2 matrix [[xx, xy], [xy, yy]].
fn planar_ratio(xx: f64, xy: f64, yy: f64) -> f64 {
    let mean = 0.5 * (xx + yy);
    let radius = (0.5 * (xx - yy)).hypot(xy);
    let (small, large) = ((mean - radius).max(0.0), mean + radius);
    if large > 0.0 { small / large } else { 0.0 }
}

/// Middle over largest eigenvalue of the symmetric 3x3 `covariance`.
fn spatial_ratio(covariance: Matrix3<f64>) -> f64 {
    let Some(PrincipalAxes { variances, .. }) = PrincipalAxes::of(covariance) else {
        return 0.0;
    };
    if variances[2] > 0.0 {
        variances[1] / variances[2]
    } else {
        0.0
    }
}
