//! Drivers of the real robot's devices, over a [`Transport`](crate::link::Transport): the
//! URG-04LX (SCIP 2.0). Each implements the device traits the controller is written
//! against, so the same controller runs on the twin and on the robot.

mod urg;
mod urg_error;

pub use urg::{UrgConfig, UrgDriver, UrgStats};
pub use urg_error::UrgError;
