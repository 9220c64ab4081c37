//! One Gauss-Newton step of the ICP, for both metrics: the small motion that best moves
//! each matched source point onto its target point (point-to-point: three rows per pair,
//! along the axes) or onto the target's tangent plane or line (point-to-plane: one row
//! along the normal, Chen and Medioni), each row weighted by the sensor model and the
//! robust kernel, and pulled toward the prior when there is one.
//!
//! The step turns about the sensor, so that the prior's information and the one the
//! registration reports are in the robot's own terms (where it stands, which way it
//! faces). The normal equations also tell when a direction is not fixed by the scene
//! (parallel walls and nothing across them): their smallest eigenvalue, with rotations
//! scaled to metres by the points' RMS distance from the sensor, is then (near) zero. The
//! step reports that ratio; the loop refuses such a step when there is no prior, and with
//! one the prior fixes that direction.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Matrix6, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};

use super::correspondences::Correspondence;
use super::pose_block::{eigenvalue_ratio, mask, mask_matrix, pseudo_inverse};
use super::{Dof, RangeNoise, RobustKernel};

/// A step without an answer: no pairs with weight, or no finite solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct NoAnswer;

/// What the rows are measured against.
#[derive(Debug, Clone, Copy)]
pub(super) enum Rows<'a> {
    /// Point-to-point: the residual vector itself.
    Points,
    /// Point-to-plane: along each target point's normal (pairs without one are skipped).
    Planes(&'a [Option<Unit<Vector3<f64>>>]),
}

/// The prior as a step sees it: its information and how far the current estimate has
/// already moved from its mean, both about the sensor in the target frame's axes,
/// `[x, y, z (m), rotation vector (rad)]`.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepPrior {
    /// Inverse covariance of the prior.
    pub(super) information: Matrix6<f64>,
    /// The current estimate's offset from the prior's mean.
    pub(super) offset: Vector6<f64>,
}

/// Everything one step needs besides the pairs.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepInput<'a> {
    pub(super) rows: Rows<'a>,
    pub(super) dof: Dof,
    /// The sensor, target frame, at the current estimate, m.
    pub(super) sensor_m: Point3<f64>,
    pub(super) noise: &'a RangeNoise,
    pub(super) kernel: RobustKernel,
    /// The least standard deviation the kernel measures residuals in, m.
    pub(super) kernel_floor_m: f64,
    pub(super) prior: Option<StepPrior>,
}

/// A step and what the rows alone say about the pose.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step {
    /// The motion to apply on the left of the estimate (target frame).
    pub(super) delta: Isometry3<f64>,
    /// The rows' information about the sensor's pose (no prior), `[x, y, z, rotation]`
    /// in the target frame's axes, m⁻² and rad⁻²; zero rows and columns for what
    /// [`Dof::Planar`] does not estimate.
    pub(super) information: Matrix6<f64>,
    /// Weakest over strongest eigenvalue of the rows' normal equations (rotation scaled to
    /// metres), in [0, 1].
    pub(super) constraint_ratio: f64,
}

