//! The error profiles: `ideal` is the exact twin; `real` errs like the paper's robot; and
//! an error source switched on alone moves the measurement by what its own calculation
//! predicts.

use crawler_robot::description::RobotDescription;
use crawler_robot::kinematics::{ArmCalibration, ArmJoints, ArmModel, PlanarPose, RobotLinkPoses};
use crawler_robot::sensing::tilt_from_specific_force;
use std::time::Duration;

use crawler_sim::SimWorld;
use crawler_sim::profile::{RobotErrors, ServoErrors, perturb_description};
use crawler_twin::formats::ScanLine;
use crawler_twin::formats::report::{ReferenceKind, SensingReport};
use crawler_twin::{ErrorSource, Experiment, NoiseMode, ProfileName};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

mod common;

const VALLEY: &str = "scenarios/valley.toml";

/// The valley without noise on the exact twin, with `sources` switched on alone: the
/// report and the scan lines.
fn valley_run(sources: &[ErrorSource], seed: u64) -> (SensingReport, Vec<ScanLine>) {
    let mut experiment = Experiment::load(common::root().join(VALLEY))
        .and_then(|e| e.with_profile(ProfileName::Ideal))
        .unwrap_or_else(|err| panic!("{err}"))
        .with_noise(NoiseMode::None)
        .with_seed(seed);
    for source in sources {
        experiment = experiment
            .with_field(&format!("profile.{}", source.key()), true)
            .unwrap_or_else(|err| panic!("{err}"));
    }
    let outcome = experiment.run_twin().unwrap_or_else(|err| panic!("{err}"));
    let report = outcome.report.as_sensing().expect("a sensing run").clone();
    println!("{}", outcome.report.table());
    (report, outcome.lines)
}

fn valley_with(sources: &[ErrorSource], seed: u64) -> SensingReport {
    valley_run(sources, seed).0
}

/// For every scan, how far the laser truly was (in base_link) from where `predicted` puts
/// it for the scan's recorded joint angles, and from where eq. (1) put it: the largest of
/// each, mm.
fn laser_offsets_mm(
    lines: &[ScanLine],
    predicted: impl Fn(ArmJoints) -> Isometry3<f64>,
) -> (f64, f64) {
    let (mut from_predicted, mut from_recorded) = (0.0_f64, 0.0_f64);
    for line in lines {
        let truth = line.truth.as_ref().expect("truth");
        let true_laser =
            truth.world_from_base.to_isometry().inverse() * truth.world_from_laser.to_isometry();
        let joints = ArmJoints::from_array(line.joints_rad);
        let gap = |pose: &Isometry3<f64>| {
            (pose.translation.vector - true_laser.translation.vector).norm() * 1e3
        };
        from_predicted = from_predicted.max(gap(&predicted(joints)));
        from_recorded = from_recorded.max(gap(&line.base_from_laser.to_isometry()));
    }
    (from_predicted, from_recorded)
}

fn arm_of(description: &RobotDescription) -> ArmModel {
    ArmModel::from_description(description).unwrap_or_else(|err| panic!("{err}"))
}

fn crawler() -> RobotDescription {
    RobotDescription::read_file(common::root().join("urdf/crawler.urdf"))
        .unwrap_or_else(|err| panic!("{err}"))
}

#[test]
fn servo_zero_offsets_alone_put_the_laser_where_the_offset_angles_do() {
    // A servo whose neutral is off by d rests at its command plus d and reads the command:
    // the laser truly sits at FK(q + d), eq. (1) puts it at FK(q).
    let (report, lines) = valley_run(&[ErrorSource::ServoZeroOffsets], 5);
    let offsets = report.header.robot_errors.as_ref().expect("errors").servos;
    let arm = arm_of(&crawler());
    let (predicted_mm, recorded_mm) = laser_offsets_mm(&lines, |q| {
        let q = q.to_array();
        arm.base_from_laser(ArmJoints::from_array(
            [0, 1, 2].map(|i| q[i] + offsets[i].zero_offset_rad),
        ))
    });
    println!("laser off FK(q + d) by {predicted_mm:.3} mm, off eq. (1)'s by {recorded_mm:.2} mm");
    assert!(predicted_mm < 0.2, "{predicted_mm:.3} mm off FK(q + d)");
    assert!(
        recorded_mm > 1.0,
        "the offsets moved the laser only {recorded_mm:.2} mm"
    );
}

