//! Campaigns as a user runs them: `campaigns/smoke.toml` locally with two jobs and as two
//! shards merged gives the same summary, byte for byte; resuming skips what is done; a run
//! that fails is reported with its own exit status while the others run; a partial
//! campaign's merge lists what is missing; the map-score campaign ranks every map; the
//! planner safety campaign keeps the arm off the rubble.

mod common;

use std::path::Path;

use common::{Outcome, temp_files, twin};
use serde_json::Value;

const SMOKE: &str = "campaigns/smoke.toml";

fn campaign(args: &[&str]) -> Outcome {
    let outcome = twin([&["campaign"], args].concat());
    println!("{}\n{}", outcome.stdout, outcome.stderr);
    outcome
}

fn run(campaign_file: &str, out: &Path, extra: &[&str]) -> Outcome {
    let out = out.display().to_string();
    campaign(&[&["run", campaign_file, "--out", &out], extra].concat())
}

/// Runs `campaign_file` into `out`, asserting it succeeds and prints `tally` (e.g. "8 runs,
/// 8 done").
fn run_ok(campaign_file: &str, out: &Path, extra: &[&str], tally: &str) {
    let outcome = run(campaign_file, out, extra);
    assert!(outcome.success, "{}", outcome.stderr);
    assert!(outcome.stdout.contains(tally), "{}", outcome.stdout);
}

fn merged(out: &Path) -> (String, Value) {
    let outcome = campaign(&["merge", &out.display().to_string()]);
    assert!(outcome.success, "merge: {}", outcome.stderr);
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let value = serde_json::from_str(&text).expect("json");
    (text, value)
}

#[test]
fn the_smoke_campaign_gives_one_summary_with_two_jobs_and_as_two_shards() {
    let dir = temp_files(&[]);
    let (local, sharded) = (dir.path().join("local"), dir.path().join("sharded"));
    run_ok(SMOKE, &local, &["--jobs", "2"], "8 runs, 8 done");
    // Two shards, the second as a Slurm array task would run it (its index from the
    // environment is tested in the library; here both take --shard).
    for shard in ["1/2", "0/2"] {
        run_ok(
            SMOKE,
            &sharded,
            &["--jobs", "1", "--shard", shard],
            "4 runs, 4 done",
        );
    }
    let (local_text, summary) = merged(&local);
    let (sharded_text, _) = merged(&sharded);
    assert_eq!(local_text, sharded_text, "the same summary, byte for byte");
    assert_eq!(summary["done"], 8);
    assert_eq!(summary["missing"].as_array().map(Vec::len), Some(0));
    let cells = summary["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 4, "two scenes by two profiles");
    for cell in cells {
        let ratio = &cell["figures"]["summary.max_error_ratio_pct"];
        let (count, mean) = (
            ratio["count"].as_u64(),
            ratio["mean"].as_f64().expect("mean"),
        );
        println!(
            "{}: max error ratio mean {mean:.2} % over {count:?}",
            cell["cell"]
        );
        assert_eq!(count, Some(2), "two replicates");
        assert!((0.0..10.0).contains(&mean), "{mean} %");
    }
    let csv = std::fs::read_to_string(local.join("summary.csv")).expect("summary.csv");
    assert!(csv.starts_with("cell,figure,count,failures,mean,std,min,p5,p50,p95,max\n"));
    // Each figure is plotted twice; the valley's and the cave's columns are named, the
    // axis has the unit, and the paper's largest error ratio is a dashed line.
    let plots = local.join("plots");
    for figure in ["summary.max_error_ratio_pct", "scans"] {
        for ext in ["svg", "png"] {
            let path = plots.join(format!("{figure}.{ext}"));
            let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            println!("{}: {bytes} bytes", path.display());
            assert!(bytes > 1000, "{}: {bytes} bytes", path.display());
        }
    }
    let svg = std::fs::read_to_string(plots.join("summary.max_error_ratio_pct.svg")).expect("svg");
    for text in [
        "valley",
        "cave",
        "profile.name=real",
        "max error ratio (%)",
        "paper",
    ] {
        assert!(svg.contains(text), "{text:?} not in the plot");
    }
    let scans = std::fs::read_to_string(plots.join("scans.svg")).expect("svg");
    assert!(scans.contains("scans (count)") && !scans.contains("paper"));
    for cell in cells {
        let ratio = &cell["figures"]["summary.max_error_ratio_pct"];
        println!("{}: the paper's {}", cell["cell"], ratio["paper"]);
        assert!(ratio["paper"].as_f64().is_some_and(|p| p > 0.0), "{ratio}");
    }
    // The replicates of a cell have seeds of their own, from the campaign's seed and the
    // run's id: the two valley runs of one profile differ.
    let manifest: Value = serde_json::from_str(
        &std::fs::read_to_string(local.join("manifest.json")).expect("manifest"),
    )
    .expect("json");
    let seeds: Vec<u64> = manifest["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .map(|r| r["seed"].as_u64().expect("seed"))
        .collect();
    let mut distinct = seeds.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), seeds.len(), "{seeds:?}");
}

#[test]
fn a_campaign_resumes_where_it_stopped_and_a_merge_lists_what_is_missing() {
    let dir = temp_files(&[]);
    let out = dir.path().join("smoke");
    assert!(run(SMOKE, &out, &["--shard", "0/4"]).success);
    let (_, partial) = merged(&out);
    assert_eq!(partial["done"], 2);
    assert_eq!(partial["missing"].as_array().map(Vec::len), Some(6));
    // Again without --resume: refused, and nothing is lost.
    let again = run(SMOKE, &out, &["--shard", "0/4"]);
    assert_eq!(again.code, Some(1), "{}", again.stderr);
    assert!(again.stderr.contains("--resume"), "{}", again.stderr);
    run_ok(SMOKE, &out, &["--resume"], "8 runs, 6 done, 2 skipped");
    let (_, whole) = merged(&out);
    assert_eq!(whole["done"], 8);
}

