//! The next-best-view planner on the twin: the valley's floor and walls, measured by views
//! the robot chooses from its own scans, against the paper's tilt sweep.

mod common;

use common::{arm_model, backend_with, scenario};
use crawler_robot::devices::Clock;
use crawler_robot::kinematics::{ArmJoints, PlanarPose};
use crawler_robot::planner::{
    CoverageMap, MeasurementQuality, Region, ViewBudget, ViewCost, ViewPlan, ViewsEnded,
    run_planned,
};
use crawler_robot::sensing::{ArmFeedback, SensingController};
use crawler_sim::NoiseMode;
use crawler_sim::profile::ProfileName;

/// The valley in the robot's levelled frame (base_link at the start): 320 mm long from
/// 250 mm ahead, 1 m wide between the side blocks, 610 mm deep.
fn valley_interest() -> Region {
    Region {
        min_m: [0.26, -0.5, -0.75],
        max_m: [0.56, 0.5, -0.05],
    }
}

/// The robot's surroundings the map covers.
fn surroundings() -> Region {
    Region {
        min_m: [-0.2, -0.7, -0.8],
        max_m: [1.2, 0.7, 0.8],
    }
}

/// Laser poses in base_link the planner chooses among: 140..440 mm ahead, 50..350 mm above
/// the upper surface, level to 90 deg nose down.
fn targets(top_m: f64) -> Vec<PlanarPose> {
    let mut targets = Vec::new();
    for x_mm in [140.0, 240.0, 340.0, 440.0_f64] {
        for above_mm in [50.0, 150.0, 250.0, 350.0_f64] {
            for pitch_deg in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0_f64] {
                targets.push(PlanarPose::new(
                    x_mm * 1e-3,
                    top_m + above_mm * 1e-3,
                    pitch_deg.to_radians(),
                ));
            }
        }
    }
    targets
}

/// The goal is the paper's coverage in at most 60 % of its time; not there yet.
/// Measured (ideal profile, no noise, seed 0): the paper's 51 scans in 16.3 s measure the
/// valley to a quality sum of 282.8 (350 voxels); the planner, given 60 % of that time,
/// takes 11 views in 6.2 s and stops at its budget with 224.6 (300 voxels), 79 % of the
/// paper's in 38 % of its time. The test holds what the planner must not lose: it runs
/// through the sensing controller on the twin, keeps to its budget and measures the valley
/// to at least half of the paper's.
#[test]
fn planned_views_measure_the_valley_in_less_than_the_paper_s_time() {
    // The exact robot, read with angle feedback as the controller is told to.
    let mut valley = scenario("valley");
    valley.profile.name = ProfileName::Ideal;
    let arm = arm_model(&valley);
    let base_from_imu = nalgebra::UnitQuaternion::identity();
    let controller =
        SensingController::new(&arm, base_from_imu).with_feedback(ArmFeedback::Measured);
    let new_map = || {
        CoverageMap::new(surroundings(), 0.02, MeasurementQuality::default())
            .unwrap_or_else(|err| panic!("{err}"))
    };

    // The paper's plan: a tilt sweep 0..90 deg in 1.8 deg steps.
    let mut robot = backend_with(&valley, 0, NoiseMode::None);
    let start = robot.now();
    let paper = controller
        .run(&mut robot, &valley.sensing, |_| {})
        .unwrap_or_else(|err| panic!("{err}"));
    let paper_s = (robot.now() - start).as_secs_f64();
    let mut paper_map = new_map();
    for scan in &paper.scans {
        paper_map.insert_scan(scan, &scan.map_from_base);
    }
    let paper_counts = paper_map.counts_in(&valley_interest());

    // The planner, with 60 % of the paper's time.
    let mut robot = backend_with(&valley, 0, NoiseMode::None);
    let mut map = new_map();
    let interest = valley_interest();
    let targets = targets(arm.body_top_height_m());
    let plan = ViewPlan {
        interest: &interest,
        targets: &targets,
        budget: ViewBudget {
            budget: std::time::Duration::from_secs_f64(0.6 * paper_s),
            min_gain_per_s: 1.0,
            cost: ViewCost::default(),
            step_stride: 4,
        },
        settle: valley.sensing.settle,
        tilt: valley.sensing.tilt,
    };
    let start = robot.now();
    let parked = ArmJoints::from_degrees(valley.robot.arm_deg);
    let planned = run_planned(&controller, &mut robot, &mut map, &plan, parked, |_| {})
        .unwrap_or_else(|err| panic!("{err}"));
    let planned_s = (robot.now() - start).as_secs_f64();
    let planned_counts = map.counts_in(&interest);
    for view in &planned.views {
        println!(
            "view x {:.0} mm, z {:.0} mm, pitch {:.0} deg: expected {:.1}, got {:.1}",
            view.view.target.x_m * 1e3,
            view.view.target.z_m * 1e3,
            view.view.target.pitch_rad.to_degrees(),
            view.view.gain.total(),
            view.actual_gain
        );
    }
    println!(
        "paper: {} scans in {paper_s:.1} s, {paper_counts:?}\nplanned: {} scans in \
         {planned_s:.1} s, {planned_counts:?}, ended {:?}",
        paper.scans.len(),
        planned.run.scans.len(),
        planned.ended
    );
    assert!(!planned.views.is_empty());
    assert!(matches!(
        planned.ended,
        ViewsEnded::GainTooLow { .. } | ViewsEnded::BudgetSpent
    ));
    assert!(
        planned_counts.quality_sum >= 0.5 * paper_counts.quality_sum,
        "planned {planned_counts:?} against the paper's {paper_counts:?}"
    );
    assert!(
        planned_s <= 0.6 * paper_s,
        "{planned_s:.1} s against {paper_s:.1} s"
    );
    assert_eq!(planned.run.scans.len(), planned.views.len());
}
