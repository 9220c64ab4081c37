//! What a session tells the outputs as a run goes: every command and reading of the robot,
//! every scan as it is recorded, and (on the twin) the robot's true pose. Outputs (the scan
//! log, the rerun recording) implement [`RunObserver`]; the session knows none of them.

use std::path::PathBuf;
use std::time::Duration;

use crawler_robot::devices::{AccelSample, TrackSpeeds, TrackTravel};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::planner::{CoverageMap, TakenView};
use crawler_robot::sensing::RecordedScan;
use crawler_robot::time::Timestamp;
use crawler_sim::scenario::Scenario;
use nalgebra::Isometry3;

/// How a run starts, for observers that place what they see in the world.
#[derive(Debug, Clone, Copy)]
pub struct RunStart<'a> {
    /// The scenario run.
    pub scenario: &'a Scenario,
    /// Where the robot's map frame lies in the world: the truth on the twin, the
    /// scenario's nominal start on a device.
    pub world_from_map: Isometry3<f64>,
    /// Whether the robot reports its true pose as it goes ([`RobotEvent::TruePose`]).
    pub has_truth: bool,
}

/// One thing the robot was told or told back.
#[derive(Debug, Clone, Copy)]
pub enum RobotEvent<'a> {
    /// Track speeds commanded.
    TracksCommanded(TrackSpeeds),
    /// Track travel read from the encoders.
    TrackTravel(TrackTravel),
    /// Arm joint targets commanded.
    JointTargets(ArmJoints),
    /// Arm joint angles read.
    JointAngles(ArmJoints),
    /// An accelerometer sample read.
    Acceleration(AccelSample),
    /// The robot's true pose (the twin only): every link in the world, and base_link;
    /// `scan` is the index of the scan just taken, when this pose is a scan's.
    TruePose {
        /// `world_from_<link>` of every link.
        world_from_links: &'a [(String, Isometry3<f64>)],
        /// base_link in the world.
        world_from_base: Isometry3<f64>,
        /// The scan just taken, if any.
        scan: Option<u32>,
    },
}

/// Sees a run as it goes. Every method has a default that ignores what it is told.
pub trait RunObserver {
    /// The run is about to start.
    fn started(&mut self, _start: &RunStart<'_>) {}

    /// The robot was commanded or read at `at`.
    fn event(&mut self, _at: Timestamp, _event: &RobotEvent<'_>) {}

    /// A scan was recorded, with the poses eq. (1) needs.
    fn scan(&mut self, _scan: &RecordedScan) {}

    /// A planned run's view was taken (its scan reported just before), with the
    /// planner's coverage map after it.
    fn view(&mut self, _view: &TakenView, _map: &CoverageMap) {}

    /// How often (robot time) this observer wants the robot's true pose; `None` for never.
    fn pose_period(&self) -> Option<Duration> {
        None
    }

    /// How often (robot time) this observer wants an accelerometer sample of its own
    /// between the controller's reads, where the robot can take one without changing
    /// them ([`RobotEvent::Acceleration`]); `None` for never.
    fn imu_period(&self) -> Option<Duration> {
        None
    }

    /// Where this observer keeps the scans, if it writes them somewhere.
    fn scans_kept_in(&self) -> Option<PathBuf> {
        None
    }
}

/// Observes nothing.
impl RunObserver for () {}

/// The shorter of two wanted periods; either alone if the other is not wanted.
pub(super) fn shorter(a: Option<Duration>, b: Option<Duration>) -> Option<Duration> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// Both observers see everything, the first first.
impl<A: RunObserver, B: RunObserver> RunObserver for (A, B) {
    fn started(&mut self, start: &RunStart<'_>) {
        self.0.started(start);
        self.1.started(start);
    }

    fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
        self.0.event(at, event);
        self.1.event(at, event);
    }

    fn scan(&mut self, scan: &RecordedScan) {
        self.0.scan(scan);
        self.1.scan(scan);
    }

    fn view(&mut self, view: &TakenView, map: &CoverageMap) {
        self.0.view(view, map);
        self.1.view(view, map);
    }

    fn pose_period(&self) -> Option<Duration> {
        shorter(self.0.pose_period(), self.1.pose_period())
    }

    fn imu_period(&self) -> Option<Duration> {
        shorter(self.0.imu_period(), self.1.imu_period())
    }

    fn scans_kept_in(&self) -> Option<PathBuf> {
        self.0.scans_kept_in().or_else(|| self.1.scans_kept_in())
    }
}

impl<T: RunObserver + ?Sized> RunObserver for &mut T {
    fn started(&mut self, start: &RunStart<'_>) {
        (**self).started(start);
    }

    fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
        (**self).event(at, event);
    }

    fn scan(&mut self, scan: &RecordedScan) {
        (**self).scan(scan);
    }

    fn view(&mut self, view: &TakenView, map: &CoverageMap) {
        (**self).view(view, map);
    }

    fn pose_period(&self) -> Option<Duration> {
        (**self).pose_period()
    }

    fn imu_period(&self) -> Option<Duration> {
        (**self).imu_period()
    }

    fn scans_kept_in(&self) -> Option<PathBuf> {
        (**self).scans_kept_in()
    }
}

/// An observer that may not be there.
impl<T: RunObserver> RunObserver for Option<T> {
    fn started(&mut self, start: &RunStart<'_>) {
        if let Some(inner) = self {
            inner.started(start);
        }
    }

    fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
        if let Some(inner) = self {
            inner.event(at, event);
        }
    }

    fn scan(&mut self, scan: &RecordedScan) {
        if let Some(inner) = self {
            inner.scan(scan);
        }
    }

    fn view(&mut self, view: &TakenView, map: &CoverageMap) {
        if let Some(inner) = self {
            inner.view(view, map);
        }
    }

    fn pose_period(&self) -> Option<Duration> {
        self.as_ref().and_then(RunObserver::pose_period)
    }

    fn imu_period(&self) -> Option<Duration> {
        self.as_ref().and_then(RunObserver::imu_period)
    }

    fn scans_kept_in(&self) -> Option<PathBuf> {
        self.as_ref().and_then(RunObserver::scans_kept_in)
    }
}
