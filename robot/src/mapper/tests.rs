//! The mapper on synthetic scans of a closed room with a box in it: which model each
//! method uses, that ICP removes an odometry error, and that a diverging registration is
//! rejected with the odometry pose kept.

use nalgebra::{Isometry3, Point2, Point3, Translation3, UnitQuaternion, Vector3};

use super::*;
use crate::devices::{LaserScan, ScanGeometry};
use crate::kinematics::ArmJoints;
use crate::mapping::{InterpolatedModel, ModelScan, PlacedScan};
use crate::sensing::{RecordedScan, ScanTarget, TiltEstimate};
use crate::time::Timestamp;

/// Wall segments of a 6 m x 3 m room with a 0.6 m x 0.4 m box against one wall, m.
fn room() -> Vec<(Point2<f64>, Point2<f64>)> {
    let corners = [(-2.0, -1.5), (4.0, -1.5), (4.0, 1.5), (-2.0, 1.5)];
    let mut walls: Vec<(Point2<f64>, Point2<f64>)> = (0..4)
        .map(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % 4]);
            (Point2::new(a.0, a.1), Point2::new(b.0, b.1))
        })
        .collect();
    let b = [(1.0, 1.5), (1.0, 1.1), (1.6, 1.1), (1.6, 1.5)];
    for i in 0..3 {
        walls.push((
            Point2::new(b[i].0, b[i].1),
            Point2::new(b[i + 1].0, b[i + 1].1),
        ));
    }
    walls
}

/// A level scan from the laser at (x, y, yaw): ranges in mm by ray-segment intersection.
fn scan_from(x_m: f64, y_m: f64, yaw_rad: f64) -> LaserScan {
    let geometry = ScanGeometry::URG_04LX;
    let walls = room();
    let ranges_mm = (geometry.first_step..=geometry.last_step)
        .map(|step| {
            let angle = yaw_rad + geometry.angle_rad(step);
            let (dx, dy) = (angle.cos(), angle.sin());
            let nearest = walls
                .iter()
                .filter_map(|(a, b)| {
                    let (ex, ey) = (b.x - a.x, b.y - a.y);
                    let denominator = dx * ey - dy * ex;
                    if denominator.abs() < 1e-12 {
                        return None;
                    }
                    let (wx, wy) = (a.x - x_m, a.y - y_m);
                    let t = (wx * ey - wy * ex) / denominator;
                    let s = (wx * dy - wy * dx) / denominator;
                    (t > 0.0 && (0.0..=1.0).contains(&s)).then_some(t)
                })
                .fold(f64::INFINITY, f64::min);
            if nearest < 5.6 {
                (nearest * 1000.0).round() as u16
            } else {
                0
            }
        })
        .collect();
    LaserScan {
        stamp: Timestamp::ZERO,
        geometry,
        ranges_mm,
        device_stamp_ms: None,
    }
}

/// A scan taken with base_link truly at (x, y, yaw) and the laser `height_m` above it,
/// recorded with its odometry pose off by `odometry_error` (x, y m, yaw deg).
fn recorded(
    index: u32,
    truth: (f64, f64, f64),
    height_m: f64,
    odometry_error: (f64, f64, f64),
) -> RecordedScan {
    let (x, y, yaw_deg) = truth;
    let (ex, ey, eyaw_deg) = odometry_error;
    let yaw = yaw_deg.to_radians();
    RecordedScan {
        index,
        sweep: 0,
        target: ScanTarget::Height {
            above_top_m: height_m,
        },
        scan: scan_from(x, y, yaw),
        joints: ArmJoints::default(),
        tilt: TiltEstimate::default(),
        base_from_laser: Isometry3::translation(0.0, 0.0, height_m),
        map_from_base: Isometry3::from_parts(
            Translation3::new(x + ex, y + ey, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, (yaw_deg + eyaw_deg).to_radians()),
        ),
        range_offset_m: 0.0,
        motion: crate::sensing::ScanMotion::default(),
    }
}

