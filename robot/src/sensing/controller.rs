//! The sensing controller: carries out a plan through the device traits only, so the same
//! code runs on the twin and on the real robot.

use nalgebra::UnitQuaternion;

use super::error::SensingError;
use super::feedback::{
    ArmFeedback, angles_for_scan, approach_from_below, read_if_measured, wait_open_loop,
};
use super::plan::{SensingPlan, SettleConfig, Sweep};
use super::record::{RecordedScan, ScanTarget, SensingRun};
use super::settle::{ArmSettle, wait_for_arm};
use super::tilt::{TiltEstimate, estimate_tilt};
use crate::devices::Robot;
use crate::kinematics::{ArmJoints, ArmModel, PlanarPose};

/// Runs sensing plans on a robot whose arm is `arm`.
#[derive(Debug, Clone)]
pub struct SensingController<'a> {
    arm: &'a ArmModel,
    base_from_imu: UnitQuaternion<f64>,
    feedback: ArmFeedback,
}

impl<'a> SensingController<'a> {
    /// A controller for `arm`, with the accelerometer mounted at `base_from_imu`, reading
    /// the servos' angles.
    pub fn new(arm: &'a ArmModel, base_from_imu: UnitQuaternion<f64>) -> Self {
        Self {
            arm,
            base_from_imu,
            feedback: ArmFeedback::Measured,
        }
    }

    /// The same controller with `feedback`: [`ArmFeedback::Commanded`] for servos that
    /// report no angle (it waits by time and records the commands).
    pub fn with_feedback(mut self, feedback: ArmFeedback) -> Self {
        self.feedback = feedback;
        self
    }

    /// Where the joint angles of eq. (1) come from.
    pub fn feedback(&self) -> ArmFeedback {
        self.feedback
    }

