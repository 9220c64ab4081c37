//! Why a sensing run could not be carried out.

use crate::devices::DeviceError;
use crate::kinematics::IkError;

/// A sensing run that stopped, and why.
#[derive(Debug, thiserror::Error)]
pub enum SensingError {
    /// A sweep target the arm cannot reach (checked for every target before the arm moves).
    #[error("sensing.sweep[{sweep}] target {target} is out of the arm's reach")]
    Unreachable {
        /// Which sweep.
        sweep: usize,
        /// The target, described.
        target: String,
        /// Why the inverse kinematics failed.
        #[source]
        source: IkError,
    },
    /// The arm did not settle on its target in time: blocked by the scene or a servo fault.
    #[error(
        "the arm did not settle within {timeout_s} s on sweep {sweep} target {target}: joint \
         '{joint}' is at {angle_deg:.2} deg, target {target_deg:.2} deg (blocked by the scene, \
         or a servo failed)"
    )]
    ArmNotSettled {
        /// Which sweep.
        sweep: usize,
        /// The target, described.
        target: String,
        /// The joint furthest from its target.
        joint: &'static str,
        /// Its angle, deg.
        angle_deg: f64,
        /// Its target, deg.
        target_deg: f64,
        /// How long the controller waited, s.
        timeout_s: f64,
    },
    /// The accelerometer gave no usable gravity direction.
    #[error(
        "the accelerometer reads {specific_force_mps2:.3} m/s^2 in all: no gravity direction to \
         estimate the tilt from"
    )]
    NoGravity {
        /// The magnitude it read, m/s^2.
        specific_force_mps2: f64,
    },
    /// A device failed.
    #[error(transparent)]
    Device(#[from] DeviceError),
}
