//! The paper's three measurement experiments (sec. V) run end to end through `twin run`:
//! the real sensing controller, the emulated URG-04LX and accelerometer, eq. (1) and the
//! evaluation against ground truth, with the report checked as a user reads it.

mod common;

use std::path::Path;

use common::{assert_within, report_without_wall_time, sensing_report, temp_files, twin};
use crawler_twin::ProfileName;
use crawler_twin::formats::report::{SensingReport, StairsResult};

/// Runs `twin run SCENARIO --out DIR ARGS...` and returns the report.json it wrote, read
/// back as the typed report.
fn run(scenario: &str, out: &Path, args: &[&str]) -> SensingReport {
    let out_arg = out.display().to_string();
    let outcome = twin(["run", scenario, "--out", &out_arg].iter().chain(args));
    assert!(
        outcome.success,
        "twin run {scenario} failed:\n{}\n{}",
        outcome.stdout, outcome.stderr
    );
    println!("{}", outcome.stdout);
    sensing_report(out)
}

/// Every reference point measured, none excluded, each 3D error within `bound_mm`.
fn assert_all_points_within(report: &SensingReport, expected: usize, bound_mm: f64) {
    let excluded = &report.excluded_reference_points;
    assert!(excluded.is_empty(), "excluded: {excluded:?}");
    assert_eq!(
        report.reference_points.len(),
        expected,
        "{}",
        report.table()
    );
    for row in &report.reference_points {
        assert_within(
            &format!("point {}: |measured - true|, mm", row.row.name),
            row.row.position_error_mm,
            0.0,
            bound_mm,
        );
    }
}

/// Every beam is a point or an error code; error codes never become points.
fn assert_beams_accounted(report: &SensingReport) {
    let h = &report.header;
    assert_eq!(
        h.points + report.error_beams,
        h.scans * 682,
        "{}",
        report.table()
    );
}

#[test]
fn without_noise_every_valley_and_cave_reference_point_is_within_2_mm() {
    let dir = temp_files(&[]);
    for (scenario, count) in [("scenarios/valley.toml", 6), ("scenarios/cave.toml", 8)] {
        let out = dir.path().join(scenario.replace('/', "_"));
        let report = run(scenario, &out, &["--noise", "none", "--profile", "ideal"]);
        assert_eq!(report.header.profile, ProfileName::Ideal);
        assert_all_points_within(&report, count, 2.0);
        assert_beams_accounted(&report);
        for row in &report.reference_points {
            // The paper's own distances, from the paper's origin, under its letters.
            let paper = row.paper.expect("the paper's values").actual_mm;
            assert_within(
                &format!("point {}: actual distance - the paper's, mm", row.row.name),
                row.row.distances.actual_mm - paper,
                -0.5,
                0.5,
            );
            assert_within(
                "error ratio without noise, %",
                row.row.distances.error_ratio_pct.unwrap_or(f64::NAN),
                0.0,
                0.2,
            );
        }
    }
}

#[test]
fn without_noise_every_gap_reference_point_is_within_1_mm_though_its_side_walls_come_close() {
    // The gap's side walls stand 200 mm from the far wall's middle, their points near it
    // within its selection band: before a face's points excluded every other face's, the
    // edge point e came out 20.8 mm off and the corners 4..8 mm (measured, noise-free);
    // now all within 0.5 mm.
    let dir = temp_files(&[]);
    let report = run(
        "scenarios/gap.toml",
        dir.path(),
        &["--noise", "none", "--profile", "ideal"],
    );
    assert_all_points_within(&report, 6, 1.0);
    assert_beams_accounted(&report);
}

#[test]
fn downward_stairs_give_negative_rises_and_positive_runs_where_their_risers_are_in_reach() {
    // The risers face away from the robot: each is seen only from beyond it, and the arm
    // holds the sensor 0.44 m ahead, past the first three (0.22, 0.30, 0.38 m) and short of
    // the last two, so runs 1 and 2 are measured and runs 3 and 4 are named missing.
    // Measured, noise-free: every rise -80.0 mm, the runs within 0.4 mm.
    let dir = temp_files(&[]);
    let report = run(
        "scenarios/stairs_down.toml",
        dir.path(),
        &["--noise", "none", "--profile", "ideal"],
    );
    let stairs = report.stairs.as_ref().expect("the stairs");
    assert_eq!(stairs.true_rise_mm, -80.0);
    assert_eq!(stairs.steps.len(), 5);
    for step in &stairs.steps {
        let k = step.step;
        assert_within(
            &format!("step {k}: rise, mm"),
            step.rise_mm.unwrap_or(f64::NAN),
            -81.0,
            -79.0,
        );
        if k <= 2 {
            assert_within(
                &format!("step {k}: run, mm"),
                step.run_mm.unwrap_or(f64::NAN),
                79.0,
                81.0,
            );
        } else {
            assert!(step.run_mm.is_none(), "step {k}: {step:?}");
            let missing = step.missing.join("; ");
            assert!(missing.contains("run"), "step {k}: {missing}");
        }
    }
    assert_within(
        "largest step error, mm",
        stairs.max_abs_error_mm.unwrap_or(f64::NAN),
        0.0,
        1.0,
    );
}

