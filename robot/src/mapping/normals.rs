//! Surface normals of the target points, for the point-to-plane metric: the direction of
//! least spread of each point's nearest neighbours (a local principal component analysis),
//! estimated once per registration.
//!
//! [`Dof::Planar`]: the normal of the line the neighbours form in the x-y plane (z = 0),
//! so a level scan's walls get horizontal normals. [`Dof::Full6`]: the normal of the plane
//! they form in 3-d; neighbours on a line (a single level scan) define no plane and get no
//! normal.

use nalgebra::{Matrix3, Point3, Unit, Vector3};

use super::Dof;
use super::nearest::NearestPoints;
use super::scatter::{PrincipalAxes, covariance};

/// Smallest accepted ratio of the neighbours' second-largest to largest variance for a 3-d
/// normal: below it they lie on a line and no plane is defined.
const MIN_PLANE_SPREAD_RATIO: f64 = 1e-3;

/// The unit normal of each point of `points_m` from its `neighbours` nearest (itself
/// included), or `None` where the neighbours define no line (2-d) or plane (3-d).
pub(super) fn estimate_normals(
    tree: &NearestPoints,
    points_m: &[Point3<f64>],
    neighbours: usize,
    dof: Dof,
) -> Vec<Option<Unit<Vector3<f64>>>> {
    points_m
        .iter()
        .map(|point_m| {
            let indices = tree.nearest_n(point_m, neighbours);
            let covariance = covariance(indices.iter().filter_map(|&i| points_m.get(i)))?;
            match dof {
                Dof::Planar => line_normal(&covariance),
                Dof::Full6 => plane_normal(covariance),
            }
        })
        .collect()
}

/// Normal (in the x-y plane) of the line through points with this covariance: the
/// eigenvector of the smaller eigenvalue of its x-y block; `None` if the points coincide.
fn line_normal(covariance: &Matrix3<f64>) -> Option<Unit<Vector3<f64>>> {
    let (xx, xy, yy) = (covariance[(0, 0)], covariance[(0, 1)], covariance[(1, 1)]);
    let radius = (0.5 * (xx - yy)).hypot(xy);
    let small = 0.5 * (xx + yy) - radius;
    // (xx - small, xy) and (xy, yy - small) both span the larger eigenvalue's direction;
    // take the longer for precision and turn it by 90 deg.
    let (first, second) = (
        Vector3::new(xx - small, xy, 0.0),
        Vector3::new(xy, yy - small, 0.0),
    );
    let along = if first.norm_squared() >= second.norm_squared() {
        first
    } else {
        second
    };
    Unit::try_new(Vector3::new(-along.y, along.x, 0.0), 0.0)
}

/// Normal of the plane through points with this covariance: the eigenvector of its
/// smallest eigenvalue; `None` if the points lie on a line or coincide.
fn plane_normal(covariance: Matrix3<f64>) -> Option<Unit<Vector3<f64>>> {
    let PrincipalAxes { variances, axes } = PrincipalAxes::of(covariance)?;
    let [_, middle, largest] = variances;
    if !(largest > 0.0 && middle / largest >= MIN_PLANE_SPREAD_RATIO) {
        return None;
    }
    Unit::try_new(axes[0], 0.5)
}