#[test]
fn a_failed_run_has_its_own_exit_status_and_a_bad_campaign_file_is_named() {
    let root = common::root().display().to_string();
    let dir = temp_files(&[
        (
            "failing.toml",
            &format!(
                "name = \"failing\"\nscenarios = [\"{root}/scenarios/valley.toml\"]\n\
                 [grid]\n\"sensors.lrf.noise_scale\" = [1.0, 500.0]\n"
            ),
        ),
        ("bad.toml", "name = \"bad\"\nscenarios = []\n"),
    ]);
    let failing = dir.path().join("failing.toml").display().to_string();
    let out = dir.path().join("out");
    let outcome = run(&failing, &out, &[]);
    assert_eq!(outcome.code, Some(3), "a run failed: {}", outcome.stderr);
    assert!(outcome.stdout.contains("1 done"), "{}", outcome.stdout);
    assert!(outcome.stderr.contains("noise_scale"), "{}", outcome.stderr);
    let (_, summary) = merged(&out);
    assert_eq!(summary["failed"], 1);
    let bad = dir.path().join("bad.toml").display().to_string();
    let outcome = run(&bad, &dir.path().join("bad_out"), &[]);
    assert_eq!(outcome.code, Some(1), "{}", outcome.stderr);
    assert!(
        outcome.stderr.contains("bad.toml") && outcome.stderr.contains("scenarios"),
        "{}",
        outcome.stderr
    );
}

#[test]
fn the_map_score_campaign_ranks_every_map_and_tells_the_odometry_from_the_registrations() {
    let dir = temp_files(&[]);
    let out = dir.path().join("map_score");
    run_ok(
        "campaigns/map_score.toml",
        &out,
        &["--jobs", "2"],
        "64 runs, 64 done",
    );
    let (_, summary) = merged(&out);
    let ranks = summary["score_ranks"].as_array().expect("score_ranks");
    let rank = |method: &str, score: &str, truth: &str| {
        ranks
            .iter()
            .find(|r| r["method"] == method && r["score"] == score && r["truth"] == truth)
            .unwrap_or_else(|| panic!("no rank of {method} {score} {truth}"))
    };
    let offsets = "map_score.scan_offset_rms_mm";
    for method in [
        "odometry",
        "icp_nearest",
        "icp_interpolated",
        "icp_local_map",
        "icp_pose_graph",
    ] {
        let r = rank(method, offsets, "map_rms_mm");
        println!("{method}: rho {} over {} maps", r["spearman"], r["maps"]);
        assert_eq!(r["maps"], 64, "{r}");
    }
    let all = rank("all", offsets, "map_rms_mm");
    let rho = all["spearman"].as_f64().expect("defined over 320 maps");
    println!("all: rho {rho:.2} over {} maps", all["maps"]);
    assert_eq!(all["maps"], 320);
    assert!(rho > 0.45, "rank correlation over all maps {rho:.2}");
    // In every cell the odometry's scans lie furthest apart.
    for cell in summary["cells"].as_array().expect("cells") {
        let mean = |method: &str| {
            cell["figures"][format!("mapping.{method}.map_score.scan_offset_rms_mm")]["mean"]
                .as_f64()
                .unwrap_or(f64::NAN)
        };
        let odometry = mean("odometry");
        for method in [
            "icp_nearest",
            "icp_interpolated",
            "icp_local_map",
            "icp_pose_graph",
        ] {
            println!(
                "{}: odometry {odometry:.2} mm, {method} {:.2} mm",
                cell["cell"],
                mean(method)
            );
            assert!(odometry > mean(method), "{}: {method}", cell["cell"]);
        }
    }
}

/// The view planner's safety campaign: 50 planned runs on ten seeded rubble piles within
/// the arm's reach, five seeded robots of the real profile each; the twin's physics counts
/// no touch of the arm and the scene in any (measured: none in 50, 8 to 10 views each).
#[test]
fn the_planner_never_lets_the_arm_touch_the_rubble_in_fifty_seeded_runs() {
    let dir = temp_files(&[]);
    let out = dir.path().join("planner_safety");
    run_ok(
        "campaigns/planner_safety.toml",
        &out,
        &["--jobs", "2"],
        "50 runs, 50 done",
    );
    let (_, summary) = merged(&out);
    let cells = summary["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 10);
    for cell in cells {
        let figure = |name: &str, stat: &str| {
            cell["figures"][name][stat]
                .as_f64()
                .unwrap_or_else(|| panic!("{name} {stat} in {}", cell["cell"]))
        };
        println!(
            "{}: contacts max {}, views {}..{}, quality {:.0}..{:.0}",
            cell["cell"],
            figure("arm_contacts", "max"),
            figure("planned.views", "min"),
            figure("planned.views", "max"),
            figure("planned.quality_sum", "min"),
            figure("planned.quality_sum", "max"),
        );
        assert_eq!(figure("arm_contacts", "count"), 5.0, "{}", cell["cell"]);
        assert_eq!(figure("arm_contacts", "max"), 0.0, "{}", cell["cell"]);
        assert!(figure("planned.views", "min") >= 3.0, "{}", cell["cell"]);
    }
}
