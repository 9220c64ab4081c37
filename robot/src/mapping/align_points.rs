//! The closed-form step of the ICP: the rigid motion that best maps the matched source
//! points onto their target points in the least-squares sense.
//!
//! [`Dof::Full6`]: Kabsch / Umeyama (without scale): the SVD of the cross-covariance, with
//! the reflection fix (the sign of the smallest singular direction flipped when the best
//! orthogonal map would be a reflection). [`Dof::Planar`]: the 2-d closed form in the x-y
//! plane, yaw = atan2 of the summed cross and dot products of the centred points.

use nalgebra::{
    Isometry3, Matrix3, Point3, Rotation3, SVD, Translation3, UnitQuaternion, Vector2, Vector3,
};

use super::Dof;
use super::correspondences::Correspondence;

/// The motion `delta` (target frame) minimising the sum of |delta * source - target|², or
/// `None` for no pairs or no finite answer.
pub(super) fn align_points(pairs: &[Correspondence], dof: Dof) -> Option<Isometry3<f64>> {
    if pairs.is_empty() {
        return None;
    }
    let n = pairs.len() as f64;
    let source_mean = pairs.iter().fold(Vector3::zeros(), |sum, pair| {
        sum + pair.source_in_target_m.coords
    }) / n;
    let target_mean = pairs
        .iter()
        .fold(Vector3::zeros(), |sum, pair| sum + pair.target_m.coords)
        / n;
    let delta = match dof {
        Dof::Full6 => kabsch(pairs, &source_mean, &target_mean)?,
        Dof::Planar => planar(pairs, &source_mean, &target_mean),
    };
    let finite = delta.translation.vector.iter().all(|c| c.is_finite())
        && delta.rotation.coords.iter().all(|c| c.is_finite());
    finite.then_some(delta)
}

/// Kabsch: rotation from the SVD of the cross-covariance, translation between the
/// centroids.
fn kabsch(
    pairs: &[Correspondence],
    source_mean: &Vector3<f64>,
    target_mean: &Vector3<f64>,
) -> Option<Isometry3<f64>> {
    let cross = pairs.iter().fold(Matrix3::zeros(), |sum, pair| {
        let s = pair.source_in_target_m.coords - source_mean;
        let t = pair.target_m.coords - target_mean;
        sum + s * t.transpose()
    });
    if !cross.iter().all(|c| c.is_finite()) {
        return None;
    }
    // Singular values come sorted, largest first: the reflection fix flips the last.
    let svd = SVD::try_new(cross, true, true, f64::EPSILON, 1000)?;
    let (u, v) = (svd.u?, svd.v_t?.transpose());
    let mut correction = Matrix3::identity();
    if (v * u.transpose()).determinant() < 0.0 {
        correction[(2, 2)] = -1.0;
    }
    let rotation_matrix = v * correction * u.transpose();
    // Orthonormal with determinant +1 by construction.
    let rotation =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation_matrix));
    let translation = target_mean - rotation * source_mean;
    Some(Isometry3::from_parts(
        Translation3::from(translation),
        rotation,
    ))
}

/// The 2-d closed form: yaw about z and x-y translation; z, roll and pitch untouched.
fn planar(
    pairs: &[Correspondence],
    source_mean: &Vector3<f64>,
    target_mean: &Vector3<f64>,
) -> Isometry3<f64> {
    let (sin_sum, cos_sum) = pairs.iter().fold((0.0, 0.0), |(sin, cos), pair| {
        let s = planar_offset(&pair.source_in_target_m, source_mean);
        let t = planar_offset(&pair.target_m, target_mean);
        (sin + s.x * t.y - s.y * t.x, cos + s.x * t.x + s.y * t.y)
    });
    // atan2(0, 0) is 0: no rotation when the points give none.
    let yaw_rad = sin_sum.atan2(cos_sum);
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_rad);
    let rotated_mean = rotation * source_mean;
    let translation = Vector3::new(
        target_mean.x - rotated_mean.x,
        target_mean.y - rotated_mean.y,
        0.0,
    );
    Isometry3::from_parts(Translation3::from(translation), rotation)
}

/// `point_m - mean_m` in the x-y plane.
fn planar_offset(point_m: &Point3<f64>, mean_m: &Vector3<f64>) -> Vector2<f64> {
    Vector2::new(point_m.x - mean_m.x, point_m.y - mean_m.y)
}
