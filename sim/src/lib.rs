//! The crawler's digital twin: a rapier3d world built from the robot's URDF and a scenario,
//! with conveyor-belt tracks, force-limited servo joints and a simulated clock, behind the
//! device traits of `crawler-robot`, with an emulated URG-04LX ([`lrf`]) and accelerometer.
//!
//! Role and layers: the simulator. It depends on `crawler-robot` (the traits it implements,
//! the protocols its virtual devices answer in), rapier3d (and its parry3d), rand and the
//! mesh and image readers; never on the experiment library, the outputs or a viewer.

pub mod hw;
pub mod lrf;
pub mod profile;
pub mod scenario;

mod accelerometer;
mod arm_contacts;
mod backend;
mod clearance;
mod convert;
mod error;
mod noise_mode;
mod robot_build;
mod scene_build;
mod scene_distance;
mod servo;
mod tracks;
mod world;

pub use accelerometer::{AccelerometerConfig, AccelerometerEmulator, IMU_LINK};
pub use arm_contacts::ArmContact;
pub use backend::SimBackend;
pub use error::{Result, SimError};
pub use lrf::{LrfConfig, LrfEmulator, ScanTruth};
pub use noise_mode::NoiseMode;
pub use robot_build::LinkPlacement;
pub use scene_distance::SceneDistance;
pub use servo::{Servo, ServoLimits};
pub use tracks::{TrackDriveState, TrackSide};
pub use world::SimWorld;
