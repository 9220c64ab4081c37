//! The paper's moving mapping (sec. VI) on the twin: the corridor run through `twin run`,
//! its three methods compared against ground truth, as a user reads the report.

mod common;

use std::path::Path;

use common::{assert_within, report_without_wall_time, temp_files, twin};
use crawler_robot::mapper::{MappingMethod, ModelUsed, ScanOutcome};
use crawler_twin::ProfileName;
use crawler_twin::formats::ScanLine;
use crawler_twin::formats::report::{MappingReport, MethodMetrics, TruthFigures};

/// Runs the corridor through `twin run --out OUT ARGS...` and reads its report.json back as
/// the typed mapping report.
fn run(out: &Path, args: &[&str]) -> MappingReport {
    let out_arg = out.display().to_string();
    let outcome = twin(
        ["run", "scenarios/corridor.toml", "--out", &out_arg]
            .iter()
            .chain(args),
    );
    assert!(
        outcome.success,
        "twin run corridor failed:\n{}\n{}",
        outcome.stdout, outcome.stderr
    );
    println!("{}", outcome.stdout);
    common::run_report(out)
        .as_mapping()
        .cloned()
        .expect("the corridor is a mapping run")
}

/// The metrics of `method`.
fn metrics(report: &MappingReport, method: MappingMethod) -> &MethodMetrics {
    report
        .mapping
        .get(&method)
        .unwrap_or_else(|| panic!("no {method} in {}", report.table()))
}

/// The figures of `method` against the truth.
fn truth(report: &MappingReport, method: MappingMethod) -> &TruthFigures {
    metrics(report, method)
        .truth()
        .unwrap_or_else(|err| panic!("{method}: {err}"))
}

/// Every obstacle face of the paper's method's map within `offset_mm` of where it stands,
/// and, where enough lines cross it to orient it, within `angle_deg` of its orientation.
fn assert_obstacle_faces(report: &MappingReport, offset_mm: f64, angle_deg: f64) {
    let faces = &truth(report, MappingMethod::IcpInterpolated).obstacle_faces;
    assert_eq!(faces.len(), 8, "two faces of each of the four obstacles");
    for face in faces {
        let name = &face.face;
        let offset = face.offset_mm.unwrap_or(f64::NAN);
        assert_within(&format!("{name} offset, mm"), offset, -offset_mm, offset_mm);
        if let Some(angle) = face.angle_deg {
            assert_within(&format!("{name} angle, deg"), angle, 0.0, angle_deg);
        }
    }
}

