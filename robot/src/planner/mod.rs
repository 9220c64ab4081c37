//! Beyond the paper: the robot chooses where to look (the paper's open problem, sec. VII).
//! What the robot knows of a region of interest from its own scans (a voxel map of unknown,
//! free and measured space, each measured voxel with how well it was measured under the
//! sensor's error model), and what a planar scan from a given pose would add to it.
//!
//! Robot side only: it uses the scans, the arm's kinematics and the sensor model, never
//! the simulator's scene, so the same planner runs on the real robot.

mod coverage_map;
mod error;
mod facing;
mod measurement_quality;
mod planned_run;
mod planner_config;
mod region;
mod robot_body;
mod surface_prior;
mod sweep_choice;
mod view_choice;
mod view_gain;
mod view_loop;
mod voxel_walk;

pub use coverage_map::{Beam, CoverageCounts, CoverageMap, VoxelState, beams_of};
pub use error::PlannerError;
pub use facing::{FacingPoint, facing_poses};
pub use measurement_quality::MeasurementQuality;
pub use planned_run::{PlannedRun, ViewPlan, run_planned};
pub use planner_config::{PlanKind, PlannerConfig, PlannerSetup, TargetGrid};
pub use region::Region;
pub use robot_body::{ArmContact, RobotBody};
pub use surface_prior::SurfacePrior;
pub use sweep_choice::{ActionKind, ScoredAction, SweepConfig, SweepPricing};
pub use view_choice::{ScoredView, ViewCost, ViewSearch};
pub use view_gain::{PlanarView, ViewGain};
pub use view_loop::{TakenView, ViewBudget, ViewsEnded};

#[cfg(test)]
mod tests;
