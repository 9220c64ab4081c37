//! Total-least-squares plane fit: recovery with and without noise, and the inputs it refuses.

use nalgebra::{Point3, Unit, Vector3};

use super::{XorShift64, axis_angle_rad, face, noisy, sample_face, unit};
use crate::evaluation::{FitError, Plane, PlaneFitConfig, fit_plane, fit_plane_with};

/// A tilted 1 m x 0.8 m patch far from the origin, sampled every 2 cm, and its plane.
fn tilted_patch() -> (Vec<Point3<f64>>, Plane) {
    let normal = unit(0.2, -0.3, 1.0);
    let u_axis = Unit::new_normalize(Vector3::y().cross(&normal));
    let center_m = Point3::new(12.5, -20.0, 3.7);
    let patch = face("patch", center_m, normal, u_axis, 0.5, 0.4);
    (sample_face(&patch, 0.02), Plane::through(&center_m, normal))
}

#[test]
fn noise_free_points_give_their_plane_within_1e_9() {
    let (points_m, truth) = tilted_patch();
    let fit = fit_plane(&points_m).unwrap_or_else(|err| panic!("{err}"));
    let plane = fit.plane.oriented_like(&truth.normal);
    let angle_rad = axis_angle_rad(&plane.normal, &truth.normal);
    let offset_error_m = (plane.offset_m - truth.offset_m).abs();
    assert!(angle_rad < 1e-9, "normal off by {angle_rad:e} rad");
    assert!(offset_error_m < 1e-9, "offset off by {offset_error_m:e} m");
    assert!(fit.rms_m < 1e-9 && fit.max_residual_m < 1e-9, "{fit:?}");
    assert_eq!(fit.count, points_m.len());
    // A 1.0 x 0.8 m rectangle: variances (1/12) 1.0^2 and (1/12) 0.8^2, ratio 0.64.
    assert!(
        (fit.aspect_ratio - 0.64).abs() < 0.01,
        "aspect {}",
        fit.aspect_ratio
    );
    assert!(
        fit.thickness_ratio < 1e-15,
        "thickness {}",
        fit.thickness_ratio
    );
}

#[test]
fn five_mm_noise_gives_normal_within_1_mrad_and_plane_within_half_mm() {
    let (points_m, truth) = tilted_patch();
    let sigma_m = 0.005;
    let points_m = noisy(&points_m, sigma_m, &mut XorShift64::new(7));
    let fit = fit_plane(&points_m).unwrap_or_else(|err| panic!("{err}"));
    let angle_rad = axis_angle_rad(&fit.plane.normal, &truth.normal);
    // Expected ~ sigma / (sqrt(N) * spread) = 0.005 / (51 * 0.26) = 0.4 mrad; offset ~ 0.1 mm.
    let center_error_m = fit.plane.distance_m(&Point3::new(12.5, -20.0, 3.7)).abs();
    assert!(angle_rad < 1e-3, "normal off by {angle_rad:e} rad");
    assert!(
        center_error_m < 5e-4,
        "plane {center_error_m:e} m from the true centre"
    );
    assert!(
        (fit.rms_m / sigma_m - 1.0).abs() < 0.1,
        "rms {:.4} mm for sigma {} mm",
        fit.rms_m * 1e3,
        sigma_m * 1e3
    );
}

#[test]
fn collinear_points_are_degenerate() {
    let points_m: Vec<Point3<f64>> = (0..50)
        .map(|i| Point3::new(1.0, 2.0, 3.0) + Vector3::new(0.3, -0.1, 0.7) * f64::from(i))
        .collect();
    match fit_plane(&points_m) {
        Err(FitError::Degenerate {
            count,
            aspect_ratio,
            ..
        }) => {
            assert_eq!(count, 50);
            assert!(aspect_ratio < 1e-12, "aspect {aspect_ratio:e}");
        }
        other => panic!("expected Degenerate, got {other:?}"),
    }
    let coincident = vec![Point3::new(4.0, 5.0, 6.0); 10];
    assert!(matches!(
        fit_plane(&coincident),
        Err(FitError::Degenerate { .. })
    ));
}

#[test]
fn too_few_points_name_the_count_and_the_minimum() {
    let two = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)];
    assert_eq!(
        fit_plane(&two),
        Err(FitError::TooFewPoints {
            count: 2,
            needed: 3
        })
    );
    assert!(matches!(
        fit_plane(&[]),
        Err(FitError::TooFewPoints {
            count: 0,
            needed: 3
        })
    ));
    let (points_m, _) = tilted_patch();
    let config = PlaneFitConfig {
        min_points: 5000,
        ..PlaneFitConfig::default()
    };
    let err = fit_plane_with(&points_m, &config).err();
    assert_eq!(
        err,
        Some(FitError::TooFewPoints {
            count: points_m.len(),
            needed: 5000
        })
    );
}

#[test]
fn non_finite_and_overflowing_points_are_refused() {
    let (mut points_m, _) = tilted_patch();
    points_m[17].y = f64::NAN;
    let err = fit_plane(&points_m).err();
    assert!(
        matches!(err, Some(FitError::NonFinite { index: 17, .. })),
        "{err:?}"
    );
    let huge = [
        Point3::new(1e300, 0.0, 0.0),
        Point3::new(-1e300, 1e300, 0.0),
        Point3::new(0.0, -1e300, 1.0),
    ];
    assert_eq!(
        fit_plane(&huge).err(),
        Some(FitError::OutOfRange { count: 3 })
    );
}

#[test]
fn invalid_aspect_limit_is_a_config_error() {
    let (points_m, _) = tilted_patch();
    let config = PlaneFitConfig {
        min_aspect_ratio: f64::NAN,
        ..PlaneFitConfig::default()
    };
    let err = fit_plane_with(&points_m, &config).err();
    assert!(
        matches!(&err, Some(FitError::InvalidConfig(c)) if c.field == "min_aspect_ratio"),
        "{err:?}"
    );
}
