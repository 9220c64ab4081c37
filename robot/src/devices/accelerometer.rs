//! The body's 3-axis accelerometer.

use nalgebra::Vector3;

use super::DeviceError;
use crate::time::Timestamp;

/// One accelerometer sample: the specific force (acceleration minus gravity; +9.81 m/s^2
/// up when at rest) in the sensor's frame (`imu_link`), m/s^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelSample {
    /// When it was sampled.
    pub stamp: Timestamp,
    /// Specific force in imu_link, m/s^2.
    pub specific_force_mps2: Vector3<f64>,
}

/// A 3-axis accelerometer fixed to the body.
pub trait Accelerometer {
    /// The latest sample.
    fn read_acceleration(&mut self) -> Result<AccelSample, DeviceError>;
}
