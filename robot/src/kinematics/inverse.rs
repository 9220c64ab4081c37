//! Analytic inverse kinematics: the joint angles that put the laser at a planar pose.
//!
//! The laser's pitch fixes the wrist frame's pitch, and with it the wrist axis's position
//! (the target minus the wrist-to-laser offset); shoulder and elbow then form a planar
//! two-link arm reaching that point, solved by the law of cosines with two mirror-image
//! branches, and the wrist takes up the remaining pitch.

use std::f64::consts::{PI, TAU};

use super::planar_chain::rotate_xz;
use super::{ArmJoints, ArmModel, ElbowBranch, IkError, PlanarPose};

/// How far beyond the links' reach a wrist target may lie and still be solved (as the
/// nearest reachable point), m; absorbs rounding at full stretch.
const REACH_TOLERANCE_M: f64 = 1e-9;
/// How far beyond a joint limit a solution may lie and still be accepted (clamped onto the
/// limit), rad; absorbs rounding at a limit.
const LIMIT_TOLERANCE_RAD: f64 = 1e-9;

impl ArmModel {
    /// The joint angles that put the laser at `target` (position and pitch in base_link),
    /// preferring [`ElbowBranch::default`] ([`ElbowBranch::Up`]) and falling back on the
    /// other branch when the preferred one breaks a joint limit.
    pub fn solve(&self, target: PlanarPose) -> Result<ArmJoints, IkError> {
        self.solve_with(target, ElbowBranch::default())
    }

    /// As [`ArmModel::solve`], trying the `preferred` branch first.
    ///
    /// Angles are normalised to (-pi, pi]. Errors: [`IkError::OutOfReach`] when the wrist
    /// axis would lie outside the annulus the two links sweep, [`IkError::JointLimit`]
    /// (for the branch that breaks its limits least) when both branches break a limit,
    /// [`IkError::NonFiniteTarget`] for NaN or infinite input.
    pub fn solve_with(
        &self,
        target: PlanarPose,
        preferred: ElbowBranch,
    ) -> Result<ArmJoints, IkError> {
        let cos_relative = self.checked_cos_relative(target)?;
        let mut least_violating: Option<(f64, [f64; 3])> = None;
        for branch in [preferred, preferred.other()] {
            match self.within_limits(target, cos_relative, branch) {
                Ok(joints) => return Ok(joints),
                Err((total_rad, angles_rad)) => {
                    if least_violating.is_none_or(|(best_rad, _)| total_rad < best_rad) {
                        least_violating = Some((total_rad, angles_rad));
                    }
                }
            }
        }
        let angles_rad = least_violating.map_or([0.0; 3], |(_, angles_rad)| angles_rad);
        Err(self.limit_error(target, angles_rad))
    }

    /// The joint angles that put the laser at `target` on `branch` alone, never the other:
    /// for a motion that must not swing the arm over to the mirror image halfway (a
    /// continuous setpoint stream). Errors as [`ArmModel::solve_with`], the limit error
    /// for this branch's solution.
    pub fn solve_on(&self, target: PlanarPose, branch: ElbowBranch) -> Result<ArmJoints, IkError> {
        let cos_relative = self.checked_cos_relative(target)?;
        self.within_limits(target, cos_relative, branch)
            .map_err(|(_, angles_rad)| self.limit_error(target, angles_rad))
    }

    /// [`Self::cos_relative_elbow`] for a finite target.
    fn checked_cos_relative(&self, target: PlanarPose) -> Result<f64, IkError> {
        if !target.is_finite() {
            return Err(IkError::NonFiniteTarget {
                x_m: target.x_m,
                z_m: target.z_m,
                pitch_deg: target.pitch_rad.to_degrees(),
            });
        }
        self.cos_relative_elbow(target)
    }

    /// One branch's solution clamped onto the limits it meets within rounding, or its total
    /// violation and raw angles, rad.
    fn within_limits(
        &self,
        target: PlanarPose,
        cos_relative: f64,
        branch: ElbowBranch,
    ) -> Result<ArmJoints, (f64, [f64; 3])> {
        let limits = self.joint_limits();
        let angles_rad = self.branch_solution(target, cos_relative, branch);
        let violations_rad: [f64; 3] =
            std::array::from_fn(|index| limits[index].violation_rad(angles_rad[index]));
        if violations_rad
            .iter()
            .all(|&violation_rad| violation_rad <= LIMIT_TOLERANCE_RAD)
        {
            return Ok(ArmJoints::from_array(std::array::from_fn(|index| {
                angles_rad[index].clamp(limits[index].lower_rad, limits[index].upper_rad)
            })));
        }
        Err((violations_rad.iter().sum(), angles_rad))
    }