/// Bounds from the measured values (ideal profile, default noise, seeds 0..7 at mirror
/// phases 0, 25, 50 and 75 ms: ATE odometry 115.0..116.2 mm, ICP nearest 2.5..4.3 mm,
/// interpolated 2.8..4.8 mm, local map 2.9..3.9 mm, at most 0.041 of the odometry's; map
/// RMS at most 5.4 mm, p95 10.6 mm; the bounds were set when the mapper had no odometry
/// prior and reached 42 mm) with room for seed and platform, tight enough that a mapper
/// that does not register (the odometry's 116 mm) fails.
#[test]
fn the_corridor_run_measures_every_method_and_both_icp_methods_remove_the_drift() {
    let dir = temp_files(&[]);
    let report = run(dir.path(), &["--profile", "ideal"]);
    assert_eq!(report.header.scans, 18, "7 m at a scan every 40 cm");
    for method in MappingMethod::ALL {
        let m = truth(&report, method);
        assert!(
            [m.ate_rms_mm, m.final_drift_mm, m.map_rms_mm, m.map_p95_mm]
                .iter()
                .all(|v| v.is_finite()),
            "{method}: {m:?}"
        );
    }
    // The first scan is taken with the arm at rest at the drive's first height: flat (the
    // joints sum to the sensor's pitch), not swinging up from the parking pose, which
    // smeared it by 12 deg of pitch when the drive did not wait.
    let log = dir.path().join("scans.jsonl");
    let lines: Vec<ScanLine> = crawler_twin::formats::read_scan_log(
        std::io::BufReader::new(std::fs::File::open(&log).expect("scans.jsonl")),
        &log.display().to_string(),
    )
    .unwrap_or_else(|err| panic!("{err}"));
    let first = lines.first().expect("a scan");
    let pitch_deg: f64 = first.joints_rad.iter().sum::<f64>().to_degrees();
    assert_within(
        "first scan's sensor pitch on the arm, deg",
        pitch_deg,
        -0.5,
        0.5,
    );
    // The odometry drifts (its tracks' rolling radii are 0.3 % off): about 0.28 m over 7 m.
    assert_within(
        "odometry final drift, mm",
        truth(&report, MappingMethod::Odometry).final_drift_mm,
        150.0,
        450.0,
    );
    for method in [
        MappingMethod::IcpNearest,
        MappingMethod::IcpInterpolated,
        MappingMethod::IcpLocalMap,
        MappingMethod::IcpPoseGraph,
    ] {
        assert_within(
            &format!("{method} ATE, mm"),
            truth(&report, method).ate_rms_mm,
            0.0,
            55.0,
        );
        assert_within(
            &format!("{method} map RMS, mm"),
            truth(&report, method).map_rms_mm,
            0.0,
            35.0,
        );
        assert_within(
            &format!("{method} map p95, mm"),
            truth(&report, method).map_p95_mm,
            0.0,
            75.0,
        );
    }
    // The order as measured: both ICP methods remove most of the drift; between them the
    // twin finds no consistent difference (the lead changes with the seed and the mirror's
    // phase, by at most 20 mm), so only that they stay close is asserted.
    let odometry = truth(&report, MappingMethod::Odometry).ate_rms_mm;
    let nearest = truth(&report, MappingMethod::IcpNearest).ate_rms_mm;
    let interpolated = truth(&report, MappingMethod::IcpInterpolated).ate_rms_mm;
    assert!(
        nearest < 0.65 * odometry && interpolated < 0.65 * odometry,
        "{}",
        report.table()
    );
    assert_within(
        "ATE icp_interpolated - icp_nearest, mm",
        interpolated - nearest,
        -25.0,
        25.0,
    );
    assert_eq!(report.ate_order.last(), Some(&MappingMethod::Odometry));

    // Every obstacle face of the paper's method's map is found where it stands (measured:
    // within 39 mm, the faces crossed by enough lines within 4 deg).
    assert_obstacle_faces(&report, 50.0, 15.0);

    // The interpolated method's model per scan: the first scan starts the map; a scan with
    // no earlier scan on one side of its height falls back to the nearest-height one.
    let kinds: Vec<&str> = metrics(&report, MappingMethod::IcpInterpolated)
        .scans
        .iter()
        .map(|scan| match &scan.outcome {
            ScanOutcome::Registered(registration) => match registration.model {
                ModelUsed::Nearest { .. } => "nearest",
                ModelUsed::Interpolated { .. } => "interpolated",
                ModelUsed::NoBracket { .. } => "no_bracket",
                ModelUsed::LocalMap { .. } => "local_map",
                ModelUsed::PoseGraph { .. } => "pose_graph",
            },
            ScanOutcome::FirstScan => "first_scan",
            ScanOutcome::Odometry => "odometry",
            ScanOutcome::ModelFailed { .. } => "model_failed",
            ScanOutcome::Rejected { .. } => "rejected",
        })
        .collect();
    println!("icp_interpolated per scan: {kinds:?}");
    assert_eq!(kinds[0], "first_scan", "the first scan starts the map");
    assert!(kinds.contains(&"interpolated"), "{kinds:?}");
    let no_bracket = metrics(&report, MappingMethod::IcpInterpolated).no_bracket_scans;
    assert_eq!(
        no_bracket,
        kinds.iter().filter(|k| **k == "no_bracket").count()
    );
    assert_eq!(
        metrics(&report, MappingMethod::IcpInterpolated).rejected_scans,
        kinds.iter().filter(|k| **k == "rejected").count(),
        "the report counts every rejected registration"
    );

    for name in [
        "ground_truth",
        "odometry",
        "icp_nearest",
        "icp_interpolated",
    ] {
        let text = std::fs::read_to_string(dir.path().join(format!("trajectory_{name}.tum")))
            .expect("tum");
        let poses: Vec<Vec<f64>> = text
            .lines()
            .filter(|line| !line.starts_with('#'))
            .map(|line| {
                line.split_whitespace()
                    .map(|v| v.parse().expect("number"))
                    .collect()
            })
            .collect();
        assert_eq!(poses.len(), 18, "{name}");
        assert!(poses.iter().all(|p| p.len() == 8), "t x y z qx qy qz qw");
        let travelled_m = poses[17][1] - poses[0][1];
        assert_within(&format!("{name}: x travelled, m"), travelled_m, 6.3, 7.1);
    }
}