/// The mapper with a prior as loose as these tests' odometry errors (3-5 cm and 1-1.5 deg
/// over 0.4 m, or 0.2 m), so that the scene decides.
fn loose_prior() -> MapperConfig {
    MapperConfig {
        odometry_noise: OdometryNoise {
            along_per_m: 0.5,
            across_per_m: 0.5,
            yaw_deg_per_m: 5.0,
            ..OdometryNoise::default()
        },
        ..MapperConfig::default()
    }
}

fn position_error_m(scan: &MappedScan, truth: (f64, f64)) -> f64 {
    (scan.map_from_base.translation.vector - Vector3::new(truth.0, truth.1, 0.0)).norm()
}

#[test]
fn each_method_picks_its_model_and_icp_removes_the_odometry_error() {
    // Heights 0.2, 0.4, then 0.3: the second has no earlier scan above it (no bracket:
    // the nearest-height scan is the model), the third lies between them (interpolated).
    let scans = [
        recorded(0, (0.0, 0.0, 0.0), 0.2, (0.0, 0.0, 0.0)),
        recorded(1, (0.4, 0.0, 0.0), 0.4, (0.03, -0.02, 1.0)),
        recorded(2, (0.8, 0.0, 0.0), 0.3, (0.05, 0.03, -1.5)),
    ];
    let config = loose_prior();
    let odometry = map_scans(&scans, MappingMethod::Odometry, &config);
    assert!(
        odometry
            .scans
            .iter()
            .all(|s| s.outcome == ScanOutcome::Odometry)
    );
    let odometry_error_m = position_error_m(&odometry.scans[2], (0.8, 0.0));

    let nearest = map_scans(&scans, MappingMethod::IcpNearest, &config);
    let interpolated = map_scans(&scans, MappingMethod::IcpInterpolated, &config);
    let model = |map: &MapResult, i: usize| match &map.scans[i].outcome {
        ScanOutcome::Registered(registration) => Some(registration.model),
        other => panic!("scan {i} of {:?} not registered: {other:?}", map.method),
    };
    assert_eq!(model(&nearest, 1), Some(ModelUsed::Nearest { scan: 0 }));
    assert_eq!(
        model(&interpolated, 1),
        Some(ModelUsed::NoBracket { scan: 0 })
    );
    match model(&interpolated, 2) {
        Some(ModelUsed::Interpolated {
            lower: 0,
            upper: 1,
            r,
        }) => {
            assert!((r - 0.5).abs() < 1e-3, "r = {r}");
        }
        other => panic!("scan 2 should be interpolated between 0 and 1: {other:?}"),
    }
    for map in [&nearest, &interpolated] {
        assert_eq!((map.registered_scans(), map.rejected_scans()), (2, 0));
        assert_eq!(
            map.cloud.len(),
            odometry.cloud.len(),
            "every valid beam is in the map"
        );
    }
    let nearest_error_m = position_error_m(&nearest.scans[2], (0.8, 0.0));
    let interpolated_error_m = position_error_m(&interpolated.scans[2], (0.8, 0.0));
    println!(
        "scan 2 position error: odometry {:.1} mm, ICP nearest {:.2} mm, ICP interpolated {:.1} mm",
        odometry_error_m * 1e3,
        nearest_error_m * 1e3,
        interpolated_error_m * 1e3
    );
    for (what, error_m) in [
        ("nearest", nearest_error_m),
        ("interpolated", interpolated_error_m),
    ] {
        assert!(
            error_m < 0.005 && error_m < odometry_error_m / 5.0,
            "ICP {what}: {error_m} m"
        );
    }
}