/// The weighted, and with a prior regularised, Gauss-Newton step over `pairs`.
pub(super) fn gauss_newton_step(
    pairs: &[Correspondence],
    input: &StepInput<'_>,
) -> Result<Step, NoAnswer> {
    let sensor = input.sensor_m;
    let lever_m = lever_m(pairs, sensor, input.dof);
    if !(lever_m > 0.0 && lever_m.is_finite()) {
        return Err(NoAnswer);
    }
    // Normal equations in scaled unknowns [d (m), rotation * lever (m)].
    let mut hessian = Matrix6::<f64>::zeros();
    let mut gradient = Vector6::<f64>::zeros();
    let mut total_weight = 0.0;
    let mut weighted_sum = Vector3::zeros();
    // Readings of one surface share its bias (the sensor's accuracy), so together they fix
    // the pose along its normal only to about that bias; their own noise (the
    // repeatability) averages away. n readings of one surface are worth
    // n (r² + a²) / (r² + n a²) independent ones (r the repeatability, a the accuracy):
    // the rows keep their relative weights (so isolated outliers gain nothing) and all
    // are scaled by the effective over the actual number of readings. The surfaces are
    // approximated by cells of their plane's parameters.
    let mut cells: BTreeMap<SurfaceCell, u32> = BTreeMap::new();
    for pair in pairs {
        if let Some(cell) = cell_of(pair, input) {
            *cells.entry(cell).or_default() += 1;
        }
    }
    let bias_over_noise = {
        let r2 = input.noise.repeatability_m.powi(2);
        let a2 = input.noise.floor_m.powi(2);
        a2 / (r2 + a2).max(f64::MIN_POSITIVE)
    };
    let readings: f64 = cells.values().map(|&n| f64::from(n)).sum();
    let effective: f64 = cells
        .values()
        .map(|&n| {
            let n = f64::from(n);
            n / (1.0 + (n - 1.0) * bias_over_noise)
        })
        .sum();
    let independence = if readings > 0.0 {
        effective / readings
    } else {
        1.0
    };
    let noise = input.noise;
    let mut add_row =
        |normal: &Vector3<f64>, lever: &Vector3<f64>, residual_m: f64, weight: f64| {
            if weight.is_nan() || weight <= 0.0 {
                return;
            }
            let moment = lever.cross(normal) / lever_m;
            let row = Vector6::new(normal.x, normal.y, normal.z, moment.x, moment.y, moment.z);
            let row = mask(row, input.dof);
            hessian += row * row.transpose() * weight;
            gradient += row * (weight * residual_m);
            total_weight += weight;
            weighted_sum += (sensor.coords + lever) * weight;
        };
    for pair in pairs {
        let s = pair.source_in_target_m;
        let lever = planar_or_spatial(&(s - sensor), input.dof);
        // Both points carry the noise (the scan's and the model's reading).
        let sigma_m =
            (2.0 * (noise.repeatability_m.powi(2) + noise.accuracy_m(lever.norm()).powi(2))).sqrt();
        let information = independence / sigma_m.powi(2);
        let weight_of = |distance_m: f64| {
            // The kernel's unit: the reading's noise, or while the estimate is still far
            // off (a wide correspondence distance) a third of that distance, so that pairs
            // off by the pose error rather than by noise still pull.
            let kernel_sigma_m = sigma_m.max(input.kernel_floor_m);
            input.kernel.weight(distance_m / kernel_sigma_m) * information
        };
        let difference = s - pair.target_m;
        match input.rows {
            Rows::Points => {
                let (axes, distance_m) = match input.dof {
                    Dof::Planar => (&[Vector3::x(), Vector3::y()][..], difference.xy().norm()),
                    Dof::Full6 => (
                        &[Vector3::x(), Vector3::y(), Vector3::z()][..],
                        difference.norm(),
                    ),
                };
                let weight = weight_of(distance_m);
                for axis in axes {
                    add_row(axis, &lever, axis.dot(&difference), weight);
                }
            }
            Rows::Planes(normals) => {
                if let Some(normal) = normals.get(pair.target_index).copied().flatten() {
                    let residual_m = normal.dot(&difference);
                    add_row(&normal, &lever, residual_m, weight_of(residual_m.abs()));
                }
            }
        }
    }
    if !(total_weight > 0.0 && total_weight.is_finite()) {
        return Err(NoAnswer);
    }
    let scale = Vector6::new(1.0, 1.0, 1.0, lever_m, lever_m, lever_m);
    let unscale = scale.map(|s| 1.0 / s);
    // The same information about the rotation in radians rather than lever-metres.
    let information = rescale_rotation(&hessian, lever_m);
    let centroid = Point3::from(weighted_sum / total_weight);
    let constraint_ratio = eigenvalue_ratio(
        &about_point(&information, sensor, centroid, pairs, input.dof),
        input.dof,
    )
    .ok_or(NoAnswer)?;
    let (mut system, mut right) = (hessian, -gradient);
    if let Some(prior) = input.prior {
        // The prior in scaled unknowns: x_scaled = S x.
        let s_inv = Matrix6::from_diagonal(&unscale);
        let prior_scaled = mask_matrix(s_inv * prior.information * s_inv, input.dof);
        let offset_scaled = mask(prior.offset.component_mul(&scale), input.dof);
        system += prior_scaled;
        right -= prior_scaled * offset_scaled;
    }
    // The least-squares answer over the estimated unknowns: directions without
    // information get no step.
    if !right.iter().all(|c| c.is_finite()) {
        return Err(NoAnswer);
    }
    let x = pseudo_inverse(&system, input.dof, 1e-12).ok_or(NoAnswer)? * right;
    let translation = Vector3::new(x[0], x[1], x[2]);
    let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(x[3], x[4], x[5]) / lever_m);
    // delta: rotate about the sensor, then translate.
    let offset = translation + sensor.coords - rotation * sensor.coords;
    let offset = planar_or_spatial(&offset, input.dof);
    let delta = Isometry3::from_parts(Translation3::from(offset), rotation);
    let finite = delta.translation.vector.iter().all(|c| c.is_finite())
        && delta.rotation.coords.iter().all(|c| c.is_finite());
    if !finite {
        return Err(NoAnswer);
    }
    Ok(Step {
        delta,
        information: mask_matrix(information, input.dof),
        constraint_ratio,
    })
}

