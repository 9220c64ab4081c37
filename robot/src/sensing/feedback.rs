//! What the host knows of its arm's angles. The paper's arm is RC servos driven by a
//! microcontroller with no angle feedback: the host knows only what it commanded, so it
//! waits for a move by time and puts the commanded angles into eq. (1).

use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::plan::SettleConfig;
use crate::devices::{ArmServos, Clock, DeviceError};
use crate::kinematics::{ArmJoints, JointLimit};

/// Where the joint angles of eq. (1) come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmFeedback {
    /// The servos' measured angles (a servo that reports them, or the ideal twin).
    #[default]
    Measured,
    /// The commanded angles: the real robot's RC servos report nothing.
    Commanded,
}

/// Without feedback, waits for the arm to move from `from` to `to`: the largest angle
/// change at its servo's rated speed (from an unknown start, `None`: the widest move its
/// limits allow), then `config.open_loop_wait_s` for it to come to rest.
pub fn wait_open_loop(
    robot: &mut impl Clock,
    from: Option<ArmJoints>,
    to: ArmJoints,
    limits: &[JointLimit; 3],
    config: &SettleConfig,
) -> Result<(), DeviceError> {
    let move_s = match from {
        Some(from) => from.move_time_s(to, limits),
        None => limits
            .iter()
            .map(|limit| (limit.upper_rad - limit.lower_rad) / limit.velocity_radps.max(1e-6))
            .fold(0.0, f64::max),
    };
    robot.wait(Duration::from_secs_f64(move_s + config.open_loop_wait_s))
}

/// Without feedback, the point to pass on the way from `from` to `to` so that every joint
/// arrives from below ([`SettleConfig::approach_overshoot_deg`]): the joints that would
/// reach their target downwards (all of them from an unknown start) at `overshoot_rad`
/// below it (within their limits), the others at their target; `None` when every joint
/// already arrives from below or the overshoot is 0.
pub fn approach_from_below(
    from: Option<ArmJoints>,
    to: ArmJoints,
    limits: &[JointLimit; 3],
    overshoot_rad: f64,
) -> Option<ArmJoints> {
    if overshoot_rad <= 0.0 {
        return None;
    }
    let target = to.to_array();
    let mut via = target;
    let mut needed = false;
    for i in 0..3 {
        let downwards = from.is_none_or(|from| from.to_array()[i] > target[i]);
        let below = (target[i] - overshoot_rad).max(limits[i].lower_rad);
        if downwards && below < target[i] {
            via[i] = below;
            needed = true;
        }
    }
    needed.then(|| ArmJoints::from_array(via))
}

/// The angles eq. (1) uses for a scan: the measured ones before and after it, averaged,
/// or the command.
pub(crate) fn angles_for_scan(
    feedback: ArmFeedback,
    commanded: ArmJoints,
    before: Option<ArmJoints>,
    after: Option<ArmJoints>,
) -> ArmJoints {
    match (feedback, before, after) {
        (ArmFeedback::Measured, Some(before), Some(after)) => ArmJoints::from_array(
            [0, 1, 2].map(|i| 0.5 * (before.to_array()[i] + after.to_array()[i])),
        ),
        _ => commanded,
    }
}

/// Reads the angles if the host has feedback.
pub(crate) fn read_if_measured(
    feedback: ArmFeedback,
    robot: &mut impl ArmServos,
) -> Result<Option<ArmJoints>, DeviceError> {
    match feedback {
        ArmFeedback::Measured => robot.joint_angles().map(Some),
        ArmFeedback::Commanded => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> [JointLimit; 3] {
        ArmJoints::NAMES.map(|name| JointLimit {
            name,
            lower_rad: -1.0,
            upper_rad: 1.0,
            effort_nm: 5.0,
            velocity_radps: 5.0,
        })
    }

    #[test]
    fn only_the_joints_that_would_arrive_downwards_go_below_their_target_first() {
        let overshoot_rad = 0.05;
        let from = ArmJoints::from_array([0.2, -0.3, 0.5]);
        // Shoulder down, elbow up, wrist down to its lower limit's neighbourhood.
        let to = ArmJoints::from_array([0.1, -0.1, -0.98]);
        let via = approach_from_below(Some(from), to, &limits(), overshoot_rad).expect("a via");
        let [s, e, w] = via.to_array();
        assert!((s - 0.05).abs() < 1e-12, "shoulder goes below: {s}");
        assert!(
            (e + 0.1).abs() < 1e-12,
            "elbow arrives upwards already: {e}"
        );
        assert!((w + 1.0).abs() < 1e-12, "the wrist stops at its limit: {w}");
        // Every joint upwards (or staying): no via.
        let up = ArmJoints::from_array([0.3, -0.3, 0.6]);
        assert_eq!(
            approach_from_below(Some(from), up, &limits(), overshoot_rad),
            None
        );
        // From an unknown start every joint comes from below; an overshoot of 0 turns it off.
        let first = approach_from_below(None, to, &limits(), overshoot_rad).expect("a via");
        assert!((first.to_array()[1] + 0.15).abs() < 1e-12, "{first:?}");
        assert_eq!(approach_from_below(None, to, &limits(), 0.0), None);
    }
}