#[test]
fn a_registration_past_the_jump_bound_is_rejected_and_the_odometry_pose_kept() {
    let scans = [
        recorded(0, (0.0, 0.0, 0.0), 0.2, (0.0, 0.0, 0.0)),
        // 0.2 m of odometry error: within the ICP's capture range, beyond a 0.1 m jump bound.
        recorded(1, (0.4, 0.0, 0.0), 0.2, (0.2, 0.0, 0.0)),
    ];
    let config = MapperConfig {
        max_jump_m: 0.1,
        ..loose_prior()
    };
    let map = map_scans(&scans, MappingMethod::IcpNearest, &config);
    match &map.scans[1].outcome {
        ScanOutcome::Rejected {
            rejection:
                Rejection::JumpTooLarge {
                    correction_m,
                    max_jump_m,
                    ..
                },
        } => assert!(
            correction_m > max_jump_m,
            "{correction_m} m against {max_jump_m} m"
        ),
        other => panic!("expected a rejection: {other:?}"),
    }
    assert_eq!(map.rejected_scans(), 1);
    assert_eq!(
        map.scans[1].map_from_base, scans[1].map_from_base,
        "the odometry pose is kept"
    );
}

#[test]
fn in_a_bare_corridor_the_prior_holds_the_length_and_the_walls_fix_the_rest() {
    // Two parallel walls and nothing across them: the scene fixes the position across
    // and the heading, not the position along. With the prior the scan is registered
    // (not refused as unconstrained) and the outcome says which directions the scene
    // fixed.
    let wall = |y: f64| (0..=600).map(move |i| Point3::new(-3.0 + f64::from(i) * 0.01, y, 0.0));
    let model: Vec<Point3<f64>> = wall(1.0).chain(wall(-1.0)).collect();
    // The scan: the same walls seen from 2 cm to the side and 0.5 deg turned.
    let truth = Isometry3::from_parts(
        Translation3::new(0.0, 0.02, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5f64.to_radians()),
    );
    let source: Vec<Point3<f64>> = model.iter().map(|p| truth * p).collect();
    let prior = registration::ScanPrior {
        sensor_m: Point3::origin(),
        heading: Vector3::x(),
        covariance: Some(
            OdometryNoise::default().covariance_between(
                &Isometry3::translation(-0.4, 0.0, 0.0),
                &Isometry3::identity(),
                crate::mapping::Dof::Planar,
            ) * 25.0,
        ),
    };
    let config = MapperConfig::default();
    let used = ModelUsed::Nearest { scan: 0 };
    let accepted = registration::register(&source, &model, used, &prior, &config)
        .unwrap_or_else(|rejection| panic!("{rejection}"));
    let share = accepted
        .registration
        .scene_share
        .unwrap_or_else(|| panic!("no share"));
    println!("scene share {share:?}");
    assert!(share.along < 0.05, "along {share:?}");
    // Each wall's readings share one bias (the sensor's accuracy), so the walls fix the
    // position across to about a centimetre, comparable to this prior; the heading they
    // fix far better than the prior.
    assert!(share.across > 0.2 && share.yaw > 0.9, "{share:?}");
    // The combined answer takes each direction from the scene by its share: the length
    // stays, the heading is removed, the 20 mm across are removed by the across share.
    let corrected = accepted.correction * truth;
    let (x, y) = (corrected.translation.x, corrected.translation.y);
    let expected_y = (1.0 - share.across) * 0.02;
    let yaw_deg = corrected.rotation.angle().to_degrees();
    assert!(
        x.abs() < 1e-3 && (y - expected_y).abs() < 2e-3 && yaw_deg < 0.05,
        "corrected scan origin at ({x}, {y}) m (expected y {expected_y}), {yaw_deg} deg"
    );
}

