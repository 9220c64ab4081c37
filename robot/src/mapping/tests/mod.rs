//! Tests of the mapping functions on synthetic scans: a corridor with boxes against its
//! walls, a room with a box, seeded outliers, and the paper's interpolation cases.

mod bracket;
mod full_scan_pair;
mod icp_failures;
mod icp_recovery;
mod interpolation;
mod map_score;
mod model_scan;
mod nearest;
mod scenes;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::test_rng::XorShift64;

/// `points_in_laser_m` with normal range noise of `sigma_m` along each beam (from the
/// laser-frame origin), as a range finder's.
fn with_range_noise(
    points_in_laser_m: &[Point3<f64>],
    sigma_m: f64,
    rng: &mut XorShift64,
) -> Vec<Point3<f64>> {
    points_in_laser_m
        .iter()
        .map(|p| {
            let range_m = p.coords.norm();
            let noisy_m = range_m + sigma_m * rng.gaussian();
            Point3::from(p.coords * (noisy_m / range_m))
        })
        .collect()
}

/// `points_m` with `fraction * len` extra points drawn uniformly in their bounding box
/// (flat sets stay flat: a zero extent draws the constant).
fn with_outliers(
    points_m: &[Point3<f64>],
    fraction: f64,
    rng: &mut XorShift64,
) -> Vec<Point3<f64>> {
    let (low, high) = bounding_box(points_m);
    let extra = (fraction * points_m.len() as f64).round() as usize;
    let mut out = points_m.to_vec();
    out.extend((0..extra).map(|_| {
        Point3::new(
            rng.between(low.x, high.x),
            rng.between(low.y, high.y),
            rng.between(low.z, high.z),
        )
    }));
    out
}

/// Smallest and largest coordinates of `points_m`.
fn bounding_box(points_m: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    let start = (
        Point3::from(Vector3::repeat(f64::MAX)),
        Point3::from(Vector3::repeat(f64::MIN)),
    );
    points_m
        .iter()
        .fold(start, |(low, high), p| (low.inf(p), high.sup(p)))
}

/// The pose with translation (x, y, z) m and roll, pitch, yaw in deg.
fn pose(
    x_m: f64,
    y_m: f64,
    z_m: f64,
    roll_deg: f64,
    pitch_deg: f64,
    yaw_deg: f64,
) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x_m, y_m, z_m),
        UnitQuaternion::from_euler_angles(
            roll_deg.to_radians(),
            pitch_deg.to_radians(),
            yaw_deg.to_radians(),
        ),
    )
}

/// The pose with translation (x, y, 0) m and yaw in deg.
fn planar_pose(x_m: f64, y_m: f64, yaw_deg: f64) -> Isometry3<f64> {
    pose(x_m, y_m, 0.0, 0.0, 0.0, yaw_deg)
}

/// `points_m` moved by `to_from_points`.
fn transformed(points_m: &[Point3<f64>], to_from_points: &Isometry3<f64>) -> Vec<Point3<f64>> {
    points_m.iter().map(|p| to_from_points * p).collect()
}

/// Translation distance (m) and rotation angle (deg) between two poses.
fn pose_error(actual: &Isometry3<f64>, expected: &Isometry3<f64>) -> (f64, f64) {
    let difference = expected.inverse() * actual;
    (
        (actual.translation.vector - expected.translation.vector).norm(),
        difference.rotation.angle().to_degrees(),
    )
}

/// Asserts `actual` is within `tolerance_m` and `tolerance_deg` of `expected`, printing
/// both poses and the errors.
fn assert_pose_near(
    actual: &Isometry3<f64>,
    expected: &Isometry3<f64>,
    tolerance_m: f64,
    tolerance_deg: f64,
    what: &str,
) {
    let (error_m, error_deg) = pose_error(actual, expected);
    assert!(
        error_m <= tolerance_m && error_deg <= tolerance_deg,
        "{what}: pose {actual:?} is {error_m:.3e} m and {error_deg:.3e} deg from {expected:?} \
         (tolerance {tolerance_m:e} m, {tolerance_deg:e} deg)"
    );
}

/// Whether every number of `pose` is finite.
fn is_finite_pose(pose: &Isometry3<f64>) -> bool {
    pose.translation.vector.iter().all(|c| c.is_finite())
        && pose.rotation.coords.iter().all(|c| c.is_finite())
}
