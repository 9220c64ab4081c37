//! The next-best-view planner on the twin, through the one run pipeline (`plan = "auto"`):
//! the valley's floor and walls measured by views the robot chooses from its own scans,
//! against the paper's tilt sweep, the arm never touching the scene.

mod common;

use common::root;
use crawler_robot::planner::PlannerConfig;
use crawler_sim::NoiseMode;
use crawler_sim::profile::ProfileName;
use crawler_twin::experiment::{Experiment, RunOutcome};
use crawler_twin::formats::ScanLine;

/// The valley scenario under `profile`, without noise, its plan `plan`.
fn valley(profile: ProfileName, plan: &str) -> Experiment {
    Experiment::load(root().join("scenarios/valley.toml"))
        .and_then(|experiment| experiment.with_profile(profile))
        .and_then(|experiment| experiment.with_field("plan", plan))
        .map(|experiment| experiment.with_noise(NoiseMode::None))
        .unwrap_or_else(|err| panic!("{err}"))
}

/// The planner's region of interest as a coverage map built, as the planner builds its
/// own, from `lines` in order: after each scan, its end time (s of robot time), the
/// region's measured voxels and their summed quality.
fn coverage_curve(
    experiment: &Experiment,
    config: &PlannerConfig,
    lines: &[ScanLine],
) -> Vec<(f64, usize, f64)> {
    let loaded = experiment.loaded();
    let mut map = config
        .setup(&loaded.description, &loaded.arm, &config.region)
        .unwrap_or_else(|err| panic!("{err}"))
        .map;
    let period_s = crawler_robot::devices::ScanGeometry::URG_04LX
        .scan_period
        .as_secs_f64();
    lines
        .iter()
        .map(|line| {
            let scan = line.to_recorded().unwrap_or_else(|err| panic!("{err}"));
            map.insert_scan(&scan, &scan.map_from_base);
            let counts = map.counts_in(&config.region);
            (
                scan.scan.stamp.as_secs_f64() + period_s,
                counts.measured,
                counts.quality_sum,
            )
        })
        .collect()
}

fn run(experiment: &Experiment) -> RunOutcome {
    experiment.run_twin().unwrap_or_else(|err| panic!("{err}"))
}

/// The goal: the paper's coverage in at most 60 % of its time. On the valley, its
/// floor and four walls, the planner's views measure as many voxels as the paper's
/// 51-scan sweep, and as much quality, well within 60 % of the sweep's time: with the
/// servos' angles read back (the ideal profile) by 8.1 s (voxels, 48 %) and 7.3 s
/// (quality, 43 %) of 16.8 s; without angle feedback (the paper's RC servos, the real
/// profile), where every move that ends a joint downwards is two moves to come from below,
/// by 15.3 s (voxels, 46 %) and 14.7 s (quality, 44 %) of 33.3 s: there the tilt sweeps
/// it builds step the wrist the way that needs no such approach. Through the run pipeline
/// it keeps to its budget, never lets the arm touch the scene, and reports every view with
/// what it expected and what it got.
#[test]
fn planned_views_cover_the_valley_in_at_most_60_percent_of_the_paper_s_time() {
    for profile in [ProfileName::Ideal, ProfileName::Real] {
        let paper = run(&valley(profile, "paper"));
        let planned_experiment = valley(profile, "auto");
        let planned = run(&planned_experiment);
        let config = planned_experiment
            .scenario()
            .planner
            .clone()
            .expect("the valley has a [planner]");
        let paper_curve = coverage_curve(&planned_experiment, &config, &paper.lines);
        let planned_curve = coverage_curve(&planned_experiment, &config, &planned.lines);
        let &(paper_s, paper_voxels, paper_quality) = paper_curve.last().expect("scans");
        let reached_s = planned_curve
            .iter()
            .find(|(_, voxels, _)| *voxels >= paper_voxels)
            .map_or(f64::INFINITY, |(time_s, _, _)| *time_s);
        let quality_s = planned_curve
            .iter()
            .find(|(_, _, quality)| *quality >= paper_quality)
            .map_or(f64::INFINITY, |(time_s, _, _)| *time_s);
        let views = planned
            .report
            .header()
            .planned_views
            .clone()
            .expect("a planned run reports its views");
        let &(planned_s, planned_voxels, planned_quality) = planned_curve.last().expect("views");
        println!(
            "{profile:?}: paper {} scans, {paper_voxels} voxels, quality {paper_quality:.1} \
             by {paper_s:.1} s; planned {} views, its voxels by {reached_s:.1} s ({:.0} %), \
             its quality by {quality_s:.1} s ({:.0} %), {planned_voxels} voxels and quality \
             {planned_quality:.1} by {planned_s:.1} s; ended: {}",
            paper.lines.len(),
            planned.lines.len(),
            100.0 * reached_s / paper_s,
            100.0 * quality_s / paper_s,
            views.ended
        );
        assert_eq!(views.views.len(), planned.lines.len());
        assert_eq!(
            planned.report.header().arm_contacts.as_deref(),
            Some(&[][..]),
            "{profile:?}: the arm touched the scene"
        );
        assert!(
            reached_s <= 0.6 * paper_s && quality_s <= 0.6 * paper_s,
            "{profile:?}: the paper's {paper_voxels} voxels by {reached_s:.1} s and its \
             quality {paper_quality:.1} by {quality_s:.1} s; its sweep took {paper_s:.1} s"
        );
        // The robot's own map, as the report gives it, is the one rebuilt from its scans.
        let last = views.views.last().expect("views");
        assert_eq!(last.measured_voxels, planned_voxels);
        let budget_s: f64 = planned_curve.last().map_or(0.0, |(t, _, _)| *t)
            - planned_curve.first().map_or(0.0, |(t, _, _)| *t);
        assert!(
            budget_s <= config.budget_s,
            "{profile:?}: {budget_s:.1} s of views"
        );
    }
}

