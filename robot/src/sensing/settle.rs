//! Waiting for the arm to come to rest on its target before a scan.

use std::time::Duration;

use super::plan::SettleConfig;
use crate::devices::{ArmServos, Clock};
use crate::kinematics::ArmJoints;

/// The arm as it was when it settled, or as it was when the wait gave up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArmSettle {
    /// Within tolerance and still for the hold time.
    Settled(ArmJoints),
    /// Still moving or off target at the timeout.
    TimedOut(ArmJoints),
}

/// Polls the servos until every joint is within the position tolerance of `target` and
/// slower than the speed tolerance for the hold time, or the timeout passes.
pub fn wait_for_arm(
    robot: &mut (impl ArmServos + Clock),
    target: ArmJoints,
    config: &SettleConfig,
) -> Result<ArmSettle, crate::devices::DeviceError> {
    let poll = Duration::from_secs_f64(config.poll_s);
    let start = robot.now();
    let mut previous = robot.joint_angles()?;
    let mut still_since = None;
    loop {
        robot.wait(poll)?;
        let now = robot.now();
        let angles = robot.joint_angles()?;
        let speed_degps = angles.max_abs_diff(previous).to_degrees() / config.poll_s;
        let off_target_deg = angles.max_abs_diff(target).to_degrees();
        previous = angles;
        if speed_degps < config.speed_tolerance_degps
            && off_target_deg < config.position_tolerance_deg
        {
            let since = *still_since.get_or_insert(now);
            if (now - since).as_secs_f64() + 1e-9 >= config.hold_s {
                return Ok(ArmSettle::Settled(angles));
            }
        } else {
            still_since = None;
        }
        if (now - start).as_secs_f64() >= config.timeout_s {
            return Ok(ArmSettle::TimedOut(angles));
        }
    }
}
