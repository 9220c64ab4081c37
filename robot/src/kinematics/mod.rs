//! Arm kinematics from the robot description: the planar 3-joint arm that carries the
//! laser, forward ([`ArmModel::base_from_laser`]) and analytic inverse
//! ([`ArmModel::solve`], [`ArmModel::solve_flat`]).

mod arm_joints;
mod error;

pub use arm_joints::ArmJoints;
pub use error::IkError;
