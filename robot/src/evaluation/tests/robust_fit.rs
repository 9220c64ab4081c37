//! Robust plane fit: gross outliers are dropped, clean data is left alone.

use nalgebra::{Point3, Unit, Vector3};

use super::{XorShift64, axis_angle_rad, face, noisy, sample_face, unit};
use crate::evaluation::{Plane, RobustStop, fit_plane, fit_plane_robust};

/// 2601 points of a tilted 1 m x 1 m patch with 2 mm noise, and its plane.
fn inliers(rng: &mut XorShift64) -> (Vec<Point3<f64>>, Plane) {
    let normal = unit(-0.1, 0.25, 1.0);
    let u_axis = Unit::new_normalize(Vector3::x().cross(&normal));
    let center_m = Point3::new(3.0, 1.0, 0.4);
    let patch = face("patch", center_m, normal, u_axis, 0.5, 0.5);
    (
        noisy(&sample_face(&patch, 0.02), 0.002, rng),
        Plane::through(&center_m, normal),
    )
}

/// Normal error (rad) and distance of the true centre from the fitted plane (m).
fn errors(plane: &Plane, truth: &Plane) -> (f64, f64) {
    (
        axis_angle_rad(&plane.normal, &truth.normal),
        plane.distance_m(&Point3::new(3.0, 1.0, 0.4)).abs(),
    )
}

#[test]
fn twenty_percent_gross_outliers_are_dropped() {
    let mut rng = XorShift64::new(42);
    let (mut points_m, truth) = inliers(&mut rng);
    let inlier_count = points_m.len();
    // 20 % of all points: anywhere over the patch, 5..50 cm off the plane either side.
    let u_axis = Unit::new_normalize(Vector3::x().cross(&truth.normal));
    let v_axis = truth.normal.cross(&u_axis);
    let outlier_count = inlier_count / 4;
    for _ in 0..outlier_count {
        let along = u_axis.into_inner() * rng.between(-0.5, 0.5) + v_axis * rng.between(-0.5, 0.5);
        let off_m = rng.between(0.05, 0.5) * if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        points_m.push(Point3::new(3.0, 1.0, 0.4) + along + truth.normal.into_inner() * off_m);
    }
    let plain = fit_plane(&points_m).unwrap_or_else(|err| panic!("{err}"));
    let robust = fit_plane_robust(&points_m, 20, 3.0).unwrap_or_else(|err| panic!("{err}"));
    let (plain_angle_rad, plain_offset_m) = errors(&plain.plane, &truth);
    let (angle_rad, offset_m) = errors(&robust.fit.plane, &truth);
    println!(
        "plain: {plain_angle_rad:.2e} rad, {:.2} mm, rms {:.1} mm; robust: {angle_rad:.2e} rad, \
         {:.3} mm, rms {:.2} mm, {} iterations, {:?}, {} dropped",
        plain_offset_m * 1e3,
        plain.rms_m * 1e3,
        offset_m * 1e3,
        robust.fit.rms_m * 1e3,
        robust.iterations,
        robust.stop,
        robust.outlier_count()
    );
    assert!(
        plain.rms_m > 0.05,
        "the outliers must matter: plain rms {}",
        plain.rms_m
    );
    assert!(angle_rad < 5e-4, "robust normal off by {angle_rad:e} rad");
    assert!(
        offset_m < 3e-4,
        "robust plane {offset_m:e} m from the true centre"
    );
    assert!(
        robust.fit.rms_m < 0.0025,
        "robust rms {} m",
        robust.fit.rms_m
    );
    assert_eq!(robust.stop, RobustStop::Converged);
    assert!(
        robust.inliers[inlier_count..].iter().all(|&kept| !kept),
        "an outlier was kept"
    );
    // Only the inliers' own 3-sigma tail (0.3 %) may go with them.
    let lost = robust.inliers[..inlier_count]
        .iter()
        .filter(|&&kept| !kept)
        .count();
    assert!(
        lost * 100 < inlier_count,
        "{lost} of {inlier_count} inliers dropped"
    );
}