/// The paper's robot (the scenario's default, real profile): eq. (1) from the commanded
/// angles while the arm lags its triangle wave, with the calibration errors and the range
/// offset. Measured over seeds 0..7 at mirror phases 0, 25, 50 and 75 ms: ICP ATE nearest
/// at most 40.7 mm, interpolated at most 36.3 mm, at most 0.36 of the odometry's, odometry
/// 115.2 mm on average, 115.7 at most (docs/mapping.md; the heading a 0.3 % differential
/// gives through the skid-steer's slip); the bounds leave room for seed and platform and
/// still fail a mapper that does not register (the odometry's 115 mm).
#[test]
fn on_the_real_profile_both_icp_methods_still_remove_most_of_the_drift() {
    let dir = temp_files(&[]);
    let report = run(dir.path(), &[]);
    assert_eq!(
        report.header.profile,
        ProfileName::Real,
        "the corridor's default profile"
    );
    let odometry = truth(&report, MappingMethod::Odometry).ate_rms_mm;
    assert_within("odometry ATE, mm", odometry, 100.0, 150.0);
    for method in [MappingMethod::IcpNearest, MappingMethod::IcpInterpolated] {
        let ate = truth(&report, method).ate_rms_mm;
        assert_within(&format!("{method} ATE, mm"), ate, 0.0, 70.0);
        assert!(ate < 0.8 * odometry, "{method}: {}", report.table());
        assert_within(
            &format!("{method} map RMS, mm"),
            truth(&report, method).map_rms_mm,
            0.0,
            50.0,
        );
        assert_within(
            &format!("{method} map p95, mm"),
            truth(&report, method).map_p95_mm,
            0.0,
            100.0,
        );
    }
    assert_obstacle_faces(&report, 70.0, 25.0);
}

#[test]
fn the_same_seed_gives_the_same_mapping_report() {
    let dir = temp_files(&[]);
    run(&dir.path().join("a"), &["--seed", "5"]);
    run(&dir.path().join("b"), &["--seed", "5"]);
    assert_eq!(
        report_without_wall_time(&dir.path().join("a")),
        report_without_wall_time(&dir.path().join("b"))
    );
}

#[test]
fn a_moving_scan_is_posed_by_the_odometry_at_its_own_time() {
    // Straight along the corridor on tracks that roll true: the odometry is exact, so the
    // only pose error left is when the pose is taken. A scan waits for its sweep to start
    // and takes 71 ms; at 0.2 m/s the mean of the poses read before and after it lands
    // 5.2..5.4 mm from where the robot was at the scan's own time (measured); the pose
    // interpolated to that time (its first beam), 0.75..0.78 mm. The first scan is taken
    // as the tracks start: across their start-up the travel is not linear in time, and
    // the interpolation misses by 3.6 mm.
    let outcome = straight_corridor_drive();
    let report = outcome.report.as_mapping().expect("a mapping run");
    let map_from_world = report.map_origin_in_world.to_isometry().inverse();
    let mut errors_mm = Vec::new();
    for line in &outcome.lines {
        let truth = line.truth.as_ref().expect("the twin knows its poses");
        let true_xy = (map_from_world * truth.world_from_base.to_isometry())
            .translation
            .vector;
        let odometry_xy = line.map_from_base.to_isometry().translation.vector;
        let error_mm = (odometry_xy - true_xy).xy().norm() * 1e3;
        println!(
            "scan {}: odometry {error_mm:.2} mm from the truth",
            line.index
        );
        errors_mm.push(error_mm);
    }
    assert!(errors_mm.len() >= 6, "{} scans", errors_mm.len());
    assert_within("the first scan's pose error, mm", errors_mm[0], 0.0, 4.5);
    let worst_mm = errors_mm[1..].iter().copied().fold(0.0, f64::max);
    assert_within(
        "the later scans' largest pose error, mm",
        worst_mm,
        0.0,
        1.5,
    );
}

/// 2.5 m of the corridor's drive, the arm on its triangle wave, on tracks that roll true
/// and without noise.
fn straight_corridor_drive() -> crawler_twin::RunOutcome {
    crawler_twin::Experiment::load(common::root().join("scenarios/corridor.toml"))
        .and_then(|e| e.with_field("physics.track_ground_speed_error", vec![0.0, 0.0]))
        .and_then(|e| e.with_field("mapping.drive.distance_m", 2.5))
        .unwrap_or_else(|err| panic!("{err}"))
        .with_noise(crawler_twin::NoiseMode::None)
        .run_twin()
        .unwrap_or_else(|err| panic!("{err}"))
}

