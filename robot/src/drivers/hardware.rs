//! The real robot behind the device traits: the URG driver, the base MCU and the arm MCU,
//! and the host's clock. Waiting keeps the track command alive for the base's watchdog.

use std::time::{Duration, Instant};

use super::{ArmMcu, BaseMcu, UrgDriver};
use crate::devices::{
    AccelSample, Accelerometer, ArmServos, Clock, DeviceError, LaserScan, RangeFinder, TrackDrive,
    TrackSpeeds, TrackTravel,
};
use crate::kinematics::ArmJoints;
use crate::link::Transport;
use crate::time::Timestamp;

/// Longest sleep between two keep-alive checks.
const WAIT_SLICE: Duration = Duration::from_millis(50);

/// The robot's devices over their links; time is the host's monotonic clock since `start`.
#[derive(Debug)]
pub struct HardwareRobot<U: Transport, B: Transport, A: Transport> {
    /// The range finder.
    pub urg: UrgDriver<U>,
    /// The base MCU.
    pub base: BaseMcu<B>,
    /// The arm MCU.
    pub arm: ArmMcu<A>,
    start: Instant,
}

impl<U: Transport, B: Transport, A: Transport> HardwareRobot<U, B, A> {
    /// The robot of these drivers, its clock started at `start` (the instant the drivers'
    /// clocks count from).
    pub fn new(urg: UrgDriver<U>, base: BaseMcu<B>, arm: ArmMcu<A>, start: Instant) -> Self {
        Self {
            urg,
            base,
            arm,
            start,
        }
    }
}

impl<U: Transport, B: Transport, A: Transport> Clock for HardwareRobot<U, B, A> {
    fn now(&self) -> Timestamp {
        Timestamp::from_duration(self.start.elapsed())
    }

    fn wait(&mut self, span: Duration) -> Result<(), DeviceError> {
        let end = Instant::now() + span;
        while let Some(left) = end.checked_duration_since(Instant::now()) {
            if left.is_zero() {
                break;
            }
            std::thread::sleep(left.min(WAIT_SLICE));
            self.base.keep_alive()?;
        }
        Ok(())
    }
}

impl<U: Transport, B: Transport, A: Transport> TrackDrive for HardwareRobot<U, B, A> {
    fn set_track_speeds(&mut self, speeds: TrackSpeeds) -> Result<(), DeviceError> {
        self.base.set_track_speeds(speeds)
    }

    fn track_travel(&mut self) -> Result<TrackTravel, DeviceError> {
        self.base.track_travel()
    }
}

impl<U: Transport, B: Transport, A: Transport> ArmServos for HardwareRobot<U, B, A> {
    fn set_joint_targets(&mut self, targets: ArmJoints) -> Result<(), DeviceError> {
        self.arm.set_joint_targets(targets)
    }

    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError> {
        self.arm.joint_angles()
    }
}

impl<U: Transport, B: Transport, A: Transport> RangeFinder for HardwareRobot<U, B, A> {
    fn scan(&mut self) -> Result<LaserScan, DeviceError> {
        let scan = self.urg.scan();
        self.base.keep_alive()?;
        scan
    }
}

impl<U: Transport, B: Transport, A: Transport> Accelerometer for HardwareRobot<U, B, A> {
    fn read_acceleration(&mut self) -> Result<AccelSample, DeviceError> {
        self.base.read_acceleration()
    }
}