    /// The arm it moves.
    pub fn arm(&self) -> &'a ArmModel {
        self.arm
    }

    /// The accelerometer's mount in base_link.
    pub fn base_from_imu(&self) -> &UnitQuaternion<f64> {
        &self.base_from_imu
    }

    /// The joint targets of a sweep for a body tilt, in order; the first unreachable
    /// target is an error naming the sweep and the target.
    pub fn sweep_targets(
        &self,
        sweep_index: usize,
        sweep: &Sweep,
        tilt: &TiltEstimate,
    ) -> Result<Vec<(ScanTarget, ArmJoints)>, SensingError> {
        self.each_sweep_target(sweep_index, sweep, tilt)
            .into_iter()
            .map(|(target, joints)| joints.map(|joints| (target, joints)))
            .collect()
    }

    /// Every target of a sweep for a body tilt, in order, each with its joints or why it
    /// cannot be reached: for a caller that skips the unreachable ones (`twin compare`
    /// backing the robot away).
    pub fn each_sweep_target(
        &self,
        sweep_index: usize,
        sweep: &Sweep,
        tilt: &TiltEstimate,
    ) -> Vec<(ScanTarget, Result<ArmJoints, SensingError>)> {
        let unreachable = |target: ScanTarget| {
            move |source| SensingError::Unreachable {
                sweep: sweep_index,
                target: target.to_string(),
                source,
            }
        };
        match sweep {
            Sweep::Vertical {
                x_m,
                heights_above_top_mm,
            } => heights_above_top_mm
                .iter()
                .map(|height_mm| {
                    let target = ScanTarget::Height {
                        above_top_m: height_mm * 1e-3,
                    };
                    let joints = self
                        .arm
                        .solve_flat_along_vertical(
                            height_mm * 1e-3,
                            *x_m,
                            tilt.roll_rad,
                            tilt.pitch_rad,
                        )
                        .map_err(unreachable(target));
                    (target, joints)
                })
                .collect(),
            Sweep::Tilt {
                x_m,
                z_m,
                pitch_deg,
            } => pitch_deg
                .angles_rad()
                .unwrap_or_default()
                .into_iter()
                .map(|pitch_rad| {
                    let target = ScanTarget::Pitch { pitch_rad };
                    let joints = self
                        .arm
                        .solve(PlanarPose::new(*x_m, *z_m, pitch_rad))
                        .map_err(unreachable(target));
                    (target, joints)
                })
                .collect(),
        }
    }

    /// Carries out `plan`: for each sweep, estimates the tilt with the robot at rest,
    /// checks every target is reachable, then for each target moves the arm, waits for it
    /// to settle (by reading it, or by time without feedback), scans, and records the scan
    /// with the joint angles (measured, or commanded) and tilt.
    /// `on_scan` sees each scan as it is recorded (to log or stream it).
    pub fn run(
        &self,
        robot: &mut impl Robot,
        plan: &SensingPlan,
        mut on_scan: impl FnMut(&RecordedScan),
    ) -> Result<SensingRun, SensingError> {
        let mut run = SensingRun::default();
        let mut last_command: Option<ArmJoints> = None;
        for (sweep_index, sweep) in plan.sweeps.iter().enumerate() {
            let tilt = estimate_tilt(robot, &self.base_from_imu, &plan.tilt)?;
            let targets = self.sweep_targets(sweep_index, sweep, &tilt)?;
            for (target, joints) in targets {
                let at = ScanAt {
                    sweep: sweep_index,
                    index: u32::try_from(run.scans.len()).unwrap_or(u32::MAX),
                    target,
                    joints,
                };
                let recorded = self.scan_at(robot, at, &tilt, &plan.settle, &mut last_command)?;
                on_scan(&recorded);
                run.scans.push(recorded);
            }
        }
        Ok(run)
    }

    /// One scan of a plan: moves the arm to `at.joints` (without feedback, from below, see
    /// [`approach_from_below`]), waits for it to settle (by reading it, or by time), scans,
    /// and records the scan with the joint angles (measured, or commanded) and `tilt`.
    /// `last_command` is the arm's last target, updated.
    pub fn scan_at(
        &self,
        robot: &mut impl Robot,
        at: ScanAt,
        tilt: &TiltEstimate,
        settle: &SettleConfig,
        last_command: &mut Option<ArmJoints>,
    ) -> Result<RecordedScan, SensingError> {
        let ScanAt {
            sweep,
            index,
            target,
            joints,
        } = at;
        let limits = self.arm.joint_limits();
        if self.feedback == ArmFeedback::Commanded
            && let Some(via) = approach_from_below(
                *last_command,
                joints,
                &limits,
                settle.approach_overshoot_deg.to_radians(),
            )
        {
            robot.set_joint_targets(via)?;
            wait_open_loop(robot, *last_command, via, &limits, settle)?;
            *last_command = Some(via);
        }
        robot.set_joint_targets(joints)?;
        let before = match self.feedback {
            ArmFeedback::Measured => match wait_for_arm(robot, joints, settle)? {
                ArmSettle::Settled(angles) => Some(angles),
                ArmSettle::TimedOut(angles) => {
                    return Err(SensingError::arm_not_settled(
                        sweep,
                        target.to_string(),
                        joints,
                        angles,
                        settle.timeout_s,
                    ));
                }
            },
            ArmFeedback::Commanded => {
                wait_open_loop(robot, *last_command, joints, &limits, settle)?;
                None
            }
        };
        *last_command = Some(joints);
        let scan = robot.scan()?;
        let after = read_if_measured(self.feedback, robot)?;
        let measured = angles_for_scan(self.feedback, joints, before, after);
        Ok(RecordedScan {
            index,
            sweep,
            target,
            scan,
            joints: measured,
            tilt: *tilt,
            base_from_laser: self.arm.base_from_laser(measured),
            map_from_base: tilt.map_from_base(),
            range_offset_m: self.arm.range_offset_m(),
            motion: super::ScanMotion::default(),
        })
    }
}

/// Which scan of a plan [`SensingController::scan_at`] takes, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanAt {
    /// The sweep it belongs to.
    pub sweep: usize,
    /// Its place in the run, from 0.
    pub index: u32,
    /// The target, as recorded.
    pub target: ScanTarget,
    /// The joints that reach it.
    pub joints: ArmJoints,
}
