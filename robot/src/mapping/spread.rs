//! How far a point set is from collinear: the ratio of its narrow to its wide variance.
//!
//! Point-to-point ICP cannot fix the translation along a line of points (nor, in 3-d, the
//! rotation about it): a single straight wall slides along itself. The ratio is 0 on a line
//! or a single point and 1 for an isotropic spread.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use super::Dof;

/// The spread ratio of `points_m` for `dof`: for [`Dof::Planar`] the smaller over the
/// larger eigenvalue of the x-y covariance, for [`Dof::Full6`] the middle over the largest
/// eigenvalue of the 3-d covariance. 0 for an empty set, a single point, or a covariance
/// without a finite eigen-decomposition; never NaN.
/// Two passes over the points (centroid, then covariance about it), so points far from the
/// origin keep their precision.
pub(super) fn spread_ratio(points_m: impl Iterator<Item = Point3<f64>> + Clone, dof: Dof) -> f64 {
    let (count, sum) = points_m
        .clone()
        .fold((0_usize, Vector3::zeros()), |(count, sum), p| {
            (count + 1, sum + p.coords)
        });
    if count < 2 {
        return 0.0;
    }
    let n = count as f64;
    let centroid = sum / n;
    let covariance = points_m.fold(Matrix3::zeros(), |sum, p| {
        let d = p.coords - centroid;
        sum + d * d.transpose()
    }) / n;
    if !covariance.iter().all(|c| c.is_finite()) {
        return 0.0;
    }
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
    let Some(eigen) = SymmetricEigen::try_new(covariance, f64::EPSILON, 1000) else {
        return 0.0;
    };
    let mut values = [0, 1, 2].map(|i| eigen.eigenvalues[i].max(0.0));
    values.sort_by(f64::total_cmp);
    if values[2] > 0.0 {
        values[1] / values[2]
    } else {
        0.0
    }
}