#[test]
fn kinematic_errors_alone_put_the_laser_where_this_robots_geometry_does() {
    // The laser truly sits where the perturbed description's forward kinematics and the
    // sensor's mount on its bracket put it; eq. (1) uses the nominal description.
    let (report, lines) = valley_run(&[ErrorSource::KinematicErrors], 6);
    let k = report
        .header
        .robot_errors
        .as_ref()
        .expect("errors")
        .kinematics;
    let arm = arm_of(&perturb_description(&crawler(), &k));
    let [roll, pitch, yaw] = k.sensor_mount_rad;
    let mount = Isometry3::from_parts(
        Translation3::from(Vector3::from(k.sensor_mount_m)),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    );
    let (predicted_mm, recorded_mm) = laser_offsets_mm(&lines, |q| arm.base_from_laser(q) * mount);
    println!(
        "laser off this robot's FK by {predicted_mm:.3} mm, off eq. (1)'s by {recorded_mm:.2} mm"
    );
    assert!(
        predicted_mm < 0.2,
        "{predicted_mm:.3} mm off this robot's FK"
    );
    assert!(
        recorded_mm > 0.2,
        "the errors moved the laser only {recorded_mm:.2} mm"
    );
}

#[test]
fn the_real_profile_errs_and_the_ideal_one_does_not() {
    let ideal = valley_with(&[], 3);
    let real = valley_with(&ErrorSource::ALL, 3);
    let worst = |r: &SensingReport| r.summary.max_position_error_mm.unwrap_or(f64::NAN);
    println!(
        "largest 3D error: ideal {:.2} mm, real {:.2} mm",
        worst(&ideal),
        worst(&real)
    );
    assert!(worst(&ideal) < 2.0, "ideal: {:.2} mm", worst(&ideal));
    assert!(worst(&real) > 5.0, "real: {:.2} mm", worst(&real));
    let errors = real
        .header
        .robot_errors
        .as_ref()
        .expect("the twin says what it erred by");
    assert_eq!(errors.sources, ErrorSource::ALL.to_vec());
    assert_eq!(
        ideal.header.robot_errors.as_ref().map(|e| e.sources.len()),
        Some(0)
    );
}

#[test]
fn a_constant_range_offset_alone_lengthens_every_distance_from_the_sensor_by_itself() {
    // The unit's offset and its warm-up drift (which moves by a few hundredths of a mm over
    // the sweep) add d to every range: every point moves d further along its beam; a corner
    // or edge point fitted from the faces around it moves d along its line of sight, so its
    // distance from the sensor grows by d and nothing else changes.
    for seed in [1, 2] {
        let report = valley_with(&[ErrorSource::UnitOffset, ErrorSource::WarmupDrift], seed);
        let offset_mm = seeded_range_offset_mm(&report.header);
        for row in &report.reference_points {
            let moved_mm = row.from_sensor.signed_error_mm;
            println!(
                "seed {seed} point {}: offset {offset_mm:.2} mm, distance from the sensor moved {moved_mm:.2} mm",
                row.row.name
            );
            assert!(
                (moved_mm - offset_mm).abs() < 1.5,
                "point {}: moved {moved_mm:.2} mm for an offset of {offset_mm:.2} mm",
                row.row.name
            );
        }
    }
}

#[test]
fn an_accelerometer_misalignment_alone_turns_the_cloud_by_the_tilt_it_fakes() {
    // The misaligned part reports gravity turned by its misalignment R: f' = R^T g. The
    // tilt estimate takes f' for base_link's own, so the map is turned by the roll and
    // pitch that give f'; every point moves by that rotation about base_link's origin (an
    // edge point only across its edge: it is the point of the edge nearest the nominal,
    // and the valley's edges e and f run along y).
    let report = valley_with(&[ErrorSource::AccelerometerMisalignment], 4);
    let [roll, pitch, yaw] = report
        .header
        .robot_errors
        .as_ref()
        .expect("errors")
        .accelerometer_misalignment_rad;
    let part = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    let seen = part.inverse() * Vector3::new(0.0, 0.0, 9.81);
    let fake = tilt_from_specific_force(&seen).expect("gravity");
    let map_from_base = fake.map_from_base();
    // base_link where the valley places it: the robot stands level at the origin, 0.61 up.
    let base = Vector3::new(0.0, 0.0, 0.61);
    for row in &report.reference_points {
        let in_base = Point3::from(Vector3::from(row.true_in_world_m) - base);
        let mut moved = map_from_base * in_base - in_base;
        if row.feature == ReferenceKind::Edge {
            moved.y = 0.0;
        }
        let predicted_mm = moved.norm() * 1e3;
        let measured_mm = row.row.position_error_mm;
        println!(
            "point {}: predicted {predicted_mm:.2} mm, measured {measured_mm:.2} mm",
            row.row.name
        );
        assert!(
            (measured_mm - predicted_mm).abs() < 0.2 * predicted_mm + 1.0,
            "point {}: measured {measured_mm:.2} mm, predicted {predicted_mm:.2} mm",
            row.row.name
        );
    }
}