#[test]
fn driving_straight_on_true_tracks_while_the_arm_swings_keeps_the_heading() {
    // The arm's reaction on the body must not steer it. Measured over 2.5 m: 0.012 deg;
    // with the servos' pull uncapped at a move's start it was 0.21 deg (and the robot ran
    // 10 mm ahead of its belts). The corridor's 0.3 % differential turns the robot some
    // 2 deg over the same distance.
    let outcome = straight_corridor_drive();
    let last = outcome.lines.last().expect("scans");
    let truth = last.truth.as_ref().expect("the twin knows its poses");
    let rotation = truth.world_from_base.to_isometry().rotation;
    let yaw_deg = rotation.euler_angles().2.to_degrees();
    assert_within("yaw after 2.5 m on true tracks, deg", yaw_deg, -0.05, 0.05);
}

/// The runs above 25 mm on the real profile drift sideways at a heading their robot's
/// sensor mount gives every scan alike (its yaw tolerance is 0.5 deg), which keeps the map
/// self-consistent. Calibrated first on a known scene, as a user would (`twin run
/// scenarios/valley.toml`, `twin calibrate`), the same robot maps the corridor well: seed 6,
/// the worst of seeds 0..7 at phase 0, measured 40.7 / 36.3 / 36.7 mm uncalibrated and
/// 9.4 / 7.5 / 4.2 mm calibrated (nearest / interpolated / local map).
#[test]
fn a_robot_calibrated_on_a_known_scene_maps_the_corridor_within_25_mm() {
    let dir = temp_files(&[]);
    let valley = dir.path().join("valley");
    let valley_arg = valley.display().to_string();
    let sensing = twin([
        "run",
        "scenarios/valley.toml",
        "--profile",
        "real",
        "--seed",
        "6",
        "--out",
        &valley_arg,
    ]);
    assert!(sensing.success, "{}", sensing.stderr);
    let fitted = twin(["calibrate", &valley_arg]);
    assert!(fitted.success, "{}", fitted.stderr);
    println!("{}", fitted.stdout);
    let calibration = valley.join("calibration.toml").display().to_string();
    let raw = run(&dir.path().join("raw"), &["--seed", "6"]);
    let calibrated = run(
        &dir.path().join("calibrated"),
        &["--seed", "6", "--calibration", &calibration],
    );
    for method in [
        MappingMethod::IcpNearest,
        MappingMethod::IcpInterpolated,
        MappingMethod::IcpLocalMap,
        MappingMethod::IcpPoseGraph,
    ] {
        let (before, after) = (
            truth(&raw, method).ate_rms_mm,
            truth(&calibrated, method).ate_rms_mm,
        );
        println!("{method}: ATE {before:.1} mm uncalibrated, {after:.1} mm calibrated");
        assert_within(&format!("{method} calibrated ATE, mm"), after, 0.0, 25.0);
        assert!(after < before, "{method}: {before:.1} -> {after:.1} mm");
    }
    // The pose graph, every scan tied to the four before it, places this robot best
    // (measured 3.4..3.9 mm over the mirror's phases, the local map 4.1..7.8 mm); and even
    // uncalibrated, for its window finds the mount's yaw as the angle between the travel
    // the odometry gives and the one the sensor sees, and turns the map back by it
    // (measured 5.5 mm, where every other method is at 36..40 mm).
    assert_within(
        "icp_pose_graph calibrated ATE, mm",
        truth(&calibrated, MappingMethod::IcpPoseGraph).ate_rms_mm,
        0.0,
        12.0,
    );
    assert_within(
        "icp_pose_graph uncalibrated ATE, mm",
        truth(&raw, MappingMethod::IcpPoseGraph).ate_rms_mm,
        0.0,
        15.0,
    );
    // `twin study --calibrate-on` makes the same three steps for each seed's robot.
    let json = dir.path().join("study.json");
    let json_arg = json.display().to_string();
    let study = twin([
        "study",
        "scenarios/corridor.toml",
        "--seed",
        "6",
        "--seeds",
        "1",
        "--calibrate-on",
        "scenarios/valley.toml",
        "--json",
        &json_arg,
    ]);
    assert!(study.success, "{}", study.stderr);
    println!("{}", study.stdout);
    assert!(
        study.stdout.contains("calibrated on scenarios/valley.toml"),
        "{}",
        study.stdout
    );
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("study.json")).expect("JSON");
    for entry in study["methods"].as_array().expect("methods") {
        let method: MappingMethod =
            serde_json::from_value(entry["method"].clone()).expect("a method");
        let studied = entry["ate_rms_mm"]["mean"].as_f64().expect("ATE");
        let by_hand = truth(&calibrated, method).ate_rms_mm;
        assert!(
            (studied - by_hand).abs() < 1e-9,
            "{method}: study {studied} mm, by hand {by_hand} mm"
        );
    }
}

