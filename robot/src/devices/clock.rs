//! The robot's clock: simulated time on the twin, the wall clock on hardware.

use std::time::Duration;

use super::DeviceError;
use crate::time::Timestamp;

/// The time source the controller waits on. On the twin, waiting advances the physics, so
/// a run goes as fast as the CPU allows and repeats bit for bit.
pub trait Clock {
    /// The current time.
    fn now(&self) -> Timestamp;

    /// Lets `span` pass. Fails when the robot could not go on during it (the simulated
    /// robot tipped over, a link dropped).
    fn wait(&mut self, span: Duration) -> Result<(), DeviceError>;
}