#[test]
fn commanded_angles_alone_leave_out_the_sag_the_gravity_load_gives() {
    // The host records its commands; each servo's position loop (stiffness k = 60/rad x
    // its stall torque) gives way under the gravity torque of the links beyond it,
    // tau = sum m g (x_com - x_joint) about +y with the body level, so the joint truly
    // rests at q_cmd + tau / k.
    let (_, lines) = valley_run(&[ErrorSource::CommandedAngles], 7);
    let description = crawler();
    let arm = arm_of(&description);
    let poses = RobotLinkPoses::new(&description, &arm);
    let beyond: [&[&str]; 3] = [
        &["upper_arm", "forearm", "laser"],
        &["forearm", "laser"],
        &["laser"],
    ];
    let joint_link = ["upper_arm", "forearm", "laser"];
    let limits = arm.joint_limits();
    let mut worst_deg: f64 = 0.0;
    for line in &lines {
        let commanded = ArmJoints::from_array(line.joints_rad);
        let links = poses.base_from_links(commanded);
        let pose_of = |name: &str| {
            links
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, pose)| *pose)
                .unwrap_or_else(|| panic!("no link {name}"))
        };
        let truth = line.truth.as_ref().expect("truth");
        let true_laser =
            truth.world_from_base.to_isometry().inverse() * truth.world_from_laser.to_isometry();
        let r = true_laser.rotation.to_rotation_matrix();
        let pitch = r[(0, 2)].atan2(r[(0, 0)]);
        let t = true_laser.translation.vector;
        let true_joints = arm
            .solve(PlanarPose::new(t.x, t.z, pitch))
            .unwrap_or_else(|err| panic!("{err}"));
        for i in 0..3 {
            let axis_x = pose_of(joint_link[i]).translation.x;
            let torque_nm: f64 = beyond[i]
                .iter()
                .map(|name| {
                    let link = description.link(name).expect("link");
                    let com =
                        pose_of(name) * Point3::from(Vector3::from(link.inertial.origin.xyz.0));
                    link.inertial.mass.value * 9.81 * (com.x - axis_x)
                })
                .sum();
            let predicted_rad = torque_nm / (60.0 * limits[i].effort_nm);
            let sag_rad = true_joints.to_array()[i] - commanded.to_array()[i];
            let miss_deg = (sag_rad - predicted_rad).abs().to_degrees();
            worst_deg = worst_deg.max(miss_deg);
            if line.index == 0 {
                println!(
                    "joint {i}: sag {:.3} deg, tau / k {:.3} deg",
                    sag_rad.to_degrees(),
                    predicted_rad.to_degrees()
                );
            }
        }
    }
    // Measured: 0.0014 deg at the default 8 ms (the loop is the joint's implicit spring;
    // as a motor constraint it came out 9 % softer than k at 4 ms steps, 0.028 deg off,
    // and 28 % at 8 ms, 0.076 deg).
    println!("largest miss of tau / k over every scan and joint: {worst_deg:.4} deg");
    assert!(worst_deg < 0.01, "sag off tau / k by {worst_deg:.4} deg");
}

/// The arm's resting angles on flat ground after moving from the start pose
/// (-60, 120, -60 deg) to (-50, 110, -55 deg), with `servos`' errors: the shoulder and the
/// wrist come from below, the elbow from above.
fn rest_after_move(servos: [ServoErrors; 3]) -> [f64; 3] {
    let scenario = common::scenario("flat");
    let description = crawler();
    let errors = RobotErrors {
        servos,
        ..RobotErrors::none()
    };
    let mut world = SimWorld::with_errors(&scenario, &description, &errors)
        .unwrap_or_else(|err| panic!("{err}"));
    world
        .advance(Duration::from_millis(500))
        .unwrap_or_else(|err| panic!("{err}"));
    world.set_joint_targets(ArmJoints::from_degrees([-50.0, 110.0, -55.0]));
    world
        .advance(Duration::from_secs(2))
        .unwrap_or_else(|err| panic!("{err}"));
    world.joint_angles().to_array()
}

