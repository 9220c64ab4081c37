//! Tests of the evaluation functions on synthetic clouds: sampled planes, a machined block,
//! a staircase, with seeded noise and outliers.

mod face;
mod plane_fit;
mod reference;
mod reference_row;
mod robust_fit;
mod stairs;

use nalgebra::{Isometry3, Point3, Unit, Vector3};

use super::Face;

use crate::test_rng::XorShift64;

/// `points_m` each moved by isotropic normal noise of `sigma_m` per axis.
fn noisy(points_m: &[Point3<f64>], sigma_m: f64, rng: &mut XorShift64) -> Vec<Point3<f64>> {
    points_m.iter().map(|p| p + rng.offset_m(sigma_m)).collect()
}

/// A unit vector along (x, y, z), which must not be zero.
fn unit(x: f64, y: f64, z: f64) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(x, y, z))
}

/// The face, which must be valid.
fn face(
    name: &str,
    center_m: Point3<f64>,
    normal: Unit<Vector3<f64>>,
    u_axis: Unit<Vector3<f64>>,
    half_extent_u_m: f64,
    half_extent_v_m: f64,
) -> Face {
    Face::try_new(
        name,
        center_m,
        normal,
        u_axis,
        half_extent_u_m,
        half_extent_v_m,
    )
    .unwrap_or_else(|err| panic!("{err}"))
}

/// `face` moved by `map_from_local`.
fn transformed(face_local: &Face, map_from_local: &Isometry3<f64>) -> Face {
    let rotate = |axis: Unit<Vector3<f64>>| Unit::new_normalize(map_from_local * axis.into_inner());
    face(
        face_local.name(),
        map_from_local * face_local.center_m(),
        rotate(face_local.normal()),
        rotate(face_local.u_axis()),
        face_local.half_extent_u_m(),
        face_local.half_extent_v_m(),
    )
}

/// Points on a grid of `spacing_m` covering the whole rectangle of `face` (edges
/// included), m.
fn sample_face(face: &Face, spacing_m: f64) -> Vec<Point3<f64>> {
    let (u, v) = (face.u_axis().into_inner(), face.v_axis().into_inner());
    let steps = |half_m: f64| (2.0 * half_m / spacing_m).round() as i64;
    let (nu, nv) = (steps(face.half_extent_u_m()), steps(face.half_extent_v_m()));
    let mut points_m = Vec::new();
    for i in 0..=nu {
        for j in 0..=nv {
            let a = -face.half_extent_u_m() + 2.0 * face.half_extent_u_m() * i as f64 / nu as f64;
            let b = -face.half_extent_v_m() + 2.0 * face.half_extent_v_m() * j as f64 / nv as f64;
            points_m.push(face.center_m() + u * a + v * b);
        }
    }
    points_m
}

/// Asserts `actual_m` is within `tolerance_m` of `expected_m`, printing both and the
/// distance.
fn assert_point_near(
    actual_m: &Point3<f64>,
    expected_m: &Point3<f64>,
    tolerance_m: f64,
    what: &str,
) {
    let distance_m = (actual_m - expected_m).norm();
    assert!(
        distance_m <= tolerance_m,
        "{what}: {actual_m:?} is {distance_m:.3e} m from {expected_m:?} (tolerance {tolerance_m:e} m)"
    );
}

/// Angle between two directions regardless of sign, rad.
fn axis_angle_rad(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.normalize().dot(&b.normalize()).abs().min(1.0).acos()
}
