//! The moving mapping run: the robot drives while the arm moves the sensor up and down,
//! and a planar scan is taken every so many metres of odometric travel. Every scan is
//! recorded with its odometry pose (0H_r of eq. (1) as far as the robot knows it).

use std::time::Duration;

use nalgebra::{UnitQuaternion, Vector3};

use super::drive_plan::DrivePlan;
use super::drive_reach::{DriveReach, OutOfReach};
use super::error::SensingError;
use super::feedback::{ArmFeedback, angles_for_scan, read_if_measured, wait_open_loop};
use super::plan::SettleConfig;
use super::plan::TiltConfig;
use super::record::{RecordedScan, ScanTarget};
use super::scan_motion::ScanMotion;
use super::settle::{ArmSettle, wait_for_arm};
use super::tilt::{estimate_tilt, tilt_from_specific_force};
use crate::devices::{Robot, TrackSpeeds};
use crate::kinematics::{ArmJoints, ArmModel, JointLimit, ServoResponse};
use crate::odometry::{OdometryConfig, Pose2, SkidSteerOdometry};
use crate::time::Timestamp;

/// A moving run's scans with the odometry pose each was taken at.
#[derive(Debug, Clone, Default)]
pub struct MovingRun {
    /// The scans in order; `map_from_base` is the odometry pose with the tilt estimate.
    pub scans: Vec<RecordedScan>,
    /// The odometry pose of each scan, interpolated to the scan's time (its first beam).
    pub odometry: Vec<Pose2>,
    /// The wave's heights the arm could not hold the sensor flat at (held at the nearest
    /// it could), if any.
    pub out_of_reach: Option<OutOfReach>,
}