    /// Cosine of the forearm's angle relative to the upper arm that puts the wrist axis
    /// where `target` needs it, or why no such angle exists.
    fn cos_relative_elbow(&self, target: PlanarPose) -> Result<f64, IkError> {
        let (upper_arm_m, forearm_m) = self.link_lengths_m();
        let (wrist_x_m, wrist_z_m) = self.wrist_from_shoulder_m(target);
        let wrist_distance_m = wrist_x_m.hypot(wrist_z_m);
        let min_reach_m = (upper_arm_m - forearm_m).abs();
        let max_reach_m = upper_arm_m + forearm_m;
        if !(min_reach_m - REACH_TOLERANCE_M..=max_reach_m + REACH_TOLERANCE_M)
            .contains(&wrist_distance_m)
        {
            return Err(IkError::OutOfReach {
                x_m: target.x_m,
                z_m: target.z_m,
                pitch_deg: target.pitch_rad.to_degrees(),
                wrist_distance_m,
                min_reach_m,
                max_reach_m,
            });
        }
        let cos_relative = (wrist_distance_m.powi(2) - upper_arm_m.powi(2) - forearm_m.powi(2))
            / (2.0 * upper_arm_m * forearm_m);
        Ok(cos_relative.clamp(-1.0, 1.0))
    }

    /// The joint angles of one branch in chain order, rad, given the relative elbow
    /// angle's cosine.
    fn branch_solution(
        &self,
        target: PlanarPose,
        cos_relative: f64,
        branch: ElbowBranch,
    ) -> [f64; 3] {
        let chain = &self.planar;
        let [shoulder, elbow, wrist] = chain.joint_in_parent;
        let [shoulder_sign, elbow_sign, wrist_sign] = chain.axis_sign;
        let (upper_arm_m, forearm_m) = self.link_lengths_m();
        // Directions of the links in their own (rotated) frames, from +z towards +x.
        let upper_arm_dir_rad = elbow.x_m.atan2(elbow.z_m);
        let forearm_dir_rad = wrist.x_m.atan2(wrist.z_m);

        let relative_rad = match branch {
            ElbowBranch::Up => cos_relative.acos(),
            ElbowBranch::Down => -cos_relative.acos(),
        };
        let (wrist_x_m, wrist_z_m) = self.wrist_from_shoulder_m(target);
        // atan2(0, 0) is 0: a wrist on the shoulder axis leaves the shoulder free; 0 is as
        // good as any angle and keeps the result finite.
        let wrist_dir_rad = wrist_x_m.atan2(wrist_z_m);
        let bend_rad =
            (forearm_m * relative_rad.sin()).atan2(upper_arm_m + forearm_m * relative_rad.cos());
        let upper_arm_pitch_rad = wrist_dir_rad - upper_arm_dir_rad - bend_rad;
        let elbow_turn_rad = relative_rad - forearm_dir_rad + upper_arm_dir_rad;
        let forearm_pitch_rad = upper_arm_pitch_rad + elbow_turn_rad;
        let wrist_frame_pitch_rad = target.pitch_rad - chain.laser_in_wrist.pitch_rad;

        [
            shoulder_sign * (upper_arm_pitch_rad - shoulder.pitch_rad),
            elbow_sign * (elbow_turn_rad - elbow.pitch_rad),
            wrist_sign * (wrist_frame_pitch_rad - forearm_pitch_rad - wrist.pitch_rad),
        ]
        .map(normalize_angle_rad)
    }

    /// The wrist axis's position relative to the shoulder axis in base_link's x-z, m, for
    /// the laser at `target`.
    fn wrist_from_shoulder_m(&self, target: PlanarPose) -> (f64, f64) {
        let chain = &self.planar;
        let laser = chain.laser_in_wrist;
        let wrist_frame_pitch_rad = target.pitch_rad - laser.pitch_rad;
        let (offset_x_m, offset_z_m) = rotate_xz(wrist_frame_pitch_rad, laser.x_m, laser.z_m);
        let shoulder = chain.joint_in_parent[0];
        (
            target.x_m - offset_x_m - shoulder.x_m,
            target.z_m - offset_z_m - shoulder.z_m,
        )
    }

    /// Shoulder-to-elbow and elbow-to-wrist axis distances in x-z, m.
    fn link_lengths_m(&self) -> (f64, f64) {
        let [_, elbow, wrist] = self.planar.joint_in_parent;
        (elbow.x_m.hypot(elbow.z_m), wrist.x_m.hypot(wrist.z_m))
    }

    /// The error for the solution `angles_rad`, naming its joint farthest beyond its limits.
    fn limit_error(&self, target: PlanarPose, angles_rad: [f64; 3]) -> IkError {
        let limits = self.joint_limits();
        let worst = (1..3).fold(0, |worst, index| {
            if limits[index].violation_rad(angles_rad[index])
                > limits[worst].violation_rad(angles_rad[worst])
            {
                index
            } else {
                worst
            }
        });
        let limit = limits[worst];
        IkError::JointLimit {
            x_m: target.x_m,
            z_m: target.z_m,
            pitch_deg: target.pitch_rad.to_degrees(),
            joint: limit.name.to_owned(),
            angle_deg: angles_rad[worst].to_degrees(),
            lower_deg: limit.lower_rad.to_degrees(),
            upper_deg: limit.upper_rad.to_degrees(),
        }
    }
}

/// `angle_rad` wrapped into (-pi, pi].
pub(super) fn normalize_angle_rad(angle_rad: f64) -> f64 {
    let wrapped_rad = angle_rad.rem_euclid(TAU);
    if wrapped_rad > PI {
        wrapped_rad - TAU
    } else {
        wrapped_rad
    }
}
