//! The seam between the host code and the robot: small traits for what the host talks to.
//!
//! The controller and mapper use only these; the twin (`crawler-sim`) and the hardware
//! drivers implement them. A backend that offers all of them is a [`Robot`].

mod accelerometer;
mod arm_servos;
mod clock;
mod error;
mod range_finder;
mod track_drive;

pub use accelerometer::{AccelSample, Accelerometer};
pub use arm_servos::ArmServos;
pub use clock::Clock;
pub use error::DeviceError;
pub use range_finder::{LaserScan, RangeFinder, RangeReading, ScanGeometry};
pub use track_drive::{TrackDrive, TrackSpeeds, TrackTravel};

/// Everything the controller drives: tracks, arm, range finder, accelerometer and clock of
/// one robot, simulated or real.
pub trait Robot: TrackDrive + ArmServos + RangeFinder + Accelerometer + Clock {}

impl<T: TrackDrive + ArmServos + RangeFinder + Accelerometer + Clock> Robot for T {}
