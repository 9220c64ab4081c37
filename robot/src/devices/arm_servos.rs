//! The arm's servos: joint targets in, joint angles out.

use super::DeviceError;
use crate::kinematics::ArmJoints;

/// The three RC servos of the sensor arm.
pub trait ArmServos {
    /// Commands the servos to move to `targets`; each moves there at its own speed limit.
    fn set_joint_targets(&mut self, targets: ArmJoints) -> Result<(), DeviceError>;

    /// Reads the servos' measured angles.
    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError>;
}
