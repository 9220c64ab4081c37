//! A planned run (`plan = "auto"`) in the session: the planner's coverage map, the robot's
//! body and the target poses made from the scenario's `[planner]` table, and each view
//! shown to the observer with the map after it.

use std::cell::RefCell;

use crawler_robot::devices::Robot;
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::planner::{PlannedRun, PlannerSetup, ViewPlan, run_planned};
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
    let PlannerSetup {
        targets,
        mut map,
        body,
    } = config
        .setup(&loaded.description, &loaded.arm, &config.region)
        .map_err(|err| Error::format(&source, format!("[planner]: {err}")))?;
    let plan = ViewPlan {
        interest: &config.region,
        targets: &targets,
        sweeps: config.sweeps,
        facing: &config.facing,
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