/// The information of the scaled unknowns expressed in metres and radians.
fn rescale_rotation(hessian: &Matrix6<f64>, lever_m: f64) -> Matrix6<f64> {
    let to_rad = Vector6::new(1.0, 1.0, 1.0, lever_m, lever_m, lever_m);
    Matrix6::from_diagonal(&to_rad) * hessian * Matrix6::from_diagonal(&to_rad)
}

/// The surface cell of a pair's target point, for the rows it gives.
fn cell_of(pair: &Correspondence, input: &StepInput<'_>) -> Option<SurfaceCell> {
    match input.rows {
        Rows::Points => Some(SurfaceCell::of_point(&pair.target_m)),
        Rows::Planes(normals) => normals
            .get(pair.target_index)
            .copied()
            .flatten()
            .map(|normal| SurfaceCell::of_plane(&normal, &pair.target_m, input.dof)),
    }
}

/// The surface a target point lies on, approximately: a cell of its plane's (line's)
/// parameters, normal direction in 10 deg and offset from the origin in 0.25 m (a Hough
/// cell); for point-to-point, which has no normals, a 0.25 m cube around the point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct SurfaceCell([i32; 4]);

impl SurfaceCell {
    const ANGLE_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
    const OFFSET_M: f64 = 0.25;

    fn of_plane(normal: &Unit<Vector3<f64>>, point_m: &Point3<f64>, dof: Dof) -> Self {
        // A normal and its opposite are the same plane: keep the one pointing up (or, in
        // the plane, into y >= 0).
        let n = normal.into_inner();
        let n = match dof {
            Dof::Planar if n.y < 0.0 || (n.y == 0.0 && n.x < 0.0) => -n,
            Dof::Full6 if n.z < 0.0 => -n,
            _ => n,
        };
        let bin = |value: f64, size: f64| (value / size).floor() as i32;
        let azimuth = n.y.atan2(n.x);
        let elevation = n.z.clamp(-1.0, 1.0).asin();
        let offset_m = n.dot(&point_m.coords);
        Self([
            0,
            bin(azimuth, Self::ANGLE_RAD),
            bin(elevation, Self::ANGLE_RAD),
            bin(offset_m, Self::OFFSET_M),
        ])
    }

    fn of_point(point_m: &Point3<f64>) -> Self {
        let bin = |value: f64| (value / Self::OFFSET_M).floor() as i32;
        Self([1, bin(point_m.x), bin(point_m.y), bin(point_m.z)])
    }
}

/// `information` (about `sensor`, m and rad) moved to turn about `centroid` and scaled
/// there by the points' RMS distance from it and normalised: a measure of conditioning
/// that does not depend on where the sensor stands.
fn about_point(
    information: &Matrix6<f64>,
    sensor: Point3<f64>,
    centroid: Point3<f64>,
    pairs: &[Correspondence],
    dof: Dof,
) -> Matrix6<f64> {
    // A row about the centroid is the row about the sensor with its moment less
    // (centroid - sensor) x normal: J_c = J_s * B', B = [[I, 0], [-[c - s]x, I]].
    let offset = planar_or_spatial(&(centroid - sensor), dof);
    let mut b = Matrix6::<f64>::identity();
    let cross = offset.cross_matrix();
    b.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-cross));
    let moved = b * information * b.transpose();
    let lever_m = lever_m(pairs, centroid, dof).max(f64::MIN_POSITIVE);
    let scaled = rescale_rotation(&moved, 1.0 / lever_m);
    let trace = scaled.trace();
    if trace > 0.0 { scaled / trace } else { scaled }
}

/// The RMS distance of the matched source points from the sensor, m (horizontal for
/// [`Dof::Planar`]): the lever that scales rotations to metres.
fn lever_m(pairs: &[Correspondence], sensor: Point3<f64>, dof: Dof) -> f64 {
    if pairs.is_empty() {
        return 0.0;
    }
    let sum: f64 = pairs
        .iter()
        .map(|pair| planar_or_spatial(&(pair.source_in_target_m - sensor), dof).norm_squared())
        .sum();
    (sum / pairs.len() as f64).sqrt()
}

/// `v` in the x-y plane for [`Dof::Planar`], as is for [`Dof::Full6`].
fn planar_or_spatial(v: &Vector3<f64>, dof: Dof) -> Vector3<f64> {
    match dof {
        Dof::Planar => Vector3::new(v.x, v.y, 0.0),
        Dof::Full6 => *v,
    }
}