#[test]
fn a_scan_taken_where_the_last_one_was_still_has_a_prior() {
    // The robot stood still between two scans (at two heights): the odometry moved it by
    // nothing, and its prior is the encoders' resolution, not a singular matrix that
    // would leave the registration without prior and without the prior's gate.
    let scans = [
        recorded(0, (0.0, 0.0, 0.0), 0.2, (0.0, 0.0, 0.0)),
        recorded(1, (0.0, 0.0, 0.0), 0.3, (0.0, 0.0, 0.0)),
    ];
    for method in [MappingMethod::IcpNearest, MappingMethod::IcpLocalMap] {
        let map = map_scans(&scans, method, &MapperConfig::default());
        let ScanOutcome::Registered(registration) = &map.scans[1].outcome else {
            panic!("{method}: {:?}", map.scans[1].outcome);
        };
        let chi2 = registration
            .prior_chi2
            .unwrap_or_else(|| panic!("{method}: registered without a prior"));
        println!(
            "{method}: prior chi2 {chi2:.3}, {:?}",
            registration.scene_share
        );
        assert!(chi2 < 16.27, "{method}: chi2 {chi2}");
        let error_m = position_error_m(&map.scans[1], (0.0, 0.0));
        assert!(error_m < 0.001, "{method}: {error_m} m");
    }
}

#[test]
fn the_incremental_mapper_places_each_scan_as_the_batch_does() {
    let scans = [
        recorded(0, (0.0, 0.0, 0.0), 0.2, (0.0, 0.0, 0.0)),
        recorded(1, (0.4, 0.0, 0.0), 0.4, (0.03, -0.02, 1.0)),
        recorded(2, (0.8, 0.0, 0.0), 0.3, (0.05, 0.03, -1.5)),
    ];
    let config = loose_prior();
    for method in MappingMethod::ALL {
        let batch = map_scans(&scans, method, &config);
        let mut mapper = Mapper::new(method, config);
        let mut online: Vec<MappedScan> = Vec::new();
        let mut points = 0;
        for scan in &scans {
            let added = mapper.add_scan(scan);
            // icp_pose_graph moves earlier scans as later ones come; the others never do.
            assert_eq!(
                added.revised.is_empty(),
                method != MappingMethod::IcpPoseGraph || online.is_empty(),
                "{method}: scan {} revised {:?}",
                scan.index,
                added.revised
            );
            for revised in added.revised {
                let earlier = online.iter_mut().find(|s| s.index == revised.index);
                *earlier.unwrap_or_else(|| panic!("{method}: revised an unknown scan")) = revised;
            }
            online.push(added.scan);
            points += added.points.len();
        }
        assert_eq!(online, batch.scans, "{method}");
        assert_eq!(points, batch.cloud.len(), "{method}: every point");
        assert_eq!(mapper.len(), scans.len());
    }
}

#[test]
fn the_first_scan_is_told_from_a_model_that_could_not_be_built() {
    let mut broken = recorded(1, (0.4, 0.0, 0.0), 0.4, (0.0, 0.0, 0.0));
    broken.base_from_laser = Isometry3::translation(0.0, 0.0, f64::NAN);
    let later = recorded(2, (0.8, 0.0, 0.0), 0.3, (0.0, 0.0, 0.0));
    let mut mapper = Mapper::new(MappingMethod::IcpInterpolated, MapperConfig::default());
    let first = mapper.add_scan(&recorded(0, (0.0, 0.0, 0.0), 0.2, (0.0, 0.0, 0.0)));
    assert_eq!(first.scan.outcome, ScanOutcome::FirstScan);
    // A scan whose height is not a number cannot be bracketed: no model, and why.
    let failed = mapper.add_scan(&broken);
    match &failed.scan.outcome {
        ScanOutcome::ModelFailed {
            error: ModelError::Bracket(_),
        } => {}
        other => panic!("expected a model failure from the NaN height: {other:?}"),
    }
    // The broken scan is not kept as a model: the next one registers against the first.
    let next = mapper.add_scan(&later);
    assert!(
        matches!(next.scan.outcome, ScanOutcome::Registered(_)),
        "{:?}",
        next.scan.outcome
    );
    assert_eq!(mapper.len(), 2, "the first and the last scan are models");
    let odometry = Mapper::new(MappingMethod::Odometry, MapperConfig::default())
        .add_scan(&later)
        .scan
        .outcome;
    assert_eq!(odometry, ScanOutcome::Odometry);
}

