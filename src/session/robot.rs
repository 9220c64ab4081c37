//! What a session needs of a robot beyond the device traits: whether it knows its true
//! pose (the twin does, a device does not), the truth of its scans once a run is over, and
//! how to end a run on it.

use std::time::Duration;

use crawler_robot::devices::{AccelSample, DeviceError, Robot};
use crawler_robot::sensing::SensingController;
use crawler_sim::SimBackend;
use nalgebra::Isometry3;

use super::Loaded;
use super::clearance::check_clearance;
use crate::error::Result;
use crate::formats::{StoredPose, StoredTruth, TruthLog};

/// How long the twin is left to settle on the ground before a run starts: the scenario
/// places the robot just above it.
pub const LANDING: Duration = Duration::from_millis(500);

/// The truth of a run's scans, as its robot knows it once the run is over.
#[derive(Debug, Clone)]
pub enum RunTruth {
    /// The twin's record of every scan, in order.
    Twin(Vec<StoredTruth>),
    /// The truth log of the `twin serve` behind the devices.
    Log(TruthLog),
    /// Nothing knows it (the real robot).
    Unknown,
}

/// A robot a session can drive: the twin or devices through their drivers.
pub trait SessionRobot: Robot {
    /// Robot time to wait before the run, for the robot to settle where it was placed.
    fn landing(&self) -> Duration {
        Duration::ZERO
    }

    /// base_link's true pose in the world now, if this robot knows it (the twin).
    fn true_world_from_base(&self) -> Option<Isometry3<f64>> {
        None
    }

    /// Every link's true pose in the world now; empty if unknown.
    fn true_link_poses(&self) -> Vec<(String, Isometry3<f64>)> {
        Vec::new()
    }

    /// An accelerometer sample for the outputs alone, where the robot can take one without
    /// touching what the controller reads (the twin, from a noise stream of its own);
    /// `None` on a device, whose link carries only the controller's own requests.
    fn monitor_acceleration(&mut self) -> Option<Result<AccelSample, DeviceError>> {
        None
    }

    /// Checks, before the arm moves, that every sweep target of `loaded`'s plan is safe
    /// to drive to (the twin checks the arm against its scene; a device cannot).
    fn check_reach(&self, _loaded: &Loaded, _controller: &SensingController<'_>) -> Result<()> {
        Ok(())
    }

    /// Each touch of the arm and the scene so far, where the robot counts them (the twin,
    /// from its physics); `None` where nothing does.
    fn arm_contacts(&self) -> Option<Vec<crawler_sim::ArmContact>> {
        None
    }

    /// The truth of the scans taken, read once the run is over.
    fn truth(&self) -> Result<RunTruth> {
        Ok(RunTruth::Unknown)
    }

    /// Ends the run on the robot (turns the laser off); what went wrong doing so, as a
    /// warning: the run's data is complete either way.
    fn close(&mut self) -> Option<String> {
        None
    }

    /// The health of the device links, one line (retries, timeouts, dropped scans); `None`
    /// when there are no links.
    fn link_summary(&self) -> Option<String> {
        None
    }

    /// The host's clock and the sensor-clock sync, for a robot behind drivers (`None` for
    /// the twin, whose scans carry robot time itself).
    fn host_clock(&self) -> Option<HostClockState> {
        None
    }
}

/// What a run through the drivers knows of its clocks: when its robot time started, how
/// fast it runs, and what it made of the sensor's counter.
#[derive(Debug, Clone, Copy)]
pub struct HostClockState {
    /// The host instant robot time zero is.
    pub start: std::time::Instant,
    /// Robot seconds per host second.
    pub scale: f64,
    /// The drift the driver found between the sensor's counter and the host, ppm.
    pub urg_drift_ppm: f64,
}

impl SessionRobot for SimBackend {
    fn landing(&self) -> Duration {
        LANDING
    }

    fn true_world_from_base(&self) -> Option<Isometry3<f64>> {
        Some(self.world().world_from_base())
    }

    fn monitor_acceleration(&mut self) -> Option<Result<AccelSample, DeviceError>> {
        Some(SimBackend::monitor_acceleration(self))
    }

    fn true_link_poses(&self) -> Vec<(String, Isometry3<f64>)> {
        let world = self.world();
        world
            .link_placements()
            .iter()
            .filter_map(|link| Some((link.name.clone(), world.world_from_link(&link.name)?)))
            .collect()
    }

    fn check_reach(&self, loaded: &Loaded, controller: &SensingController<'_>) -> Result<()> {
        check_clearance(loaded, controller, self.world())
    }

    fn arm_contacts(&self) -> Option<Vec<crawler_sim::ArmContact>> {
        Some(self.world().arm_contacts().to_vec())
    }

    fn truth(&self) -> Result<RunTruth> {
        Ok(RunTruth::Twin(
            self.scan_truths()
                .iter()
                .map(|truth| StoredTruth {
                    world_from_base: StoredPose::from_isometry(&truth.world_from_base),
                    world_from_laser: StoredPose::from_isometry(&truth.world_from_laser),
                })
                .collect(),
        ))
    }
}