/// The measured step values of a stairs result, each checked within `bound_mm`; how many.
fn measured_steps_within(stairs: Option<&StairsResult>, what: &str, bound_mm: f64) -> usize {
    let stairs = stairs.unwrap_or_else(|| panic!("{what}: no stairs result"));
    assert_eq!(stairs.steps.len(), 5, "{what}");
    let mut measured = 0;
    for step in &stairs.steps {
        for (key, error_mm) in [
            ("rise_error_mm", step.rise_error_mm),
            ("run_error_mm", step.run_error_mm),
        ] {
            if let Some(error_mm) = error_mm {
                assert_within(
                    &format!("{what}: step {}: {key}", step.step),
                    error_mm.abs(),
                    0.0,
                    bound_mm,
                );
                measured += 1;
            }
        }
    }
    measured
}

#[test]
fn without_noise_every_stairs_step_is_within_2_mm_of_80_mm() {
    let dir = temp_files(&[]);
    let report = run(
        "scenarios/stairs.toml",
        dir.path(),
        &["--noise", "none", "--profile", "ideal"],
    );
    assert_beams_accounted(&report);
    // The tilt sweep: the rises of the three lower steps (from the robot on its shim, the
    // top treads lie too flat to the sensor for a 0.3 deg step to cross their middle), and
    // every run but the top step's (no riser behind it).
    let tilt = measured_steps_within(report.stairs_tilt_sweep.as_ref(), "tilt sweep", 2.0);
    assert_eq!(tilt, 3 + 4, "{:?}", report.stairs_tilt_sweep);
    // The paper's vertical sweep: its level scans cross the top risers only and never a
    // tread, so the runs between the risers they cross, and no rise.
    let vertical = measured_steps_within(report.stairs.as_ref(), "vertical sweep", 2.0);
    assert!(vertical >= 1, "{:?}", report.stairs);
    for step in report.stairs.iter().flat_map(|s| &s.steps) {
        assert!(
            step.rise_mm.is_none(),
            "a level scan sees no tread: {step:?}"
        );
    }
}

#[test]
fn with_the_default_noise_every_error_ratio_is_at_most_5_percent() {
    let dir = temp_files(&[]);
    for (scenario, count) in [("scenarios/valley.toml", 6), ("scenarios/cave.toml", 8)] {
        let out = dir.path().join(scenario.replace('/', "_"));
        let report = run(scenario, &out, &["--seed", "7", "--profile", "ideal"]);
        // The cloud's noise (the measured repeatability, 2..5 mm) averages out over each
        // face's fit; the worst points are the cave's front corners, whose front face is
        // seen only in a band about 90 mm tall at 60..80 deg incidence.
        assert_all_points_within(&report, count, 15.0);
        let summary = &report.summary;
        assert_within(
            &format!("{scenario}: max error ratio, %"),
            summary.max_error_ratio_pct.unwrap_or(f64::NAN),
            0.0,
            5.0,
        );
        assert!(summary.paper_max_error_ratio_pct.is_some(), "{summary:?}");
        assert!(summary.mean_error_ratio_pct.is_some(), "{summary:?}");
    }
    let report = run(
        "scenarios/stairs.toml",
        &dir.path().join("stairs"),
        &["--seed", "7", "--profile", "ideal"],
    );
    let worst_mm = report
        .stairs_tilt_sweep
        .as_ref()
        .and_then(|s| s.max_abs_error_mm)
        .unwrap_or(f64::NAN);
    assert_within(
        "stairs: largest step error with noise, mm",
        worst_mm,
        0.0,
        5.0,
    );
}

#[test]
fn the_same_seed_gives_a_byte_identical_report_and_replay_reproduces_it() {
    let dir = temp_files(&[]);
    let first = dir.path().join("first");
    let second = dir.path().join("second");
    let other = dir.path().join("other");
    run("scenarios/valley.toml", &first, &["--seed", "3"]);
    run("scenarios/valley.toml", &second, &["--seed", "3"]);
    run("scenarios/valley.toml", &other, &["--seed", "4"]);
    assert_eq!(
        report_without_wall_time(&first),
        report_without_wall_time(&second)
    );
    assert_ne!(
        report_without_wall_time(&first),
        report_without_wall_time(&other),
        "the seed matters"
    );
    for name in ["cloud.ply", "scans.jsonl"] {
        let a = std::fs::read(first.join(name)).expect("first");
        let b = std::fs::read(second.join(name)).expect("second");
        assert!(a == b, "{name} differs between runs with the same seed");
    }

    let replay = twin([std::ffi::OsStr::new("replay"), first.as_os_str()]);
    assert!(replay.success, "{}", replay.stderr);
    assert_eq!(
        report_without_wall_time(&first),
        report_without_wall_time(&first.join("replay")),
        "replaying the scans gives the run's report"
    );
    let cloud = std::fs::read(first.join("cloud.ply")).expect("cloud");
    let replayed = std::fs::read(first.join("replay").join("cloud.ply")).expect("replayed cloud");
    assert!(cloud == replayed, "replay rebuilds the same cloud");
}
