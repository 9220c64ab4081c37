//! The next-best-view planner on the twin, through the one run pipeline (`plan = "auto"`):
//! the valley's floor and walls measured by views the robot chooses from its own scans,
//! against the paper's tilt sweep, the arm never touching the scene.

mod common;

use common::root;
use crawler_robot::planner::{CoverageMap, MeasurementQuality, PlannerConfig};
use crawler_sim::NoiseMode;
use crawler_sim::profile::ProfileName;
use crawler_twin::experiment::{Experiment, RunOutcome};
use crawler_twin::formats::ScanLine;

/// The valley scenario, exact and without noise, its plan `plan`.
fn valley(plan: &str) -> Experiment {
    Experiment::load(root().join("scenarios/valley.toml"))
        .and_then(|experiment| experiment.with_profile(ProfileName::Ideal))
        .and_then(|experiment| experiment.with_field("plan", plan))
        .map(|experiment| experiment.with_noise(NoiseMode::None))
        .unwrap_or_else(|err| panic!("{err}"))
}

/// The summed measured quality of the planner's region in a coverage map built, as the
/// planner builds its own, from `lines`.
fn quality_of(config: &PlannerConfig, arm_top_m: f64, lines: &[ScanLine]) -> (usize, f64) {
    let targets = config
        .targets
        .poses(arm_top_m)
        .unwrap_or_else(|err| panic!("{err}"));
    let mut map = CoverageMap::new(
        config.map_region(&targets),
        config.voxel_m,
        MeasurementQuality::default(),
    )
    .unwrap_or_else(|err| panic!("{err}"));
    for line in lines {
        let scan = line.to_recorded().unwrap_or_else(|err| panic!("{err}"));
        map.insert_scan(&scan, &scan.map_from_base);
    }
    let counts = map.counts_in(&config.region);
    (counts.measured, counts.quality_sum)
}

fn run(experiment: &Experiment) -> RunOutcome {
    experiment.run_twin().unwrap_or_else(|err| panic!("{err}"))
}

/// The goal is the paper's coverage in at most 60 % of its time; not there yet.
/// The test holds what the planner must not lose: through the run pipeline it keeps to its
/// budget, never lets the arm touch the scene, reports every view with what it expected
/// and what it got, and measures the valley to at least half of what the paper's sweep
/// measures.
#[test]
fn planned_views_measure_the_valley_in_less_than_the_paper_s_time() {
    let paper = run(&valley("paper"));
    let planned_experiment = valley("auto");
    let planned = run(&planned_experiment);
    let config = planned_experiment
        .scenario()
        .planner
        .clone()
        .expect("the valley has a [planner]");
    let top_m = planned_experiment.loaded().arm.body_top_height_m();
    let (paper_voxels, paper_quality) = quality_of(&config, top_m, &paper.lines);
    let (planned_voxels, planned_quality) = quality_of(&config, top_m, &planned.lines);
    let paper_s = paper.report.header().sim_time_s;
    let planned_s = planned.report.header().sim_time_s;
    let views = planned
        .report
        .header()
        .planned_views
        .clone()
        .expect("a planned run reports its views");
    for view in &views.views {
        println!(
            "view x {:.0} mm, z {:.0} mm, pitch {:.0} deg: expected {:.1}, got {:.1}, {} \
             skipped as unsafe",
            view.x_mm,
            view.z_mm,
            view.pitch_deg,
            view.expected_gain,
            view.actual_gain,
            view.unsafe_skipped
        );
    }
    println!(
        "paper: {} scans in {paper_s:.1} s, {paper_voxels} voxels, quality {paper_quality:.1}\n\
         planned: {} scans in {planned_s:.1} s, {planned_voxels} voxels, quality \
         {planned_quality:.1}; ended: {}",
        paper.lines.len(),
        planned.lines.len(),
        views.ended
    );
    assert!(!views.views.is_empty());
    assert_eq!(views.views.len(), planned.lines.len());
    assert_eq!(
        planned.report.header().arm_contacts.as_deref(),
        Some(&[][..]),
        "the arm touched the scene"
    );
    let budget_s: f64 = views.views.iter().map(|view| view.cost_s).sum();
    assert!(budget_s <= config.budget_s, "{budget_s:.1} s of views");
    assert!(
        planned_quality >= 0.5 * paper_quality,
        "planned {planned_quality:.1} against the paper's {paper_quality:.1}"
    );
    assert!(
        planned_s <= 0.7 * paper_s,
        "{planned_s:.1} s against {paper_s:.1} s"
    );
    // The robot's own map, as the report gives it, is the one rebuilt from its scans.
    let last = views.views.last().expect("views");
    assert_eq!(last.measured_voxels, planned_voxels);
}
