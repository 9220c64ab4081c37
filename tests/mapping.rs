//! The paper's moving mapping (sec. VI) on the twin: the corridor run through `twin run`,
//! its three methods compared against ground truth, as a user reads the report.

mod common;

use std::path::Path;

use common::{assert_within, temp_files, twin};
use serde_json::Value;

fn run(out: &Path, args: &[&str]) -> Value {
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
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).expect("report"))
        .expect("json")
}

fn metric(report: &Value, method: &str, key: &str) -> f64 {
    report["mapping"][method][key].as_f64().unwrap_or_else(|| {
        panic!(
            "mapping.{method}.{key} missing: {}",
            report["mapping"][method]
        )
    })
}

/// Bounds from the measured values (seed 0, default noise: ATE odometry 131 mm, nearest
/// 34 mm, interpolated 85 mm; over seeds 1..3 nearest 19..48 mm, interpolated 160..180 mm;
/// map RMS nearest 19..42 mm) with room for seed and platform, tight enough that a broken
/// mapper fails.
#[test]
fn the_corridor_run_measures_every_method_and_icp_with_the_nearest_scan_beats_the_others() {
    let dir = temp_files(&[]);
    let report = run(dir.path(), &[]);
    assert_eq!(
        report["scans"].as_u64(),
        Some(18),
        "7 m at a scan every 40 cm"
    );
    for method in ["odometry", "icp_nearest", "icp_interpolated"] {
        for key in [
            "ate_rms_mm",
            "final_drift_mm",
            "map_rms_mm",
            "map_p95_mm",
            "rejected_scans",
        ] {
            metric(&report, method, key);
        }
    }
    // The odometry drifts (its tracks' rolling radii are 0.3 % off): about 0.28 m over 7 m.
    assert_within(
        "odometry final drift, mm",
        metric(&report, "odometry", "final_drift_mm"),
        150.0,
        450.0,
    );
    assert_within(
        "icp_nearest ATE, mm",
        metric(&report, "icp_nearest", "ate_rms_mm"),
        0.0,
        70.0,
    );
    assert_within(
        "icp_nearest map RMS, mm",
        metric(&report, "icp_nearest", "map_rms_mm"),
        0.0,
        60.0,
    );
    assert_within(
        "icp_interpolated ATE, mm",
        metric(&report, "icp_interpolated", "ate_rms_mm"),
        0.0,
        350.0,
    );
    assert_within(
        "icp_interpolated map RMS, mm",
        metric(&report, "icp_interpolated", "map_rms_mm"),
        0.0,
        150.0,
    );
    // The order as measured: ICP against the nearest-height scan corrects the drift; the
    // interpolated model (eq. 8 re-expresses an earlier scan from a pose between two
    // earlier ones, which shifts its obstacles along the corridor) does not beat it.
    let nearest = metric(&report, "icp_nearest", "ate_rms_mm");
    assert!(
        nearest < metric(&report, "odometry", "ate_rms_mm"),
        "{}",
        report["mapping"]
    );
    assert!(
        nearest < metric(&report, "icp_interpolated", "ate_rms_mm"),
        "{}",
        report["mapping"]
    );
    assert_eq!(report["ate_order"][0], "icp_nearest");

    // The interpolated method's model per scan: the first scan starts the map; a scan with
    // no earlier scan on one side of its height falls back to the nearest-height one.
    let kinds: Vec<String> = report["mapping"]["icp_interpolated"]["scans"]
        .as_array()
        .expect("scans")
        .iter()
        .map(|scan| match scan["outcome"]["kind"].as_str() {
            Some("registered") => scan["outcome"]["model"]["kind"]
                .as_str()
                .unwrap_or("?")
                .to_owned(),
            other => other.unwrap_or("?").to_owned(),
        })
        .collect();
    println!("icp_interpolated per scan: {kinds:?}");
    assert_eq!(kinds[0], "odometry", "the first scan starts the map");
    assert!(kinds.iter().any(|k| k == "interpolated"), "{kinds:?}");
    let no_bracket = metric(&report, "icp_interpolated", "no_bracket_scans");
    assert_eq!(
        no_bracket as usize,
        kinds.iter().filter(|k| *k == "no_bracket").count()
    );
    assert_eq!(
        metric(&report, "icp_interpolated", "rejected_scans") as usize,
        kinds.iter().filter(|k| *k == "rejected").count(),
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

#[test]
fn the_same_seed_gives_the_same_mapping_report() {
    let dir = temp_files(&[]);
    let strip = |path: &Path| -> String {
        std::fs::read_to_string(path.join("report.json"))
            .expect("report")
            .lines()
            .filter(|line| !line.trim_start().starts_with("\"wall_time_s\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    run(&dir.path().join("a"), &["--seed", "5"]);
    run(&dir.path().join("b"), &["--seed", "5"]);
    assert_eq!(strip(&dir.path().join("a")), strip(&dir.path().join("b")));
}
