//! The paper's 3D sensing (sec. III-E, IV): sensing plans, the controller that carries them
//! out through the device traits, the tilt estimate from the accelerometer, and the 3D
//! points of eq. (1).

mod controller;
mod drive_plan;
mod drive_reach;
mod error;
mod feedback;
mod moving;
mod plan;
mod points;
mod record;
mod scan_motion;
mod settle;
mod tilt;

pub use controller::{ScanAt, SensingController};
pub use drive_plan::DrivePlan;
pub use drive_reach::{DriveReach, OutOfReach};
pub use error::SensingError;
pub use feedback::{ArmFeedback, approach_from_below, wait_open_loop};
pub use moving::{MovingRun, run_moving};
pub use plan::{SensingPlan, SettleConfig, StepRange, Sweep, TiltConfig};
pub use points::{ScanPointStats, laser_points, scan_points};
pub use record::{RecordedScan, ScanTarget, SensingRun};
pub use scan_motion::ScanMotion;
pub use settle::wait_for_arm;
pub use tilt::{TiltEstimate, estimate_tilt, tilt_from_specific_force};