/// The inlier patch plus a ghost layer of `fraction` of all points 15 cm above it (as
/// from a reflection), and the robust fit's normal error (rad) and kept ghosts.
fn with_ghost_layer(fraction: f64) -> (f64, usize) {
    let mut rng = XorShift64::new(3);
    let (mut points_m, truth) = inliers(&mut rng);
    let inlier_count = points_m.len();
    let ghost_count = (inlier_count as f64 * fraction / (1.0 - fraction)).round() as usize;
    let u_axis = Unit::new_normalize(Vector3::x().cross(&truth.normal));
    let v_axis = truth.normal.cross(&u_axis);
    for _ in 0..ghost_count {
        let along = u_axis.into_inner() * rng.between(-0.5, 0.5) + v_axis * rng.between(-0.5, 0.5);
        let off = truth.normal.into_inner() * (0.15 + 0.002 * rng.gaussian());
        points_m.push(Point3::new(3.0, 1.0, 0.4) + along + off);
    }
    let robust = fit_plane_robust(&points_m, 20, 3.0).unwrap_or_else(|err| panic!("{err}"));
    let kept = robust.inliers[inlier_count..]
        .iter()
        .filter(|&&kept| kept)
        .count();
    let (angle_rad, offset_m) = errors(&robust.fit.plane, &truth);
    println!(
        "ghost layer {:.0} %: {kept} of {ghost_count} kept, normal {angle_rad:.1e} rad, plane \
         {:.2} mm off, {:?} after {} iterations",
        fraction * 100.0,
        offset_m * 1e3,
        robust.stop,
        robust.iterations
    );
    (offset_m, kept)
}

#[test]
fn a_ghost_layer_of_5_percent_is_dropped_but_of_20_percent_survives_the_rms_rule() {
    // The documented limit: a layer holding a fraction f of the points at distance d pulls
    // the plain fit f d towards it, leaving it (1 - f) d off against an RMS of
    // d sqrt(f (1 - f)); a 3-sigma cut removes it only while f < 10 %.
    let (offset_m, kept) = with_ghost_layer(0.05);
    assert_eq!(kept, 0, "5 % layer: {kept} ghosts kept");
    assert!(
        offset_m < 3e-4,
        "5 % layer: plane {:.3} mm off",
        offset_m * 1e3
    );
    let (offset_m, kept) = with_ghost_layer(0.20);
    assert!(
        kept > 0 && offset_m > 0.02,
        "20 % layer unexpectedly rejected: {kept} kept, {offset_m} m"
    );
}

#[test]
fn noise_free_points_are_all_kept_thanks_to_the_floor() {
    let normal = unit(0.0, 0.0, 1.0);
    let patch = face(
        "patch",
        Point3::new(0.0, 0.0, 1.0),
        normal,
        unit(1.0, 0.0, 0.0),
        0.3,
        0.2,
    );
    let points_m = sample_face(&patch, 0.01);
    let robust = fit_plane_robust(&points_m, 5, 3.0).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(robust.stop, RobustStop::Converged);
    assert_eq!((robust.iterations, robust.outlier_count()), (0, 0));
    assert!(
        (robust.threshold_m - 0.003).abs() < 1e-15,
        "threshold {}",
        robust.threshold_m
    );
}

#[test]
fn zero_iterations_is_the_plain_fit_and_says_it_stopped_early() {
    let mut rng = XorShift64::new(9);
    let (mut points_m, _) = inliers(&mut rng);
    points_m.push(Point3::new(3.0, 1.0, 5.0));
    let robust = fit_plane_robust(&points_m, 0, 3.0).unwrap_or_else(|err| panic!("{err}"));
    let plain = fit_plane(&points_m).unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(robust.fit, plain);
    assert_eq!(robust.stop, RobustStop::MaxIterations);
}

#[test]
fn bad_parameters_are_config_errors() {
    let mut rng = XorShift64::new(1);
    let (points_m, _) = inliers(&mut rng);
    for k_sigma in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = fit_plane_robust(&points_m, 5, k_sigma).err();
        assert!(
            err.as_ref()
                .is_some_and(|e| e.to_string().contains("k_sigma")),
            "k_sigma {k_sigma}: {err:?}"
        );
    }
}
