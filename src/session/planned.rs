//! A planned run (`plan = "auto"`) in the session: the planner's coverage map, the robot's
//! body and the target poses made from the scenario's `[planner]` table, and each view
//! shown to the observer with the map after it.

use std::cell::RefCell;

use crawler_robot::devices::Robot;
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::planner::{
    CoverageMap, MeasurementQuality, PlannedRun, RobotBody, ViewPlan, run_planned,
};
use crawler_robot::sensing::{SensingController, SensingError};

use super::{Loaded, RunObserver};
use crate::error::{Error, Result};

/// Runs the views of `loaded`'s `[planner]` on `robot` through `controller`; the outer
/// error refuses a planner that cannot start (before the arm moves), the inner one is
/// the run stopping part-way.
pub(super) fn run_views<O: RunObserver>(
    loaded: &Loaded,
    robot: &mut impl Robot,
    controller: &SensingController<'_>,
    observer: &RefCell<O>,
) -> Result<std::result::Result<PlannedRun, SensingError>> {
    let scenario = &loaded.scenario;
    let source = scenario.source.display();
    let config = scenario
        .planner
        .as_ref()
        .ok_or_else(|| Error::format(&source, "plan = \"auto\" needs a [planner] table"))?;
    let targets = config
        .targets
        .poses(loaded.arm.body_top_height_m())
        .map_err(|err| Error::format(&source, err.in_table("planner.targets")))?;
    let mut map = CoverageMap::new(
        config.map_region(&targets),
        config.voxel_m,
        MeasurementQuality::default(),
    )
    .map_err(|err| Error::format(&source, format!("[planner]: {err}")))?;
    let body = RobotBody::new(&loaded.description, &loaded.arm, config.clearance_m);
    let plan = ViewPlan {
        interest: &config.region,
        targets: &targets,
        body: &body,
        budget: config.budget(&scenario.sensing.settle, controller.feedback()),
        settle: scenario.sensing.settle,
        tilt: scenario.sensing.tilt,
    };
    let parked = ArmJoints::from_degrees(scenario.robot.arm_deg);
    Ok(run_planned(
        controller,
        robot,
        &mut map,
        &plan,
        parked,
        |scan| observer.borrow_mut().scan(scan),
        |view, map| observer.borrow_mut().view(view, map),
    ))
}
