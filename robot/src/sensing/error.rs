//! Why a sensing run could not be carried out.

use crate::devices::DeviceError;
use crate::kinematics::{ArmJoints, IkError};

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
    /// A mapping drive's height the arm cannot hold the sensor flat at (checked before the
    /// robot moves).
    #[error("mapping.drive: {target} is out of the arm's reach")]
    DriveOutOfReach {
        /// The height or heights, described.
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

impl SensingError {
    /// The arm at `angles` did not settle on `joints` within `timeout_s`: names the joint
    /// furthest from its target.
    pub fn arm_not_settled(
        sweep: usize,
        target: String,
        joints: ArmJoints,
        angles: ArmJoints,
        timeout_s: f64,
    ) -> Self {
        let (index, _) = joints
            .to_array()
            .iter()
            .zip(angles.to_array())
            .map(|(t, a)| (t - a).abs())
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (i, e)| {
                if e > best.1 { (i, e) } else { best }
            });
        Self::ArmNotSettled {
            sweep,
            target,
            joint: ArmJoints::NAMES[index],
            angle_deg: angles.to_array()[index].to_degrees(),
            target_deg: joints.to_array()[index].to_degrees(),
            timeout_s,
        }
    }
}