#[test]
fn a_dead_band_alone_stops_each_servo_half_of_it_short_on_the_side_it_came_from() {
    let band_rad = 0.9_f64.to_radians();
    let ideal = rest_after_move([ServoErrors::default(); 3]);
    let banded = rest_after_move(
        [ServoErrors {
            deadband_rad: band_rad,
            ..ServoErrors::default()
        }; 3],
    );
    // Shoulder and wrist approach from below (short: lower), the elbow from above.
    for (i, approach) in [1.0, -1.0, 1.0].into_iter().enumerate() {
        let shift_deg = (banded[i] - ideal[i]).to_degrees();
        let predicted_deg = -approach * 0.45;
        println!(
            "joint {i}: rests {shift_deg:.3} deg off the ideal servo's, predicted {predicted_deg:.3}"
        );
        assert!(
            (shift_deg - predicted_deg).abs() < 0.03,
            "joint {i}: {shift_deg:.3} deg, predicted {predicted_deg:.3}"
        );
    }
}

#[test]
fn backlash_alone_lets_each_link_hang_half_the_play_toward_its_load() {
    let play_rad = 0.62_f64.to_radians();
    let targets = [-50.0_f64, 110.0, -55.0].map(f64::to_radians);
    let ideal = rest_after_move([ServoErrors::default(); 3]);
    let loose = rest_after_move(
        [ServoErrors {
            backlash_rad: play_rad,
            ..ServoErrors::default()
        }; 3],
    );
    for i in 0..3 {
        // The ideal servo's sag says which way its load pushes; a load that bends the loop
        // by less than a tenth of the play (the wrist's) leaves the link where it was in
        // the play, at most half of it off.
        let sag_rad = ideal[i] - targets[i];
        let shift_deg = (loose[i] - ideal[i]).to_degrees();
        if sag_rad.abs() < 0.1 * play_rad {
            println!("joint {i}: a light load, {shift_deg:.3} deg off the ideal servo's");
            assert!(
                shift_deg.abs() <= 0.31 + 0.03,
                "joint {i}: {shift_deg:.3} deg"
            );
            continue;
        }
        let predicted_deg = sag_rad.signum() * 0.31;
        println!(
            "joint {i}: hangs {shift_deg:.3} deg off the ideal servo's, predicted {predicted_deg:.3}"
        );
        assert!(
            (shift_deg - predicted_deg).abs() < 0.03,
            "joint {i}: {shift_deg:.3} deg, predicted {predicted_deg:.3}"
        );
    }
}

/// The calibration run of `robot` (the calibration scenario as `robot` builds it), then
/// `twin calibrate` on its folder; the folder is kept for as long as the outcome.
fn calibrated_from_sweeps(
    robot: &dyn Fn(&str) -> Experiment,
) -> (
    tempfile::TempDir,
    crawler_twin::experiment::CalibrationOutcome,
) {
    let dir = tempfile::tempdir().expect("temp dir");
    let sinks = crawler_twin::run_folder::folder_sinks(dir.path()).expect("run folder");
    robot("scenarios/calibration.toml")
        .run(&crawler_twin::Backend::Twin, sinks)
        .unwrap_or_else(|err| panic!("{err}"));
    let outcome =
        crawler_twin::experiment::calibrate(dir.path()).unwrap_or_else(|err| panic!("{err}"));
    (dir, outcome)
}

/// The valley's largest 3D error of `robot` without and with `calibration`, mm.
fn valley_worst_mm(robot: &dyn Fn(&str) -> Experiment, calibration: ArmCalibration) -> (f64, f64) {
    let worst = |experiment: Experiment| {
        let outcome = experiment.run_twin().unwrap_or_else(|err| panic!("{err}"));
        let report: &SensingReport = outcome.report.as_sensing().expect("sensing");
        report.summary.max_position_error_mm.unwrap_or(f64::NAN)
    };
    let calibrated = robot(VALLEY)
        .with_calibration(calibration)
        .unwrap_or_else(|err| panic!("{err}"));
    (worst(robot(VALLEY)), worst(calibrated))
}

