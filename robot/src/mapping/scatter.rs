//! How a point set spreads: its covariance about its centroid and the principal axes of
//! that covariance, shared by the surface normals, the collinearity check and the map
//! score.

use std::borrow::Borrow;

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

/// Covariance of `points_m` about their centroid, m², or `None` for fewer than 2 points or
/// a non-finite result.
pub(super) fn covariance<P: Borrow<Point3<f64>>>(
    points_m: impl Iterator<Item = P> + Clone,
) -> Option<Matrix3<f64>> {
    centroid_and_covariance(points_m).map(|(_, covariance)| covariance)
}

/// The centroid of `points_m` and their covariance about it, m², or `None` as
/// [`covariance`]. Two passes over the points (centroid, then covariance about it), so
/// points far from the origin keep their precision.
pub(super) fn centroid_and_covariance<P: Borrow<Point3<f64>>>(
    points_m: impl Iterator<Item = P> + Clone,
) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    let (count, sum) = points_m
        .clone()
        .fold((0_usize, Vector3::zeros()), |(count, sum), p| {
            (count + 1, sum + p.borrow().coords)
        });
    if count < 2 {
        return None;
    }
    let n = count as f64;
    let centroid = sum / n;
    let covariance = points_m.fold(Matrix3::zeros(), |sum, p| {
        let d = p.borrow().coords - centroid;
        sum + d * d.transpose()
    }) / n;
    covariance
        .iter()
        .all(|c| c.is_finite())
        .then_some((centroid, covariance))
}

/// The principal axes of a covariance: its eigenvalues, smallest first (negative rounding
/// clamped to 0), and their unit eigenvectors in the same order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PrincipalAxes {
    /// The variances along the axes, ascending, m².
    pub(super) variances: [f64; 3],
    /// The axes, in the variances' order.
    pub(super) axes: [Vector3<f64>; 3],
}

impl PrincipalAxes {
    /// The axes of the symmetric `covariance`, or `None` if its eigen-decomposition does
    /// not converge.
    pub(super) fn of(covariance: Matrix3<f64>) -> Option<Self> {
        let eigen = SymmetricEigen::try_new(covariance, f64::EPSILON, 1000)?;
        let mut order = [0_usize, 1, 2];
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        Some(Self {
            variances: order.map(|i| eigen.eigenvalues[i].max(0.0)),
            axes: order.map(|i| eigen.eigenvectors.column(i).into_owned()),
        })
    }
}
