//! The moving mapping run: the robot drives while the arm moves the sensor up and down,
//! and a planar scan is taken every so many metres of odometric travel. Every scan is
//! recorded with its odometry pose (0H_r of eq. (1) as far as the robot knows it).

use std::time::Duration;

use nalgebra::{UnitQuaternion, Vector3};

use super::drive_plan::DrivePlan;
use super::error::SensingError;
use super::plan::TiltConfig;
use super::record::{RecordedScan, ScanTarget};
use super::tilt::{estimate_tilt, tilt_from_specific_force};
use crate::devices::{Robot, TrackSpeeds};
use crate::kinematics::{ArmJoints, ArmModel};
use crate::odometry::{OdometryConfig, Pose2, SkidSteerOdometry};

/// A moving run's scans with the odometry pose each was taken at.
#[derive(Debug, Clone, Default)]
pub struct MovingRun {
    /// The scans in order; `map_from_base` is the odometry pose with the tilt estimate.
    pub scans: Vec<RecordedScan>,
    /// The odometry pose of each scan (the mean of the poses read before and after it).
    pub odometry: Vec<Pose2>,
}

/// Drives `robot` by `plan`: tracks at the plan's speed, the arm's setpoint following the
/// height profile every control tick (flat, pitch compensated from the filtered tilt), and
/// a scan whenever the odometry has advanced `scan_every_m` since the last one. Stops the
/// tracks at the end, and on any error.
pub fn run_moving(
    robot: &mut impl Robot,
    arm: &ArmModel,
    base_from_imu: &UnitQuaternion<f64>,
    track_separation_m: f64,
    plan: &DrivePlan,
    mut on_scan: impl FnMut(&RecordedScan, &Pose2),
) -> Result<MovingRun, SensingError> {
    let outcome = drive(
        robot,
        arm,
        base_from_imu,
        track_separation_m,
        plan,
        &mut on_scan,
    );
    let stopped = robot.set_track_speeds(TrackSpeeds::STOP);
    let run = outcome?;
    stopped?;
    Ok(run)
}

fn drive(
    robot: &mut impl Robot,
    arm: &ArmModel,
    base_from_imu: &UnitQuaternion<f64>,
    track_separation_m: f64,
    plan: &DrivePlan,
    on_scan: &mut impl FnMut(&RecordedScan, &Pose2),
) -> Result<MovingRun, SensingError> {
    let mut tilt = estimate_tilt(robot, base_from_imu, &TiltConfig::default())?;
    // The low-pass starts from gravity as the standing estimate sees it, in base_link.
    let mut filtered_force = Vector3::new(
        -tilt.pitch_rad.sin(),
        tilt.roll_rad.sin() * tilt.pitch_rad.cos(),
        tilt.roll_rad.cos() * tilt.pitch_rad.cos(),
    ) * 9.81;
    let mut odometry = SkidSteerOdometry::new(OdometryConfig {
        track_separation_m,
        effective_tread_factor: plan.effective_tread_factor,
    });
    odometry.update(robot.track_travel()?);
    let start = robot.now();
    let tick = Duration::from_secs_f64(plan.control_interval_s);
    let alpha = (plan.control_interval_s / plan.tilt_time_constant_s).min(1.0);
    let mut run = MovingRun::default();
    let mut next_scan_m = 0.0;
    let mut last_joints: Option<ArmJoints> = None;
    robot.set_track_speeds(TrackSpeeds::straight(plan.speed_mps))?;
    loop {
        let t_s = (robot.now() - start).as_secs_f64();
        let height_m = plan.height_above_top_m(t_s);
        match arm.solve_flat_at_height(height_m, plan.sensor_x_m, tilt.pitch_rad) {
            Ok(joints) => {
                robot.set_joint_targets(joints)?;
                last_joints = Some(joints);
            }
            Err(source) if last_joints.is_none() => {
                return Err(SensingError::Unreachable {
                    sweep: 0,
                    target: format!("height {:.0} mm", height_m * 1e3),
                    source,
                });
            }
            Err(_) => {} // keep the last setpoint
        }
        let pose = odometry.update(robot.track_travel()?);
        if odometry.distance_m() >= plan.distance_m {
            break;
        }
        if odometry.distance_m() >= next_scan_m {
            next_scan_m += plan.scan_every_m;
            let before_pose = pose;
            let before_joints = robot.joint_angles()?;
            let scan = robot.scan()?;
            let after_joints = robot.joint_angles()?;
            let after_pose = odometry.update(robot.track_travel()?);
            let scan_pose = Pose2 {
                x_m: 0.5 * (before_pose.x_m + after_pose.x_m),
                y_m: 0.5 * (before_pose.y_m + after_pose.y_m),
                yaw_rad: 0.5 * (before_pose.yaw_rad + after_pose.yaw_rad),
            };
            let joints = ArmJoints::from_array(
                [0, 1, 2].map(|i| 0.5 * (before_joints.to_array()[i] + after_joints.to_array()[i])),
            );
            let base_from_laser = arm.base_from_laser(joints);
            let recorded = RecordedScan {
                index: u32::try_from(run.scans.len()).unwrap_or(u32::MAX),
                sweep: 0,
                target: ScanTarget::Height {
                    above_top_m: base_from_laser.translation.z - arm.body_top_height_m(),
                },
                scan,
                joints,
                tilt,
                base_from_laser,
                map_from_base: scan_pose.map_from_base(&tilt),
            };
            on_scan(&recorded, &scan_pose);
            run.scans.push(recorded);
            run.odometry.push(scan_pose);
            continue;
        }
        robot.wait(tick)?;
        let sample = robot.read_acceleration()?;
        filtered_force += (base_from_imu * sample.specific_force_mps2 - filtered_force) * alpha;
        if let Some(estimate) = tilt_from_specific_force(&filtered_force) {
            tilt = estimate;
        }
    }
    Ok(run)
}
