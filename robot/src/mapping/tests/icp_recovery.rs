//! ICP recovers known rigid motions: noise-free copies, ray-cast scans from two poses,
//! range noise, and 30 % outliers.

use nalgebra::{Isometry3, Point3};

use super::scenes::{corridor_points, corridor_scan, room_points};
use super::{
    XorShift64, assert_pose_near, planar_pose, pose, pose_error, transformed, with_outliers,
    with_range_noise,
};
use crate::mapping::{
    Dof, IcpConfig, IcpResult, Metric, OutlierRejection, RangeNoise, register_icp,
};

/// The corridor motion of the tests: 0.12 m, -0.05 m, 4 deg yaw.
fn corridor_motion() -> Isometry3<f64> {
    planar_pose(0.12, -0.05, 4.0)
}

/// The room motion of the tests: (0.08, -0.05, 0.03) m, roll 2, pitch -1.5, yaw 4 deg.
fn room_motion() -> Isometry3<f64> {
    pose(0.08, -0.05, 0.03, 2.0, -1.5, 4.0)
}

/// Registers `source_m` onto `target_m` from the identity guess, printing the diagnostics
/// and the error against `expected`.
fn register(
    source_m: &[Point3<f64>],
    target_m: &[Point3<f64>],
    expected: &Isometry3<f64>,
    config: &IcpConfig,
    what: &str,
) -> IcpResult {
    let result = register_icp(source_m, target_m, &Isometry3::identity(), config)
        .unwrap_or_else(|err| panic!("{what}: {err}"));
    let (error_m, error_deg) = pose_error(&result.target_from_source, expected);
    println!(
        "{what}: {} source, {} target points: {} iterations, converged {}, rms {:.3e} m, \
         {} correspondences ({:.3} inliers), error {error_m:.3e} m, {error_deg:.3e} deg",
        source_m.len(),
        target_m.len(),
        result.iterations,
        result.converged,
        result.rms_m,
        result.correspondences,
        result.inlier_ratio
    );
    result
}

/// The two ray-cast corridor scans 0.13 m and 4 deg apart and `target_from_source`.
fn ray_cast_pair() -> (Vec<Point3<f64>>, Vec<Point3<f64>>, Isometry3<f64>) {
    let world_from_first = planar_pose(-0.5, 0.05, 2.0);
    let world_from_second = world_from_first * corridor_motion().inverse();
    let first_from_second = world_from_first.inverse() * world_from_second;
    (
        corridor_scan(&world_from_second),
        corridor_scan(&world_from_first),
        first_from_second,
    )
}

#[test]
fn planar_icp_recovers_the_corridor_motion_from_a_noise_free_copy() {
    let target_m = corridor_points(0.2, 0.025);
    assert!(
        (550..=700).contains(&target_m.len()),
        "{} points",
        target_m.len()
    );
    let motion = corridor_motion();
    let source_m = transformed(&target_m, &motion.inverse());
    let result = register(
        &source_m,
        &target_m,
        &motion,
        &IcpConfig::default(),
        "planar copy",
    );
    assert!(
        result.converged,
        "not converged after {} iterations",
        result.iterations
    );
    assert_pose_near(
        &result.target_from_source,
        &motion,
        1e-3,
        0.05,
        "planar copy",
    );
    assert!(result.rms_m < 1e-4, "rms {:.3e} m", result.rms_m);
    assert!(
        result.inlier_ratio > 0.95,
        "inlier ratio {}",
        result.inlier_ratio
    );
}

#[test]
fn full6_icp_recovers_a_3d_motion_of_a_room_from_a_noise_free_copy() {
    let target_m = room_points(0.2);
    let motion = room_motion();
    let source_m = transformed(&target_m, &motion.inverse());
    for metric in [Metric::default(), Metric::PointToPoint] {
        let config = IcpConfig {
            dof: Dof::Full6,
            metric,
            ..IcpConfig::default()
        };
        let what = format!("full6 room copy, {metric:?}");
        let result = register(&source_m, &target_m, &motion, &config, &what);
        assert!(result.converged, "{what}: not converged");
        assert_pose_near(&result.target_from_source, &motion, 1e-3, 0.05, &what);
    }
}

#[test]
fn planar_icp_keeps_the_guess_z_roll_and_pitch() {
    let target_m = corridor_points(0.0, 0.025);
    let guess = pose(0.0, 0.0, 0.25, 0.0, 0.0, 0.0);
    let motion = pose(0.12, -0.05, 0.25, 0.0, 0.0, 4.0);
    let source_m = transformed(&target_m, &motion.inverse());
    for metric in [Metric::default(), Metric::PointToPoint] {
        let config = IcpConfig {
            metric,
            ..IcpConfig::default()
        };
        let result = register_icp(&source_m, &target_m, &guess, &config)
            .unwrap_or_else(|err| panic!("{metric:?}: {err}"));
        let z_m = result.target_from_source.translation.z;
        assert!(
            (z_m - 0.25).abs() < 1e-12,
            "{metric:?}: z changed to {z_m} m"
        );
        let (roll_rad, pitch_rad, _) = result.target_from_source.rotation.euler_angles();
        assert!(
            roll_rad.abs() < 1e-12 && pitch_rad.abs() < 1e-12,
            "{metric:?}: roll {roll_rad:e}, pitch {pitch_rad:e} rad"
        );
    }
}