#[test]
fn a_calibration_from_the_calibration_sweeps_recovers_the_kinematic_errors_and_cuts_the_valleys() {
    // The robot of seed 8 with its kinematic errors only, no noise: the calibration run,
    // `twin calibrate` on its folder, then the valley with and without the calibration.
    let kinematic = |scenario: &str| {
        Experiment::load(common::root().join(scenario))
            .and_then(|e| e.with_profile(ProfileName::Ideal))
            .and_then(|e| e.with_field("profile.kinematic_errors", true))
            .unwrap_or_else(|err| panic!("{err}"))
            .with_noise(NoiseMode::None)
            .with_seed(8)
    };
    let (_dir, outcome) = calibrated_from_sweeps(&kinematic);
    let fit = &outcome.fit;
    let seeded = outcome
        .before
        .header
        .robot_errors
        .as_ref()
        .expect("errors")
        .kinematics;
    println!("{fit:?}\nseeded {seeded:?}");
    assert!(fit.rms_before_mm > 2.0 && fit.rms_after_mm < 0.5, "{fit:?}");
    // The mount's roll and yaw are told apart from everything else: recovered to 0.05 deg.
    for (axis, fitted, truth) in [
        (
            "roll",
            fit.calibration.sensor_mount_rad[0],
            seeded.sensor_mount_rad[0],
        ),
        (
            "yaw",
            fit.calibration.sensor_mount_rad[2],
            seeded.sensor_mount_rad[2],
        ),
    ] {
        let miss_deg = (fitted - truth).abs().to_degrees();
        assert!(
            miss_deg < 0.05,
            "mount {axis}: off the seeded by {miss_deg:.3} deg"
        );
    }
    let (before, after) = valley_worst_mm(&kinematic, fit.calibration);
    println!("valley: largest 3D error {before:.2} mm uncalibrated, {after:.2} mm calibrated");
    assert!(after * 3.0 < before, "{before:.2} mm -> {after:.2} mm");
}

#[test]
fn a_calibration_of_the_whole_real_robot_finds_its_range_offset_and_cuts_the_valleys_errors() {
    // The real profile and the default noise, but for the distance and incidence terms of
    // the range, which the calibration does not model (it fits one constant offset): with
    // them on, the fit takes up their mean over the calibration sweeps (seed 0: -18.7 mm
    // fitted against the unit's -6.3 mm). Without feedback the
    // controller brings every joint to its target from below, so each servo stops on the
    // same side of its dead band and bears on the same gear flank in every sweep: the
    // calibration's zeros take both up. Measured over seeds 0..7: the range offset found
    // within 0.5 mm of the seeded, the valley's largest 3D error cut 3.8..8.0x.
    for seed in [0, 2] {
        let real = |scenario: &str| {
            Experiment::load(common::root().join(scenario))
                .and_then(|e| e.with_field("profile.distance_bias", false))
                .and_then(|e| e.with_field("profile.incidence_bias", false))
                .unwrap_or_else(|err| panic!("{err}"))
                .with_seed(seed)
        };
        let (_dir, outcome) = calibrated_from_sweeps(&real);
        let seeded_mm = seeded_range_offset_mm(&outcome.before.header);
        let fitted_mm = outcome.fit.calibration.range_offset_m * 1e3;
        println!("seed {seed}: {:?}", outcome.fit);
        assert!(
            (fitted_mm - seeded_mm).abs() < 1.5,
            "seed {seed}: range offset fitted {fitted_mm:.2} mm, seeded {seeded_mm:.2} mm"
        );
        let (before, after) = valley_worst_mm(&real, outcome.fit.calibration);
        println!("seed {seed}: valley's largest 3D error {before:.2} mm -> {after:.2} mm");
        assert!(
            after * 3.0 < before,
            "seed {seed}: {before:.2} mm -> {after:.2} mm"
        );
    }
}

/// The constant range offset the seed drew for the run of `header` (unit offset and the
/// warm-up left at the start), mm.
fn seeded_range_offset_mm(header: &crawler_twin::RunHeader) -> f64 {
    header
        .robot_errors
        .as_ref()
        .expect("errors")
        .lrf
        .constant_offset_m()
        * 1e3
}
