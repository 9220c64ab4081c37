//! Rerun recordings of runs: the scene, the robot from its URDF moving through it, every
//! scan, the cloud growing, the results against the truth, on a `sim_time` timeline (and a
//! `scan` index). Only this module knows rerun; robot/ hands out plain data. Works for
//! any robot: the twin is drawn at its true pose, a device from what it measured.

mod blueprint;
pub mod colors;
mod compare;
mod coverage;
mod framing;
mod open;
mod planner;
mod results;
pub mod rr;
mod scans;
mod scene;
mod sink;
mod urdf_visuals;

use std::cell::RefCell;

use crawler_robot::time::Timestamp;
use rr::{AsComponents, EntityPath, RecordingStream};

use crawler_twin::{Error, Result};

pub use crate::RecordOptions;
pub use compare::CompareRecording;
pub use framing::Framing;
pub use scans::ScanRecorder;
pub use sink::RecordingSink;

/// The timeline of simulated (or, on the robot, device) time.
pub const SIM_TIME: &str = "sim_time";
/// The timeline of scan indices.
pub const SCAN: &str = "scan";

/// A run's recording. Without a sink every call does nothing, so the run code logs
/// unconditionally. A failed log call does not stop the run: the first failure is kept and
/// [`Recording::finish`] reports it.
#[derive(Debug)]
pub struct Recording {
    stream: Option<RecordingStream>,
    failure: RefCell<Option<String>>,
    /// How the 3D view opens, once the layout is sent: labels are placed for it.
    framing: std::cell::Cell<Option<Framing>>,
}

impl Recording {
    /// A recording that records nothing.
    pub fn disabled() -> Self {
        Self {
            stream: None,
            failure: RefCell::new(None),
            framing: std::cell::Cell::new(None),
        }
    }

    /// Whether this recording has a sink.
    pub fn is_enabled(&self) -> bool {
        self.stream.is_some()
    }

    /// Sets the time of what is logged next: `sim_time` at `stamp`, no scan index.
    pub fn at_time(&self, stamp: Timestamp) {
        if let Some(stream) = &self.stream {
            stream.set_duration_secs(SIM_TIME, stamp.as_secs_f64());
            stream.disable_timeline(SCAN);
        }
    }

    /// Sets the time of what is logged next: `sim_time` at `stamp` and scan `index`.
    pub fn at_scan(&self, stamp: Timestamp, index: u32) {
        if let Some(stream) = &self.stream {
            stream.set_duration_secs(SIM_TIME, stamp.as_secs_f64());
            stream.set_time_sequence(SCAN, i64::from(index));
        }
    }

    /// Logs `data` at `path` at the current time.
    pub fn log(&self, path: impl Into<EntityPath>, data: &impl AsComponents) {
        if let Some(stream) = &self.stream {
            let path = path.into();
            if let Err(err) = stream.log(path.clone(), data) {
                self.fail(format!("logging {path}: {err}"));
            }
        }
    }

    /// Logs `data` at `path` for all times.
    pub fn log_static(&self, path: impl Into<EntityPath>, data: &impl AsComponents) {
        if let Some(stream) = &self.stream {
            let path = path.into();
            if let Err(err) = stream.log_static(path.clone(), data) {
                self.fail(format!("logging {path}: {err}"));
            }
        }
    }

    /// Logs one scalar sample of the time series at `path` at the current time.
    pub fn scalar(&self, path: impl Into<EntityPath>, value: f64) {
        if value.is_finite() {
            self.log(path, &rr::Scalars::single(value));
        }
    }

    /// Flushes everything to the sinks; an error if a log call or the flush failed (the
    /// file then holds what was written before).
    pub fn finish(self) -> Result<()> {
        let Some(stream) = &self.stream else {
            return Ok(());
        };
        let flushed = stream.flush_blocking();
        if let Some(failure) = self.failure.borrow_mut().take() {
            return Err(Error::Recording(format!(
                "the rerun recording is incomplete: {failure}"
            )));
        }
        flushed.map_err(|err| Error::Recording(format!("writing the rerun recording: {err}")))
    }

    fn fail(&self, message: String) {
        self.failure.borrow_mut().get_or_insert(message);
    }
}