/// A test's sink: what `pick` takes from each robot event, in order, shared with the test
/// (the sink itself goes to the run); the robot's true poses every `pose_period` if given.
#[derive(Clone)]
struct Events<T> {
    seen: std::rc::Rc<std::cell::RefCell<Vec<T>>>,
    pick: fn(f64, &crawler_twin::session::RobotEvent<'_>) -> Option<T>,
    pose_period: Option<std::time::Duration>,
}

impl<T> Events<T> {
    fn new(
        pick: fn(f64, &crawler_twin::session::RobotEvent<'_>) -> Option<T>,
        pose_period: Option<std::time::Duration>,
    ) -> Self {
        Self {
            seen: Default::default(),
            pick,
            pose_period,
        }
    }
}

impl<T> crawler_twin::session::RunObserver for Events<T> {
    fn event(
        &mut self,
        at: crawler_robot::time::Timestamp,
        event: &crawler_twin::session::RobotEvent<'_>,
    ) {
        if let Some(picked) = (self.pick)(at.as_secs_f64(), event) {
            self.seen.borrow_mut().push(picked);
        }
    }

    fn pose_period(&self) -> Option<std::time::Duration> {
        self.pose_period
    }
}

impl<T: 'static> crawler_twin::RunSink for Events<T> {
    fn finish(self: Box<Self>, _end: &crawler_twin::RunEnd<'_>) -> crawler_twin::Result<()> {
        Ok(())
    }
}

/// A joint target the session commanded.
fn joint_target(
    _at_s: f64,
    event: &crawler_twin::session::RobotEvent<'_>,
) -> Option<crawler_robot::kinematics::ArmJoints> {
    match event {
        crawler_twin::session::RobotEvent::JointTargets(joints) => Some(*joints),
        _ => None,
    }
}

/// A calibration's elbow zero of -1.2 deg (seed 1's, fitted on the valley) asks 1.2 deg
/// more of the folded elbow at the wave's lowest heights, past its 170 deg on the elbow-up
/// branch. The arm used to swing over to the mirror image for each low point of the wave
/// and back (21 times a run, the shoulder through 170 deg); over Bluetooth, where the
/// control loop waits on the link, scans fell mid-swing (120 mm and 50 deg off) and every
/// method mapped worse calibrated than not (8.1 mm against 4.1 for the pose graph). Now the
/// drive keeps one branch, holds the heights past its reach at the nearest it reaches, and
/// says so.
#[test]
fn a_calibrated_arm_keeps_one_elbow_branch_through_the_drive_and_says_what_it_held() {
    let calibration = crawler_robot::kinematics::ArmCalibration {
        joint_zero_rad: [0.0, (-1.2f64).to_radians(), 0.0],
        ..Default::default()
    };
    let experiment = crawler_twin::Experiment::load(common::root().join("scenarios/corridor.toml"))
        .and_then(|e| e.with_field("mapping.drive.distance_m", 2.5))
        .and_then(|e| e.with_calibration(calibration))
        .unwrap_or_else(|err| panic!("{err}"));
    let targets = Events::new(joint_target, None);
    let outcome = experiment
        .run(
            &crawler_twin::Backend::Twin,
            vec![Box::new(targets.clone())],
        )
        .unwrap_or_else(|err| panic!("{err}"));
    let targets = targets.seen.borrow();
    // The first target takes the arm from its parking pose to the wave's first height.
    let largest_step_deg = targets
        .windows(2)
        .skip(1)
        .map(|pair| pair[1].max_abs_diff(pair[0]).to_degrees())
        .fold(0.0, f64::max);
    println!(
        "{} targets, largest step {largest_step_deg:.2} deg; warnings {:?}",
        targets.len(),
        outcome.warnings
    );
    assert!(targets.len() > 100, "{} targets", targets.len());
    for joints in targets.iter() {
        assert!(
            joints.elbow_rad > 0.0,
            "a target on the other branch: {joints:?}"
        );
    }
    // The wave moves the joints some 2 deg a control tick, and some 15 deg over the 0.2 s
    // a scan holds the loop (measured 14.5); a swing over is 170 deg.
    assert_within(
        "largest step between targets, deg",
        largest_step_deg,
        0.0,
        30.0,
    );
    assert!(
        outcome.warnings.iter().any(|warning| warning
            .contains("not all in reach on the elbow's up branch")
            && warning.contains("elbow_pitch")),
        "{:?}",
        outcome.warnings
    );
}

/// The laser's true height in base_link at a true pose the session reported: (robot time
/// s, scan just taken, m).
fn true_laser_height(
    at_s: f64,
    event: &crawler_twin::session::RobotEvent<'_>,
) -> Option<(f64, Option<u32>, f64)> {
    let crawler_twin::session::RobotEvent::TruePose {
        world_from_links,
        world_from_base,
        scan,
    } = event
    else {
        return None;
    };
    let laser = world_from_links
        .iter()
        .find(|(name, _)| name == "laser")
        .map(|(_, pose)| pose)
        .expect("the laser link");
    let base_from_laser = world_from_base.inverse() * laser;
    Some((at_s, *scan, base_from_laser.translation.z))
}

/// Each beam of a moving scan is placed at its own time with the laser's velocity on the
/// arm. Without angle feedback the host has only its commands, and it sends none while it
/// waits on a scan: it predicts the arm from them by the servos' response
/// (`mapping.drive.servo_response_s`), set here to the twin's (`physics.servo_response_s`).
/// Measured from the scan's first beam to its end, 72 ms: with servos at their rated speed
/// to each command (0) the laser moves 1.0 mm at most, recorded as 0; with a 20 ms
/// response the arm closes its lag during the scan, 3.1..3.3 mm, recorded 3.9..4.1 mm
/// (the chord over the beams of the predicted approach). Taken as standing, 3.3 mm would
/// be lost; the wave's rate (0.187 m/s) would have recorded 13.5 mm. The mount is left
/// true so that the truth's scan frame is the laser's.
#[test]
fn a_moving_scan_s_arm_motion_is_what_the_arm_did_while_it_was_taken() {
    for response_s in [0.0, 0.02] {
        let worst_mm = arm_motion_error_mm(response_s);
        assert_within(
            &format!(
                "largest error of a scan's recorded arm motion with a {response_s} s servo response, mm"
            ),
            worst_mm,
            0.0,
            1.5,
        );
    }
}

/// The largest difference between a scan's recorded and true rise of the laser over the
/// corridor's first 2.5 m, with servos of time constant `response_s` that the host knows.
fn arm_motion_error_mm(response_s: f64) -> f64 {
    let experiment = crawler_twin::Experiment::load(common::root().join("scenarios/corridor.toml"))
        .and_then(|e| e.with_field("mapping.drive.distance_m", 2.5))
        .and_then(|e| e.with_field("profile.kinematic_errors", false))
        .and_then(|e| e.with_field("physics.servo_response_s", response_s))
        .and_then(|e| e.with_field("mapping.drive.servo_response_s", response_s))
        .unwrap_or_else(|err| panic!("{err}"));
    // True poses every 20 ms of robot time and right after each scan.
    let heights = Events::new(
        true_laser_height,
        Some(std::time::Duration::from_millis(20)),
    );
    let outcome = experiment
        .run(
            &crawler_twin::Backend::Twin,
            vec![Box::new(heights.clone())],
        )
        .unwrap_or_else(|err| panic!("{err}"));
    let heights = heights.seen.borrow();
    let mut worst_mm: f64 = 0.0;
    for line in &outcome.lines {
        let truth = line.truth.as_ref().expect("the twin knows its poses");
        // The truth holds at the scan's time, its first beam.
        let first =
            truth.world_from_base.to_isometry().inverse() * truth.world_from_laser.to_isometry();
        let first_s = line.first_beam().as_secs_f64();
        let &(end_s, _, end_z_m) = heights
            .iter()
            .find(|(_, scan, _)| *scan == Some(line.index))
            .expect("a true pose at the end of every scan");
        let moved_mm = (end_z_m - first.translation.z) * 1e3;
        let recorded_mm = line.motion.laser_velocity_mps[2] * (end_s - first_s) * 1e3;
        println!(
            "response {response_s} s, scan {}: over the {:.0} ms from its first beam to its end \
             the laser rose {moved_mm:.1} mm, recorded {recorded_mm:.1} mm",
            line.index,
            (end_s - first_s) * 1e3
        );
        worst_mm = worst_mm.max((recorded_mm - moved_mm).abs());
    }
    assert!(outcome.lines.len() >= 6, "{} scans", outcome.lines.len());
    worst_mm
}