/// Point e's mean signed error on the far wall (the paper's reading there, its most
/// grazing face), mm, over `seeds` robots of `experiment`.
fn e_on_far_wall_mm(experiment: &Experiment, seeds: u64) -> f64 {
    let study = crawler_twin::study::seed_study(experiment, seeds, None, &())
        .unwrap_or_else(|err| panic!("{err}"));
    study
        .points
        .iter()
        .find(|point| point.name == "e")
        .and_then(|point| point.grazing.as_ref())
        .and_then(|reading| reading.signed_error_mm.as_ref())
        .map(|spread| spread.mean)
        .unwrap_or_else(|| panic!("e not read on its grazing face"))
}

/// The paper's claim about e (sec. VII, "this error could be improved if the location of
/// the sensor so that it can face to the right position to the point") put to the planner,
/// under the sensor's own error (the range shortening at incidence, everything else
/// exact, the scenario's noise): asked to read e on the far wall (`valley_facing_e.toml`'s
/// `[[planner.facing]]`), the planner reads it at under half the error of the hand-placed
/// sweep that faces e. The same planner not asked to face e is printed beside them: where
/// its views happen to cross e it reads it as well (measured, 4 seeds: facing -6.1 mm,
/// unasked -7.1, by hand -38.7; docs/planner.md has 16 seeds and the real profile).
#[test]
fn asked_to_face_e_the_planner_reads_it_on_the_far_wall_nearer_the_truth_than_by_hand() {
    const SEEDS: u64 = 4;
    let sensor_only = |plan: &str| {
        Experiment::load(root().join("scenarios/valley_facing_e.toml"))
            .and_then(|experiment| experiment.with_profile(ProfileName::Ideal))
            .and_then(|experiment| experiment.with_field("profile.incidence_bias", true))
            .and_then(|experiment| experiment.with_field("plan", plan))
            .unwrap_or_else(|err| panic!("{err}"))
    };
    let facing = e_on_far_wall_mm(&sensor_only("auto"), SEEDS);
    let unasked = sensor_only("auto")
        .with_field("planner.facing", Vec::<i64>::new())
        .unwrap_or_else(|err| panic!("{err}"));
    let unasked = e_on_far_wall_mm(&unasked, SEEDS);
    let by_hand = e_on_far_wall_mm(&sensor_only("paper"), SEEDS);
    // The run faces e: an action aimed at it, and e read at its end as well as the arm's
    // squarest view reads it (at 66 deg from 1.06 m).
    let run = run(&sensor_only("auto"));
    let views = run
        .report
        .header()
        .planned_views
        .clone()
        .expect("a planned run");
    let read = views
        .views
        .last()
        .and_then(|view| view.facing_quality.first().copied())
        .unwrap_or(0.0);
    println!("e's facing quality at the end of seed 0: {read:.3}");
    assert!(
        views
            .views
            .iter()
            .any(|view| view.kind == crawler_robot::planner::ActionKind::Facing),
        "no facing action"
    );
    assert!(read > 0.3, "e read at quality {read:.3}");
    println!(
        "e on the far wall, mean of {SEEDS} seeds: facing {facing:.1} mm, the planner not \
         asked {unasked:.1} mm, the hand-placed sweep {by_hand:.1} mm"
    );
    assert!(
        facing.abs() < 0.5 * by_hand.abs(),
        "facing {facing:.1} mm, unasked {unasked:.1} mm, by hand {by_hand:.1} mm"
    );
}
