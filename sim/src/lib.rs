//! The crawler's digital twin: a rapier3d world built from the robot's URDF and a scenario,
//! with conveyor-belt tracks, force-limited servo joints and a simulated clock, behind the
//! device traits of `crawler-robot`.

pub mod scenario;

mod backend;
mod convert;
mod error;
mod robot_build;
mod scene_build;
mod servo;
mod tracks;
mod world;

pub use backend::SimBackend;
pub use error::{Result, SimError};
pub use robot_build::LinkPlacement;
pub use servo::{Servo, ServoLimits};
pub use tracks::{TrackDriveState, TrackSide};
pub use world::SimWorld;
