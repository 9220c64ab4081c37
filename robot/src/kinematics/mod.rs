//! Arm kinematics from the robot description: the planar 3-joint arm that carries the
//! laser, forward ([`ArmModel::base_from_laser`]) and analytic inverse
//! ([`ArmModel::solve`], [`ArmModel::solve_flat`]).

mod arm_joints;
mod arm_model;
mod calibration;
mod elbow_branch;
mod error;
mod flat;
mod forward;
mod inverse;
mod joint_limit;
mod link_poses;
mod planar_chain;
mod planar_pose;
mod servo_response;

pub use arm_joints::ArmJoints;
pub use arm_model::ArmModel;
pub use calibration::{ArmCalibration, CalibrationFileError};
pub use elbow_branch::ElbowBranch;
pub use error::IkError;
pub use joint_limit::JointLimit;
pub use link_poses::RobotLinkPoses;
pub use planar_pose::PlanarPose;
pub use servo_response::ServoResponse;

#[cfg(test)]
mod tests;
