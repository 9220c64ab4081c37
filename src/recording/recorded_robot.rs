//! The robot seen through the recording: a pass-through of the device traits that logs what
//! the controller commands and reads (track speeds, joint angles, the accelerometer's tilt)
//! and, from the twin's ground truth, every link's pose at a steady rate of simulated time.

use std::time::Duration;

use crawler_robot::devices::{
    AccelSample, Accelerometer, ArmServos, Clock, DeviceError, LaserScan, RangeFinder, TrackDrive,
    TrackSpeeds, TrackTravel,
};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::time::Timestamp;
use crawler_sim::SimBackend;
use nalgebra::{Isometry3, UnitQuaternion};

use super::Recording;

/// Simulated time between two logged robot poses: 25 Hz, smooth in the viewer and small.
const POSE_PERIOD: Duration = Duration::from_millis(40);

/// A [`SimBackend`] whose use is logged to a [`Recording`].
#[derive(Debug)]
pub struct RecordedRobot<'a> {
    robot: &'a mut SimBackend,
    recording: &'a Recording,
    base_from_imu: UnitQuaternion<f64>,
    links: Vec<String>,
    last_pose_at: Option<Timestamp>,
    last_travel: Option<TrackTravel>,
    ground_truth: Vec<(Timestamp, Isometry3<f64>)>,
    scans: u32,
}

impl<'a> RecordedRobot<'a> {
    /// `robot` logging to `recording`; `base_from_imu` turns accelerometer samples into the
    /// body's tilt. Logs the robot's pose at once.
    pub fn new(
        robot: &'a mut SimBackend,
        recording: &'a Recording,
        base_from_imu: UnitQuaternion<f64>,
    ) -> Self {
        let links = robot
            .world()
            .link_placements()
            .iter()
            .map(|link| link.name.clone())
            .collect();
        let mut recorded = Self {
            robot,
            recording,
            base_from_imu,
            links,
            last_pose_at: None,
            last_travel: None,
            ground_truth: Vec::new(),
            scans: 0,
        };
        recorded.log_pose(None);
        recorded
    }

    /// The twin underneath, for ground truth.
    pub fn inner(&self) -> &SimBackend {
        self.robot
    }

    /// base_link's true pose at every logged time, in order.
    pub fn ground_truth(&self) -> &[(Timestamp, Isometry3<f64>)] {
        &self.ground_truth
    }

    /// Logs the links' true poses and the true tilt now (and, after a scan, at its index,
    /// so the robot shows on the scan timeline too), and keeps base_link's pose.
    fn log_pose(&mut self, scan: Option<u32>) {
        if !self.recording.is_enabled() {
            return;
        }
        let now = self.robot.now();
        let world = self.robot.world();
        match scan {
            Some(index) => self.recording.at_scan(now, index),
            None => self.recording.at_time(now),
        }
        self.recording.log_link_poses(
            self.links
                .iter()
                .filter_map(|link| Some((link.as_str(), world.world_from_link(link)?))),
        );
        let world_from_base = world.world_from_base();
        let (roll, pitch, _) = world_from_base.rotation.euler_angles();
        self.recording
            .scalar("plots/tilt/true_roll_deg", roll.to_degrees());
        self.recording
            .scalar("plots/tilt/true_pitch_deg", pitch.to_degrees());
        self.ground_truth.push((now, world_from_base));
        self.last_pose_at = Some(now);
    }

    /// Logs the pose if a period has passed since the last.
    fn log_pose_if_due(&mut self) {
        let due = self.last_pose_at.is_none_or(|last| {
            self.robot.now().as_secs_f64() - last.as_secs_f64() >= POSE_PERIOD.as_secs_f64()
        });
        if due {
            self.log_pose(None);
        }
    }
}

impl TrackDrive for RecordedRobot<'_> {
    fn set_track_speeds(&mut self, speeds: TrackSpeeds) -> Result<(), DeviceError> {
        self.robot.set_track_speeds(speeds)?;
        self.recording.at_time(self.robot.now());
        self.recording
            .scalar("plots/tracks/commanded_left_mps", speeds.left_mps);
        self.recording
            .scalar("plots/tracks/commanded_right_mps", speeds.right_mps);
        Ok(())
    }

    fn track_travel(&mut self) -> Result<TrackTravel, DeviceError> {
        let travel = self.robot.track_travel()?;
        if let Some(last) = self.last_travel {
            let dt_s = travel.stamp.as_secs_f64() - last.stamp.as_secs_f64();
            if dt_s > 0.0 {
                self.recording.at_time(travel.stamp);
                self.recording.scalar(
                    "plots/tracks/measured_left_mps",
                    (travel.left_m - last.left_m) / dt_s,
                );
                self.recording.scalar(
                    "plots/tracks/measured_right_mps",
                    (travel.right_m - last.right_m) / dt_s,
                );
            }
        }
        self.last_travel = Some(travel);
        Ok(travel)
    }
}

impl ArmServos for RecordedRobot<'_> {
    fn set_joint_targets(&mut self, targets: ArmJoints) -> Result<(), DeviceError> {
        self.robot.set_joint_targets(targets)?;
        self.recording.at_time(self.robot.now());
        for (name, value) in ArmJoints::NAMES.iter().zip(targets.to_array()) {
            self.recording.scalar(
                format!("plots/joints/{name}/target_deg"),
                value.to_degrees(),
            );
        }
        Ok(())
    }

    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError> {
        let angles = self.robot.joint_angles()?;
        self.recording.at_time(self.robot.now());
        for (name, value) in ArmJoints::NAMES.iter().zip(angles.to_array()) {
            self.recording.scalar(
                format!("plots/joints/{name}/measured_deg"),
                value.to_degrees(),
            );
        }
        Ok(angles)
    }
}

impl Clock for RecordedRobot<'_> {
    fn now(&self) -> Timestamp {
        self.robot.now()
    }

    /// Waits in steps of at most the pose period, logging the poses between them (the
    /// twin's clock accumulates short waits exactly, so the physics is the same).
    fn wait(&mut self, span: Duration) -> Result<(), DeviceError> {
        if !self.recording.is_enabled() {
            return self.robot.wait(span);
        }
        let mut left = span;
        while !left.is_zero() {
            let piece = left.min(POSE_PERIOD);
            self.robot.wait(piece)?;
            left -= piece;
            self.log_pose_if_due();
        }
        Ok(())
    }
}

impl RangeFinder for RecordedRobot<'_> {
    fn scan(&mut self) -> Result<LaserScan, DeviceError> {
        let scan = self.robot.scan()?;
        // The controller numbers its scans in order from 0, as they are taken.
        self.log_pose(Some(self.scans));
        self.scans += 1;
        Ok(scan)
    }
}

impl Accelerometer for RecordedRobot<'_> {
    fn read_acceleration(&mut self) -> Result<AccelSample, DeviceError> {
        let sample = self.robot.read_acceleration()?;
        let force = self.base_from_imu * sample.specific_force_mps2;
        self.recording.at_time(sample.stamp);
        self.recording.scalar(
            "plots/tilt/accelerometer_roll_deg",
            force.y.atan2(force.z).to_degrees(),
        );
        self.recording.scalar(
            "plots/tilt/accelerometer_pitch_deg",
            (-force.x).atan2(force.y.hypot(force.z)).to_degrees(),
        );
        Ok(sample)
    }
}
