//! A sensing run the planner plans as it goes: the robot standing, each next view chosen
//! from what its scans so far show, taken through the sensing controller as a plan's scans
//! are.

use super::coverage_map::{CoverageMap, beams_of};
use super::facing::FacingPoint;
use super::region::Region;
use super::robot_body::RobotBody;
use super::sweep_choice::SweepConfig;
use super::view_choice::ViewSearch;
use super::view_loop::{TakenView, ViewBudget, ViewsEnded};
use crate::devices::Robot;
use crate::kinematics::{ArmJoints, PlanarPose};
use crate::sensing::{
    RecordedScan, ScanAt, ScanTarget, SensingController, SensingError, SensingRun, SettleConfig,
    TiltConfig, estimate_tilt,
};

/// What a planned run took and why it stopped.
#[derive(Debug, Clone)]
pub struct PlannedRun {
    /// The scans, in order, as a plan's.
    pub run: SensingRun,
    /// Each view as the planner scored it, with what it added.
    pub views: Vec<TakenView>,
    /// Why it stopped.
    pub ended: ViewsEnded,
}

/// How a planned run looks.
#[derive(Debug, Clone)]
pub struct ViewPlan<'a> {
    /// The region whose surfaces it is to measure, map frame.
    pub interest: &'a Region,
    /// The laser poses in base_link it chooses among.
    pub targets: &'a [PlanarPose],
    /// The sweeps it may build through them.
    pub sweeps: SweepConfig,
    /// The points it is to read as well as it can.
    pub facing: &'a [FacingPoint],
    /// The robot's body, which the arm keeps clear of, and its clearance from what the
    /// scans measured.
    pub body: &'a RobotBody,
    /// When it stops.
    pub budget: ViewBudget,
    /// The arm's settling.
    pub settle: SettleConfig,
    /// The tilt estimate, taken once with the robot standing.
    pub tilt: TiltConfig,
}

/// Runs `plan` on `robot` through `controller`, the arm starting at `start` (its parking
/// pose), each scan added to `map` and shown to `on_scan` as it is recorded, each view
/// shown to `on_view` with the map after it.
pub fn run_planned(
    controller: &SensingController<'_>,
    robot: &mut impl Robot,
    map: &mut CoverageMap,
    plan: &ViewPlan<'_>,
    start: ArmJoints,
    mut on_scan: impl FnMut(&RecordedScan),
    on_view: impl FnMut(&TakenView, &CoverageMap),
) -> Result<PlannedRun, SensingError> {
    let tilt = estimate_tilt(robot, controller.base_from_imu(), &plan.tilt)?;
    let map_from_base = tilt.map_from_base();
    let mut scans: Vec<RecordedScan> = Vec::new();
    let mut last_command: Option<ArmJoints> = None;
    let search = ViewSearch {
        interest: plan.interest,
        arm: controller.arm(),
        body: plan.body,
        map_from_base,
        targets: plan.targets,
        sweeps: plan.sweeps,
        facing: plan.facing,
    };
    let (views, ended) = map.take_views(
        &search,
        start,
        &plan.budget,
        |view| -> Result<_, SensingError> {
            let at = ScanAt {
                sweep: 0,
                index: u32::try_from(scans.len()).unwrap_or(u32::MAX),
                target: ScanTarget::View {
                    x_m: view.target.x_m,
                    z_m: view.target.z_m,
                    pitch_rad: view.target.pitch_rad,
                },
                joints: view.joints,
            };
            let started = robot.now();
            let recorded = controller.scan_at(robot, at, &tilt, &plan.settle, &mut last_command)?;
            let took = robot.now() - started;
            on_scan(&recorded);
            let map_from_laser = recorded.map_from_base * recorded.base_from_laser;
            let beams = beams_of(&recorded);
            scans.push(recorded);
            Ok((map_from_laser, beams, took))
        },
        on_view,
    )?;
    Ok(PlannedRun {
        run: SensingRun { scans },
        views,
        ended,
    })
}