/// Drives `robot` by `plan`: tracks at the plan's speed, the arm's setpoint following the
/// height profile every control tick (flat, pitch compensated from the filtered tilt), and
/// a scan whenever the odometry has advanced `scan_every_m` since the last one. Stops the
/// tracks at the end, and on any error.
#[allow(clippy::too_many_arguments)]
pub fn run_moving(
    robot: &mut impl Robot,
    arm: &ArmModel,
    base_from_imu: &UnitQuaternion<f64>,
    track_separation_m: f64,
    plan: &DrivePlan,
    feedback: ArmFeedback,
    mut on_scan: impl FnMut(&RecordedScan, &Pose2),
) -> Result<MovingRun, SensingError> {
    let outcome = drive(
        robot,
        arm,
        base_from_imu,
        track_separation_m,
        plan,
        feedback,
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
    feedback: ArmFeedback,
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
    let tick = Duration::from_secs_f64(plan.control_interval_s);
    let alpha = (plan.control_interval_s / plan.tilt_time_constant_s).min(1.0);
    let reach = DriveReach::of(arm, plan, tilt.pitch_rad)?;
    let solve_at = |height_m: f64, pitch_rad: f64| reach.solve(arm, plan, height_m, pitch_rad);
    let mut run = MovingRun {
        out_of_reach: reach.out_of_reach.clone(),
        ..MovingRun::default()
    };
    let mut next_scan_m = 0.0;
    let first_joints = {
        // Before the first scan the robot waits, standing, for the arm to reach the
        // drive's first height: a first scan swept while the arm still swings up from its
        // parking pose is smeared, and every later scan is registered onto it. With
        // feedback the host sees the arm settle; without, it waits by time.
        let height_m = plan.height_above_top_m(0.0);
        let joints =
            solve_at(height_m, tilt.pitch_rad).map_err(|source| SensingError::DriveOutOfReach {
                target: format!("its first height, {:.0} mm", height_m * 1e3),
                source,
            })?;
        robot.set_joint_targets(joints)?;
        let settle = SettleConfig::default();
        match feedback {
            ArmFeedback::Commanded => {
                wait_open_loop(robot, None, joints, &arm.joint_limits(), &settle)?;
            }
            ArmFeedback::Measured => {
                if let ArmSettle::TimedOut(angles) = wait_for_arm(robot, joints, &settle)? {
                    return Err(SensingError::arm_not_settled(
                        0,
                        format!("height {:.0} mm", height_m * 1e3),
                        joints,
                        angles,
                        settle.timeout_s,
                    ));
                }
            }
        }
        joints
    };
    let start = robot.now();
    // Where the host believes its arm is without feedback: at the first height, settled.
    let mut predicted = PredictedArm {
        response: ServoResponse::new(plan.servo_response_s),
        limits: arm.joint_limits(),
        joints: first_joints,
        at: start,
        command: first_joints,
    };
    robot.set_track_speeds(TrackSpeeds::straight(plan.speed_mps))?;
    loop {
        let now = robot.now();
        let t_s = (now - start).as_secs_f64();
        let height_m = plan.height_above_top_m(t_s);
        // A height out of reach (on the drive's branch, for the tilt now) keeps the last
        // setpoint.
        if let Ok(joints) = solve_at(height_m, tilt.pitch_rad) {
            robot.set_joint_targets(joints)?;
            predicted.command_at(now, joints);
        }
        let travel = robot.track_travel()?;
        let pose = odometry.update(travel);
        if odometry.distance_m() >= plan.distance_m {
            break;
        }
        if odometry.distance_m() >= next_scan_m {
            next_scan_m += plan.scan_every_m;
            let before_pose = pose;
            let before_joints = read_if_measured(feedback, robot)?;
            let scan = robot.scan()?;
            let after_joints = read_if_measured(feedback, robot)?;
            let after_travel = robot.track_travel()?;
            let after_pose = odometry.update(after_travel);
            // The pose at the scan's own time (its first beam), not at the mean of the
            // readings around `scan()`, which include the wait for the sweep to start.
            let scan_pose = pose_at(
                (travel.stamp, before_pose),
                (after_travel.stamp, after_pose),
                scan.first_beam_stamp(),
            );
            // Without feedback: where the servos' response to the commands puts the arm at
            // the scan's first beam, and how it moves over the beams. The loop sends no
            // setpoint while it waits on the scan, so the arm closes its lag to the last
            // one (measured on the twin in the corridor with a 20 ms response: 3 mm over
            // the 72 ms, where the wave's rate would have moved it 13.5 mm).
            let first_beam = scan.first_beam_stamp();
            let last_beam = scan.time_of_step(scan.geometry.last_step);
            let predicted_first = predicted.at_time(first_beam);
            let joints = angles_for_scan(feedback, predicted_first, before_joints, after_joints);
            let base_from_laser = arm.base_from_laser(joints);
            let span_s = (after_travel.stamp - travel.stamp).as_secs_f64();
            let beams_s = (last_beam - first_beam).as_secs_f64();
            let laser_velocity_mps = match (before_joints, after_joints) {
                // With feedback: the measured angles before and after the sweep.
                (Some(before), Some(after)) if span_s > 0.0 => {
                    (arm.base_from_laser(after).translation.vector
                        - arm.base_from_laser(before).translation.vector)
                        / span_s
                }
                // With feedback read twice at one instant: no motion to measure.
                (Some(_), Some(_)) => Vector3::zeros(),
                // Without: the predicted motion from the first beam to the last.
                _ if beams_s > 0.0 => {
                    (arm.base_from_laser(predicted.at_time(last_beam))
                        .translation
                        .vector
                        - base_from_laser.translation.vector)
                        / beams_s
                }
                _ => Vector3::zeros(),
            };
            let motion = base_motion(&before_pose, &after_pose, span_s, laser_velocity_mps);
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
                map_from_base: scan_pose.map_from_base(tilt.roll_rad, tilt.pitch_rad),
                range_offset_m: arm.range_offset_m(),
                motion,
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

/// The arm as the host predicts it from its commands: the angles at a time, and the
/// command it has followed since.
struct PredictedArm {
    response: ServoResponse,
    limits: [JointLimit; 3],
    joints: ArmJoints,
    at: Timestamp,
    command: ArmJoints,
}

impl PredictedArm {
    /// The predicted angles at `time` (no earlier than the last command).
    fn at_time(&self, time: Timestamp) -> ArmJoints {
        let elapsed_s = time.saturating_since(self.at).as_secs_f64();
        self.response
            .advance(self.joints, self.command, elapsed_s, &self.limits)
    }

    /// A new command sent at `time`.
    fn command_at(&mut self, time: Timestamp, command: ArmJoints) {
        self.joints = self.at_time(time);
        self.at = time;
        self.command = command;
    }
}

/// The base's motion between two odometry poses `span_s` apart (in base_link, at the
/// later heading), with the laser's velocity on the arm.
fn base_motion(
    before: &Pose2,
    after: &Pose2,
    span_s: f64,
    laser_velocity_mps: Vector3<f64>,
) -> ScanMotion {
    if span_s.is_nan() || span_s <= 0.0 {
        return ScanMotion::default();
    }
    let (dx, dy) = (after.x_m - before.x_m, after.y_m - before.y_m);
    let yaw = 0.5 * (before.yaw_rad + after.yaw_rad);
    let (sin, cos) = yaw.sin_cos();
    ScanMotion {
        base_velocity_mps: [
            (cos * dx + sin * dy) / span_s,
            (-sin * dx + cos * dy) / span_s,
            0.0,
        ],
        base_yaw_rate_radps: (after.yaw_rad - before.yaw_rad) / span_s,
        laser_velocity_mps: laser_velocity_mps.into(),
    }
}

/// The odometry pose at `time`, linearly between two stamped poses (clamped to them); the
/// first pose when they share a stamp.
fn pose_at((t0, p0): (Timestamp, Pose2), (t1, p1): (Timestamp, Pose2), time: Timestamp) -> Pose2 {
    let span_s = (t1 - t0).as_secs_f64();
    if span_s <= 0.0 {
        return p0;
    }
    let r = ((time.as_secs_f64() - t0.as_secs_f64()) / span_s).clamp(0.0, 1.0);
    Pose2 {
        x_m: p0.x_m + r * (p1.x_m - p0.x_m),
        y_m: p0.y_m + r * (p1.y_m - p0.y_m),
        yaw_rad: p0.yaw_rad + r * (p1.yaw_rad - p0.yaw_rad),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::Timestamp;

    #[test]
    fn the_pose_is_interpolated_to_the_scan_time_and_clamped() {
        let t0 = Timestamp::from_nanos(1_000_000_000);
        let t1 = Timestamp::from_nanos(1_200_000_000);
        let p0 = Pose2 {
            x_m: 0.0,
            y_m: 0.0,
            yaw_rad: 0.0,
        };
        let p1 = Pose2 {
            x_m: 0.04,
            y_m: 0.002,
            yaw_rad: 0.01,
        };
        let mid = pose_at((t0, p0), (t1, p1), Timestamp::from_nanos(1_150_000_000));
        assert!((mid.x_m - 0.03).abs() < 1e-12, "{mid:?}");
        assert!((mid.yaw_rad - 0.0075).abs() < 1e-12, "{mid:?}");
        let late = pose_at((t0, p0), (t1, p1), Timestamp::from_nanos(2_000_000_000));
        assert_eq!(late, p1);
        assert_eq!(pose_at((t0, p0), (t0, p1), t1), p0);
    }
}