/// The lift case's scan without a prior: its sensor at the prior, 0.25 m above
/// (0.84, -0.03).
const LIFT_CASE_SENSOR: registration::ScanPrior = registration::ScanPrior {
    sensor_m: Point3::new(0.84, -0.03, 0.25),
    heading: Vector3::new(1.0, 0.0, 0.0),
    covariance: None,
};

/// The two earlier scans of the interpolated model, placed where they were taken (at 0.1
/// and 0.3 m, the robot 0.4 m apart, flat sensors), and the current scan's points at
/// 0.25 m from a prior off by (40 mm, -30 mm, 1.5 deg).
fn lift_case() -> (PlacedScan, PlacedScan, Vec<Point3<f64>>) {
    let placed = |x: f64, height_m: f64| {
        let scan = recorded(0, (x, 0.0, 0.0), height_m, (0.0, 0.0, 0.0));
        PlacedScan {
            world_from_base: scan.map_from_base,
            base_from_laser: scan.base_from_laser,
            height_m,
            points_in_laser_m: scan.laser_points().map(|(_, p)| p).collect(),
        }
    };
    let current = recorded(2, (0.8, 0.0, 0.0), 0.25, (0.04, -0.03, 1.5));
    let prior_laser = current.map_from_laser();
    let source = current
        .laser_points()
        .map(|(_, p)| prior_laser * p)
        .collect();
    (placed(0.0, 0.1), placed(0.4, 0.3), source)
}

#[test]
fn with_levelled_pairing_lifting_the_model_changes_no_pair() {
    // The interpolated model (r = 0.75: the upper scan lowered to 0.25 m) against the
    // nearest-height scan (the upper one, at 0.3 m) as it is: levelled, the two are the
    // same point set, so the registrations are identical to the last bit.
    let (lower, upper, source) = lift_case();
    let lifted = ModelScan::interpolate(&lower, &upper, 0.25, InterpolatedModel::ArmPose)
        .unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(lifted.side, crate::mapping::ModelSide::Upper);
    let config = MapperConfig::default();
    assert!(config.level_scans);
    let used = ModelUsed::Nearest { scan: 1 };
    let nearest = registration::register(
        &source,
        &upper.points_in_world_m(),
        used,
        &LIFT_CASE_SENSOR,
        &config,
    )
    .unwrap_or_else(|rejection| panic!("{rejection:?}"));
    let lifted = registration::register(
        &source,
        &lifted.points_in_world_m,
        used,
        &LIFT_CASE_SENSOR,
        &config,
    )
    .unwrap_or_else(|rejection| panic!("{rejection:?}"));
    let (nearest_fit, nearest_correction) = (nearest.registration, nearest.correction);
    let (lifted_fit, lifted_correction) = (lifted.registration, lifted.correction);
    assert_eq!(nearest_fit, lifted_fit);
    assert_eq!(nearest_correction, lifted_correction);
}

#[test]
fn pairing_in_3d_the_lift_decides_which_points_pair() {
    // Pairing in 3-d, the unlifted model lies 50 mm above the scan and the correspondence
    // gate shrinks from 0.3 to 0.05 m: its pairs are lost, while the lifted model, at the
    // scan's own height, pairs nearly every point.
    let (lower, upper, source) = lift_case();
    let lifted = ModelScan::interpolate(&lower, &upper, 0.25, InterpolatedModel::ArmPose)
        .unwrap_or_else(|err| panic!("{err}"));
    let config = MapperConfig {
        level_scans: false,
        ..MapperConfig::default()
    };
    let used = ModelUsed::Nearest { scan: 1 };
    let lifted_result = registration::register(
        &source,
        &lifted.points_in_world_m,
        used,
        &LIFT_CASE_SENSOR,
        &config,
    );
    let lifted = lifted_result.unwrap_or_else(|rejection| panic!("{rejection:?}"));
    let (lifted_fit, lifted_correction) = (lifted.registration, lifted.correction);
    // The unlifted model, 50 mm above: once the gate has shrunk to 50 mm no point pairs.
    let unlifted = registration::register(
        &source,
        &upper.points_in_world_m(),
        used,
        &LIFT_CASE_SENSOR,
        &config,
    );
    assert!(
        matches!(
            unlifted,
            Err(Rejection::RegistrationFailed {
                error: crate::mapping::IcpError::TooFewCorrespondences { found: 0, .. },
            })
        ),
        "{unlifted:?}"
    );
    assert!(lifted_fit.inlier_ratio > 0.9, "{lifted_fit:?}");
    // The lifted model removes the prior's error: within 5 mm of the truth.
    let truth = recorded(2, (0.8, 0.0, 0.0), 0.25, (0.0, 0.0, 0.0)).map_from_base;
    let prior = recorded(2, (0.8, 0.0, 0.0), 0.25, (0.04, -0.03, 1.5)).map_from_base;
    let corrected = lifted_correction * prior;
    let error_m = (corrected.translation.vector - truth.translation.vector).norm();
    assert!(error_m < 0.005, "lifted: {error_m:.4} m from the truth");
}

