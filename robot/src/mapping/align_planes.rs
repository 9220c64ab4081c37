//! The point-to-plane step of the ICP (Chen and Medioni; in 2-d, point-to-line): the
//! small motion that best moves each matched source point onto the tangent plane (line) of
//! its target point, by Gauss-Newton on the linearised residuals `n · (delta * s - q)`.
//!
//! Unlike point-to-point, a point sliding along a wall costs nothing, so a corridor's walls
//! fix only the cross-corridor position and the heading, and the features across the walls
//! (box faces) fix the position along it at once instead of over many iterations. The
//! normal equations also tell when a direction is not fixed at all (parallel walls and
//! nothing across them): their smallest eigenvalue is then (near) zero.

use nalgebra::{
    DMatrix, DVector, Isometry3, Point3, SymmetricEigen, Translation3, Unit, UnitQuaternion,
    Vector3,
};

use super::Dof;
use super::correspondences::Correspondence;

/// Why a point-to-plane step has no answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum PlaneStepError {
    /// The normals leave a direction unconstrained: the ratio of the weakest to the
    /// strongest eigenvalue of the normal equations (rotation scaled to metres by the
    /// points' radius) is below the minimum.
    Unconstrained {
        /// The ratio found.
        constraint_ratio: f64,
    },
    /// No pairs with normals, or no finite solution.
    NoAnswer,
}

/// The motion `delta` (target frame) minimising the sum of `(n · (delta * s - q))²` to
/// first order, rotating about the matched source points' centroid. Pairs whose target
/// point has no normal are skipped.
pub(super) fn align_planes(
    pairs: &[Correspondence],
    normals: &[Option<Unit<Vector3<f64>>>],
    dof: Dof,
    min_constraint_ratio: f64,
) -> Result<Isometry3<f64>, PlaneStepError> {
    let with_normals = || {
        pairs.iter().filter_map(|pair| {
            let normal = normals.get(pair.target_index).copied().flatten()?;
            Some((pair, normal.into_inner()))
        })
    };
    let count = with_normals().count();
    if count == 0 {
        return Err(PlaneStepError::NoAnswer);
    }
    let n = count as f64;
    let centroid = Point3::from(
        with_normals().fold(Vector3::zeros(), |sum, (pair, _)| {
            sum + pair.source_in_target_m.coords
        }) / n,
    );
    // The rotation's lever: the points' RMS distance from the centroid, m.
    let lever_m = (with_normals()
        .map(|(pair, _)| {
            planar_or_spatial(&(pair.source_in_target_m - centroid), dof).norm_squared()
        })
        .sum::<f64>()
        / n)
        .sqrt();
    if !(lever_m > 0.0 && lever_m.is_finite()) {
        return Err(PlaneStepError::NoAnswer);
    }
    let (translation, rotation) = match dof {
        Dof::Planar => {
            let rows = with_normals().map(|(pair, normal)| {
                let s = pair.source_in_target_m - centroid;
                let jacobian = [
                    normal.x,
                    normal.y,
                    (s.x * normal.y - s.y * normal.x) / lever_m,
                ];
                (
                    jacobian,
                    normal.dot(&(pair.source_in_target_m - pair.target_m)),
                )
            });
            let x = solve::<3>(rows, count, min_constraint_ratio)?;
            let yaw_rad = x[2] / lever_m;
            (
                Vector3::new(x[0], x[1], 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_rad),
            )
        }
        Dof::Full6 => {
            let rows = with_normals().map(|(pair, normal)| {
                let s = pair.source_in_target_m - centroid;
                let moment = s.cross(&normal) / lever_m;
                let jacobian = [normal.x, normal.y, normal.z, moment.x, moment.y, moment.z];
                (
                    jacobian,
                    normal.dot(&(pair.source_in_target_m - pair.target_m)),
                )
            });
            let x = solve::<6>(rows, count, min_constraint_ratio)?;
            let scaled_axis = Vector3::new(x[3], x[4], x[5]) / lever_m;
            (
                Vector3::new(x[0], x[1], x[2]),
                UnitQuaternion::from_scaled_axis(scaled_axis),
            )
        }
    };
    // delta: rotate about the centroid, then translate.
    let offset = translation + centroid.coords - rotation * centroid.coords;
    let offset = match dof {
        Dof::Planar => Vector3::new(offset.x, offset.y, 0.0),
        Dof::Full6 => offset,
    };
    let delta = Isometry3::from_parts(Translation3::from(offset), rotation);
    let finite = delta.translation.vector.iter().all(|c| c.is_finite())
        && delta.rotation.coords.iter().all(|c| c.is_finite());
    if finite {
        Ok(delta)
    } else {
        Err(PlaneStepError::NoAnswer)
    }
}

/// `v` in the x-y plane for [`Dof::Planar`], as is for [`Dof::Full6`].
fn planar_or_spatial(v: &Vector3<f64>, dof: Dof) -> Vector3<f64> {
    match dof {
        Dof::Planar => Vector3::new(v.x, v.y, 0.0),
        Dof::Full6 => *v,
    }
}

/// The least-squares `x` of `J x = -r` over the `count` rows `(J, r)`, through the
/// eigen-decomposition of the normal equations, after checking their conditioning.
fn solve<const D: usize>(
    rows: impl Iterator<Item = ([f64; D], f64)>,
    count: usize,
    min_constraint_ratio: f64,
) -> Result<[f64; D], PlaneStepError> {
    let mut hessian = DMatrix::<f64>::zeros(D, D);
    let mut gradient = DVector::<f64>::zeros(D);
    for (jacobian, residual) in rows {
        for (a, ja) in jacobian.iter().enumerate() {
            gradient[a] += ja * residual;
            for (b, jb) in jacobian.iter().enumerate() {
                hessian[(a, b)] += ja * jb;
            }
        }
    }
    let n = count as f64;
    let (hessian, gradient) = (hessian / n, gradient / n);
    if !(hessian.iter().all(|c| c.is_finite()) && gradient.iter().all(|c| c.is_finite())) {
        return Err(PlaneStepError::NoAnswer);
    }
    let eigen =
        SymmetricEigen::try_new(hessian, f64::EPSILON, 1000).ok_or(PlaneStepError::NoAnswer)?;
    let largest = eigen.eigenvalues.max();
    let smallest = eigen.eigenvalues.min();
    let constraint_ratio = if largest > 0.0 {
        (smallest / largest).max(0.0)
    } else {
        0.0
    };
    if !(constraint_ratio >= min_constraint_ratio && constraint_ratio > 0.0) {
        return Err(PlaneStepError::Unconstrained { constraint_ratio });
    }
    let mut x = [0.0; D];
    for (k, value) in eigen.eigenvalues.iter().enumerate() {
        let direction = eigen.eigenvectors.column(k);
        let weight = direction.dot(&gradient) / value;
        for (xa, da) in x.iter_mut().zip(direction.iter()) {
            *xa -= da * weight;
        }
    }
    Ok(x)
}
