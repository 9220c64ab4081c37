//! Bad sensing input on `twin run`: a sweep target out of reach, a sweep that would drive
//! the arm into the scene, a reference point no face supports, and error-code beams, each
//! a clear error or reported and excluded, never a point.

mod common;

use std::path::Path;

use common::{Outcome, root, sensing_report, temp_files, twin};

fn twin_run(scenario: &Path, out: &Path) -> Outcome {
    twin([
        std::ffi::OsStr::new("run"),
        scenario.as_os_str(),
        std::ffi::OsStr::new("--out"),
        out.as_os_str(),
    ])
}

/// The valley scenario with its URDF path made absolute and `edit` applied, written to a
/// temporary folder.
fn edited_valley(edit: impl Fn(String) -> String) -> (tempfile::TempDir, std::path::PathBuf) {
    let text = std::fs::read_to_string(root().join("scenarios/valley.toml")).expect("valley");
    let urdf = root().join("urdf/crawler.urdf");
    let text = text.replace(
        "\"../urdf/crawler.urdf\"",
        &format!("{:?}", urdf.display().to_string()),
    );
    let dir = temp_files(&[("valley.toml", &edit(text))]);
    let path = dir.path().join("valley.toml");
    (dir, path)
}

fn assert_clean_failure(outcome: &Outcome, parts: &[&str]) {
    assert!(!outcome.success, "expected a failure:\n{}", outcome.stdout);
    assert!(!outcome.stderr.contains("panicked"), "{}", outcome.stderr);
    for part in parts {
        assert!(
            outcome.stderr.contains(part),
            "expected '{part}' in:\n{}",
            outcome.stderr
        );
    }
    println!("{}", outcome.stderr);
}

#[test]
fn a_sweep_target_out_of_reach_is_named_before_the_arm_moves() {
    let (dir, path) = edited_valley(|text| text.replace("x_m = 0.36", "x_m = 0.9"));
    let outcome = twin_run(&path, &dir.path().join("out"));
    assert_clean_failure(
        &outcome,
        &["sensing.sweep[0]", "pitch 0.0 deg", "out of reach"],
    );
    let scans = std::fs::read_to_string(dir.path().join("out/scans.jsonl")).unwrap_or_default();
    assert!(scans.is_empty(), "no scan was taken: {scans}");
}

#[test]
fn a_sweep_that_would_drive_the_arm_into_the_scene_is_refused() {
    // A bar across the valley through the sensor's station: every target puts the sensor
    // case into it, which the twin sees before the arm moves.
    let (dir, path) = edited_valley(|text| {
        text + "\n[[scene.box]]\nname = \"bar\"\nsize_m = [0.02, 2.0, 0.02]\ncenter_m = [0.36, 0.0, 0.97]\n"
    });
    let outcome = twin_run(&path, &dir.path().join("out"));
    assert_clean_failure(
        &outcome,
        &[
            "sensing.sweep[0] target pitch 0.0 deg",
            "would drive link",
            "'bar'",
        ],
    );
}

#[test]
fn an_arm_blocked_on_its_way_is_reported_by_the_controller_with_the_scans_kept() {
    // A beam 60 mm above the sensor's station: the targets are clear, but the arm's path
    // from its start pose runs through it, so the servos stall and the controller's settle
    // timeout (the check that guards a robot whose servos report their angles: the ideal
    // profile) stops the run.
    let (dir, path) = edited_valley(|text| {
        text + "\n[[scene.box]]\nname = \"beam\"\nsize_m = [0.1, 2.0, 0.05]\ncenter_m = [0.36, 0.0, 1.03]\n"
    });
    let outcome = twin([
        std::ffi::OsStr::new("run"),
        path.as_os_str(),
        std::ffi::OsStr::new("--out"),
        dir.path().join("out").as_os_str(),
        std::ffi::OsStr::new("--profile"),
        std::ffi::OsStr::new("ideal"),
    ]);
    assert_clean_failure(
        &outcome,
        &[
            "the arm did not settle",
            "sweep 0",
            "blocked by the scene",
            "scans.jsonl",
        ],
    );
}

#[test]
fn a_reference_point_no_face_supports_is_reported_and_excluded() {
    // The near wall faces away from a sensor beyond it: no scan sees it.
    let (dir, path) = edited_valley(|text| {
        text + "\n[[reference]]\nname = \"near\"\nposition_m = [0.25, 0.51224, 0.0]\n\
                faces = [\"ground\", \"near_block:+x\", \"left_block:-y\"]\n"
    });
    let out = dir.path().join("out");
    let outcome = twin_run(&path, &out);
    assert!(outcome.success, "{}", outcome.stderr);
    assert!(
        outcome.stdout.contains("point near not measured"),
        "{}",
        outcome.stdout
    );
    let report = sensing_report(&out);
    let excluded = &report.excluded_reference_points;
    assert_eq!(excluded.len(), 1, "{excluded:?}");
    assert_eq!(excluded[0].name, "near");
    let reason = &excluded[0].reason;
    assert!(
        reason.contains("near_block:+x") && reason.contains("0 points"),
        "{reason}"
    );
    assert_eq!(report.reference_points.len(), 6, "the others still are");
}

#[test]
fn error_code_beams_never_become_points() {
    let dir = temp_files(&[]);
    let out = dir.path().join("out");
    let outcome = twin_run(&root().join("scenarios/valley.toml"), &out);
    assert!(outcome.success, "{}", outcome.stderr);
    let report = sensing_report(&out);
    let (mut valid, mut codes) = (0_usize, 0_usize);
    let log = out.join("scans.jsonl");
    let lines = crawler_twin::formats::read_scan_log(
        std::io::BufReader::new(std::fs::File::open(&log).expect("scans.jsonl")),
        &log.display().to_string(),
    )
    .unwrap_or_else(|err| panic!("{err}"));
    for line in &lines {
        for &range_mm in &line.ranges_mm {
            if range_mm < 20 {
                codes += 1;
            } else {
                valid += 1;
            }
        }
    }
    println!("{valid} valid readings, {codes} error codes");
    assert!(
        codes > 1000,
        "the valley scans see the sky: {codes} error codes"
    );
    assert_eq!(
        report.header.points, valid,
        "points are exactly the valid readings"
    );
    assert_eq!(report.error_beams, codes);
}

#[test]
fn an_arm_blocked_without_servo_feedback_is_reported_by_the_twin() {
    // The same beam on the real profile: its RC servos report nothing, so the controller
    // cannot tell the arm is stuck and scans on; the twin, which knows where the laser
    // truly was, says which scans are wrong, and by how much.
    let (dir, path) = edited_valley(|text| {
        text + "\n[[scene.box]]\nname = \"beam\"\nsize_m = [0.1, 2.0, 0.05]\ncenter_m = [0.36, 0.0, 1.03]\n"
    });
    let outcome = twin_run(&path, &dir.path().join("out"));
    println!("{}\n{}", outcome.stdout, outcome.stderr);
    assert!(!outcome.stderr.contains("panicked"), "{}", outcome.stderr);
    assert!(
        outcome.stderr.contains("from where eq. (1) put it"),
        "no warning of the blocked arm:\n{}",
        outcome.stderr
    );
}
