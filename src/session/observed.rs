//! A robot seen by an observer: a pass-through of the device traits that reports every
//! command and reading, and, on a robot that knows its true pose, that pose at the
//! observer's period of robot time and at every scan; on a robot that can sample its
//! accelerometer aside (the twin), such samples at the observer's IMU period.

use std::cell::RefCell;
use std::time::Duration;

use crawler_robot::devices::{
    AccelSample, Accelerometer, ArmServos, Clock, DeviceError, LaserScan, RangeFinder, TrackDrive,
    TrackSpeeds, TrackTravel,
};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::time::Timestamp;

use super::observer::shorter;
use super::{RobotEvent, RunObserver, SessionRobot};

/// `robot` reporting to `observer`.
pub(super) struct Observed<'a, R: SessionRobot, O: RunObserver + ?Sized> {
    robot: &'a mut R,
    observer: &'a RefCell<&'a mut O>,
    /// The period of true poses, when the observer wants them and the robot knows them.
    pose_period: Option<Duration>,
    last_pose_at: Option<Timestamp>,
    /// The period of accelerometer samples of the observer's own, when it wants them.
    imu_period: Option<Duration>,
    last_imu_at: Option<Timestamp>,
    scans: u32,
}

impl<'a, R: SessionRobot, O: RunObserver + ?Sized> Observed<'a, R, O> {
    /// `robot` reporting to `observer`; reports the true pose at once if there is one.
    pub(super) fn new(robot: &'a mut R, observer: &'a RefCell<&'a mut O>) -> Self {
        let pose_period = observer
            .borrow()
            .pose_period()
            .filter(|_| robot.true_world_from_base().is_some());
        let imu_period = observer.borrow().imu_period();
        let mut observed = Self {
            robot,
            observer,
            pose_period,
            last_pose_at: None,
            imu_period,
            last_imu_at: None,
            scans: 0,
        };
        observed.report_pose(None);
        observed.report_imu();
        observed
    }

    /// The robot underneath.
    pub(super) fn inner(&self) -> &R {
        self.robot
    }

    /// The robot underneath, to change.
    pub(super) fn inner_mut(&mut self) -> &mut R {
        self.robot
    }

    fn report(&self, at: Timestamp, event: &RobotEvent<'_>) {
        self.observer.borrow_mut().event(at, event);
    }

    /// Reports the true pose now (after scan `scan`, if given), when it is wanted.
    fn report_pose(&mut self, scan: Option<u32>) {
        if self.pose_period.is_none() {
            return;
        }
        let Some(world_from_base) = self.robot.true_world_from_base() else {
            return;
        };
        let links = self.robot.true_link_poses();
        let now = self.robot.now();
        self.report(
            now,
            &RobotEvent::TruePose {
                world_from_links: &links,
                world_from_base,
                scan,
            },
        );
        self.last_pose_at = Some(now);
    }

    /// Reports an accelerometer sample of the observer's own now, when one is wanted and
    /// the robot can take one aside; stops asking once the robot cannot (a device). A
    /// failed sample is skipped: the controller's next request meets the same failure.
    fn report_imu(&mut self) {
        if self.imu_period.is_none() {
            return;
        }
        match self.robot.monitor_acceleration() {
            Some(Ok(sample)) => {
                self.report(sample.stamp, &RobotEvent::Acceleration(sample));
                self.last_imu_at = Some(self.robot.now());
            }
            Some(Err(_)) => {}
            None => self.imu_period = None,
        }
    }

    /// Reports an accelerometer sample once the IMU period has passed since the last.
    fn report_imu_if_due(&mut self) {
        if let Some(imu_period) = self.imu_period
            && self.due(self.last_imu_at, imu_period)
        {
            self.report_imu();
        }
    }

    /// Whether `period` has passed since `last` (always, before the first).
    fn due(&self, last: Option<Timestamp>, period: Duration) -> bool {
        last.is_none_or(|last| {
            self.robot.now().as_secs_f64() - last.as_secs_f64() >= period.as_secs_f64()
        })
    }
}

impl<R: SessionRobot, O: RunObserver + ?Sized> TrackDrive for Observed<'_, R, O> {
    fn set_track_speeds(&mut self, speeds: TrackSpeeds) -> Result<(), DeviceError> {
        self.robot.set_track_speeds(speeds)?;
        self.report(self.robot.now(), &RobotEvent::TracksCommanded(speeds));
        Ok(())
    }

    fn track_travel(&mut self) -> Result<TrackTravel, DeviceError> {
        let travel = self.robot.track_travel()?;
        self.report(travel.stamp, &RobotEvent::TrackTravel(travel));
        Ok(travel)
    }
}

impl<R: SessionRobot, O: RunObserver + ?Sized> ArmServos for Observed<'_, R, O> {
    fn set_joint_targets(&mut self, targets: ArmJoints) -> Result<(), DeviceError> {
        self.robot.set_joint_targets(targets)?;
        self.report(self.robot.now(), &RobotEvent::JointTargets(targets));
        Ok(())
    }

    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError> {
        let angles = self.robot.joint_angles()?;
        self.report(self.robot.now(), &RobotEvent::JointAngles(angles));
        Ok(angles)
    }
}

impl<R: SessionRobot, O: RunObserver + ?Sized> Clock for Observed<'_, R, O> {
    fn now(&self) -> Timestamp {
        self.robot.now()
    }

    /// Waits in pieces of at most the pose and IMU periods when true poses or samples are
    /// wanted, reporting them between the pieces (the twin's clock accumulates short waits
    /// exactly, so the physics is the same either way).
    fn wait(&mut self, span: Duration) -> Result<(), DeviceError> {
        let Some(period) = shorter(self.pose_period, self.imu_period) else {
            return self.robot.wait(span);
        };
        let mut left = span;
        while !left.is_zero() {
            let piece = left.min(period);
            self.robot.wait(piece)?;
            left -= piece;
            if let Some(pose_period) = self.pose_period
                && self.due(self.last_pose_at, pose_period)
            {
                self.report_pose(None);
            }
            self.report_imu_if_due();
        }
        Ok(())
    }
}

impl<R: SessionRobot, O: RunObserver + ?Sized> RangeFinder for Observed<'_, R, O> {
    fn scan(&mut self) -> Result<LaserScan, DeviceError> {
        let scan = self.robot.scan()?;
        // The controller numbers its scans in order from 0, as they are taken.
        self.report_pose(Some(self.scans));
        self.scans += 1;
        // A sweep waits on no clock of ours: a sample after it keeps the IMU's period.
        self.report_imu_if_due();
        Ok(scan)
    }
}

impl<R: SessionRobot, O: RunObserver + ?Sized> Accelerometer for Observed<'_, R, O> {
    fn read_acceleration(&mut self) -> Result<AccelSample, DeviceError> {
        let sample = self.robot.read_acceleration()?;
        self.report(sample.stamp, &RobotEvent::Acceleration(sample));
        Ok(sample)
    }
}