#[test]
fn the_world_pose_reading_also_moves_the_model_by_a_share_of_the_travel() {
    // The robot moved 0.4 m between the two scans: interpolating the sensor's world pose
    // at r = 0.75 moves the chosen (upper) scan's points back by 0.25 x 0.4 m along the
    // travel, where the arm reading only lowers them.
    let (lower, upper, _) = lift_case();
    let arm = ModelScan::interpolate(&lower, &upper, 0.25, InterpolatedModel::ArmPose)
        .unwrap_or_else(|err| panic!("{err}"));
    let world = ModelScan::interpolate(&lower, &upper, 0.25, InterpolatedModel::WorldPose)
        .unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(arm.points_in_world_m.len(), world.points_in_world_m.len());
    for (a, w) in arm.points_in_world_m.iter().zip(&world.points_in_world_m) {
        let shift = w - a;
        assert!(
            (shift - Vector3::new(-0.1, 0.0, 0.0)).norm() < 1e-9,
            "world - arm reading: {shift:?}"
        );
    }
}

#[test]
fn the_pose_graph_ties_each_scan_to_the_earlier_ones_and_removes_the_odometry_error() {
    let scans = [
        recorded(0, (0.0, 0.0, 0.0), 0.2, (0.0, 0.0, 0.0)),
        recorded(1, (0.4, 0.0, 0.0), 0.4, (0.03, -0.02, 1.0)),
        recorded(2, (0.8, 0.0, 0.0), 0.3, (0.05, 0.03, -1.5)),
        recorded(3, (1.2, 0.0, 0.0), 0.25, (0.02, 0.04, 0.5)),
    ];
    let config = loose_prior();
    let odometry = map_scans(&scans, MappingMethod::Odometry, &config);
    let graph = map_scans(&scans, MappingMethod::IcpPoseGraph, &config);
    for (i, scan) in graph.scans.iter().enumerate().skip(1) {
        let ScanOutcome::Registered(registration) = &scan.outcome else {
            panic!("scan {i}: {:?}", scan.outcome);
        };
        // Tied to every earlier scan (up to four), none dropped.
        let ties = u32::try_from(i).unwrap_or(u32::MAX);
        assert_eq!(
            registration.model,
            ModelUsed::PoseGraph {
                first: 0,
                last: ties - 1,
                ties,
                dropped: 0
            }
        );
        assert!(registration.travel_angle_deg.is_some());
    }
    for (i, truth_x) in [(1, 0.4), (2, 0.8), (3, 1.2)] {
        let error_m = position_error_m(&graph.scans[i], (truth_x, 0.0));
        let odometry_m = position_error_m(&odometry.scans[i], (truth_x, 0.0));
        println!(
            "scan {i}: odometry {:.1} mm, pose graph {:.2} mm",
            odometry_m * 1e3,
            error_m * 1e3
        );
        assert!(
            error_m < 0.005 && error_m < odometry_m / 5.0,
            "scan {i}: {error_m} m"
        );
    }
    assert_eq!(graph.cloud.len(), odometry.cloud.len(), "every valid beam");
}