#[test]
fn planar_icp_registers_two_ray_cast_corridor_scans() {
    // Different beams hit different wall points, and the boxes shadow different stretches.
    let (source_m, target_m, expected) = ray_cast_pair();
    let result = register(
        &source_m,
        &target_m,
        &expected,
        &IcpConfig::default(),
        "ray-cast",
    );
    assert!(
        result.converged,
        "not converged after {} iterations",
        result.iterations
    );
    assert_pose_near(
        &result.target_from_source,
        &expected,
        2e-3,
        0.05,
        "ray-cast",
    );
}

#[test]
fn planar_icp_registers_ray_cast_scans_with_one_centimetre_range_noise() {
    // The position along the corridor rests on the few dozen returns from box faces across
    // it: with 1 cm noise per return its spread is a few mm (measured over seeds 1-10:
    // median 2.2 mm, worst 9 mm). Noise can keep the last steps above the tolerances in
    // some runs: `converged` may be false with a good pose, so it is not asserted.
    let (source_m, target_m, expected) = ray_cast_pair();
    let mut errors_m = Vec::new();
    for seed in 1..=10 {
        let mut rng = XorShift64::new(seed);
        let noisy_source_m = with_range_noise(&source_m, 0.01, &mut rng);
        let noisy_target_m = with_range_noise(&target_m, 0.01, &mut rng);
        let what = format!("ray-cast, 1 cm noise, seed {seed}");
        // The registration told the noise these scans have: 1 cm at every range.
        let config = IcpConfig {
            range_noise: RangeNoise {
                repeatability_m: 0.01,
                floor_m: 1e-4,
                fraction: 0.0,
            },
            ..IcpConfig::default()
        };
        let result = register(&noisy_source_m, &noisy_target_m, &expected, &config, &what);
        assert_pose_near(&result.target_from_source, &expected, 0.012, 0.15, &what);
        errors_m.push(pose_error(&result.target_from_source, &expected).0);
    }
    errors_m.sort_by(f64::total_cmp);
    let median_m = errors_m[errors_m.len() / 2];
    assert!(
        median_m < 4e-3,
        "median error {median_m:.3e} m over {errors_m:?}"
    );
}

/// `clean_m` and its copy moved by `motion.inverse()`, each with 30 % uniform outliers in
/// its bounding box, drawn independently.
fn with_thirty_percent_outliers(
    clean_m: &[Point3<f64>],
    motion: &Isometry3<f64>,
    seed: u64,
) -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
    let mut rng = XorShift64::new(seed);
    let target_m = with_outliers(clean_m, 0.3, &mut rng);
    let source_m = with_outliers(&transformed(clean_m, &motion.inverse()), 0.3, &mut rng);
    (source_m, target_m)
}

#[test]
fn planar_icp_converges_with_thirty_percent_outliers() {
    let motion = corridor_motion();
    for seed in 1..=3 {
        let (source_m, target_m) =
            with_thirty_percent_outliers(&corridor_points(0.2, 0.025), &motion, seed);
        let what = format!("corridor, 30 % outliers, seed {seed}");
        let result = register(&source_m, &target_m, &motion, &IcpConfig::default(), &what);
        assert!(result.converged, "{what}: not converged");
        assert_pose_near(&result.target_from_source, &motion, 5e-3, 0.2, &what);
    }
}

#[test]
fn full6_icp_converges_with_thirty_percent_outliers_with_each_rejection() {
    let motion = room_motion();
    let rejections = [
        OutlierRejection::None,
        OutlierRejection::Trimmed { keep_fraction: 0.9 },
        OutlierRejection::MedianMultiple { factor: 3.0 },
    ];
    for seed in 1..=2 {
        let (source_m, target_m) = with_thirty_percent_outliers(&room_points(0.2), &motion, seed);
        for outlier_rejection in rejections {
            let config = IcpConfig {
                dof: Dof::Full6,
                outlier_rejection,
                ..IcpConfig::default()
            };
            let what = format!("room, 30 % outliers, seed {seed}, {outlier_rejection:?}");
            let result = register(&source_m, &target_m, &motion, &config, &what);
            assert!(result.converged, "{what}: not converged");
            assert_pose_near(&result.target_from_source, &motion, 5e-3, 0.2, &what);
        }
    }
}

#[test]
fn point_to_point_stalls_along_the_corridor_where_point_to_plane_does_not() {
    // Why point-to-plane is the default: a wall point sliding along the wall keeps finding
    // a near partner, so only the few points on box faces pull along the corridor, and a
    // shift by a whole number of return spacings is a fixed point (a noise-free copy of
    // the synthetic corridor, 25 mm spacing, 0.12 m shift, stops 74 mm short).
    let (source_m, target_m, expected) = ray_cast_pair();
    let point_to_point = IcpConfig {
        metric: Metric::PointToPoint,
        ..IcpConfig::default()
    };
    let stalled = register(
        &source_m,
        &target_m,
        &expected,
        &point_to_point,
        "point-to-point",
    );
    let (stalled_m, _) = pose_error(&stalled.target_from_source, &expected);
    let result = register(
        &source_m,
        &target_m,
        &expected,
        &IcpConfig::default(),
        "default",
    );
    let (error_m, _) = pose_error(&result.target_from_source, &expected);
    assert!(
        stalled_m > 0.02 && error_m < 0.1 * stalled_m,
        "point-to-point {stalled_m:.3e} m, point-to-plane {error_m:.3e} m"
    );
}

#[test]
fn registration_is_deterministic() {
    let (source_m, target_m) =
        with_thirty_percent_outliers(&corridor_points(0.2, 0.025), &corridor_motion(), 11);
    let config = IcpConfig::default();
    let first = register_icp(&source_m, &target_m, &Isometry3::identity(), &config);
    let second = register_icp(&source_m, &target_m, &Isometry3::identity(), &config);
    assert_eq!(first, second);
}
