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
mod screen;
mod series;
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
    /// The layout sent, whose plots are fitted to their data at the end.
    layout: RefCell<Option<blueprint::Layout>>,
    /// Whether a viewer shows the recording as it goes (its layout is then sent once).
    live: bool,
    /// What each plot holds, for fitting its axis.
    plots: RefCell<series::Plots>,
    /// How each series not yet logged is drawn.
    styles: RefCell<series::Styles>,
    /// The sim_time of what is logged next, ns.
    now_ns: std::cell::Cell<i64>,
    /// Each trajectory's name, end and colour, labelled together at the end.
    trajectory_ends: RefCell<Vec<(String, nalgebra::Point3<f64>, rr::datatypes::Rgba32)>>,
}

impl Recording {
    /// A recording that records nothing.
    pub fn disabled() -> Self {
        Self::with_stream(None, false)
    }

    /// A recording into `stream` (none: one that records nothing), `live` in a viewer.
    fn with_stream(stream: Option<RecordingStream>, live: bool) -> Self {
        Self {
            stream,
            failure: RefCell::new(None),
            framing: std::cell::Cell::new(None),
            layout: RefCell::new(None),
            live,
            plots: RefCell::new(series::Plots::new()),
            styles: RefCell::new(series::Styles::new()),
            now_ns: std::cell::Cell::new(0),
            trajectory_ends: RefCell::new(Vec::new()),
        }
    }

    /// Whether this recording has a sink.
    pub fn is_enabled(&self) -> bool {
        self.stream.is_some()
    }

    /// Sets the time of what is logged next: `sim_time` at `stamp`, no scan index.
    pub fn at_time(&self, stamp: Timestamp) {
        self.set_now(stamp);
        if let Some(stream) = &self.stream {
            stream.set_duration_secs(SIM_TIME, stamp.as_secs_f64());
            stream.disable_timeline(SCAN);
        }
    }

    /// Sets the time of what is logged next: `sim_time` at `stamp` and scan `index`.
    pub fn at_scan(&self, stamp: Timestamp, index: u32) {
        self.set_now(stamp);
        if let Some(stream) = &self.stream {
            stream.set_duration_secs(SIM_TIME, stamp.as_secs_f64());
            stream.set_time_sequence(SCAN, i64::from(index));
        }
    }

    /// Notes `stamp` as the time of what is logged next, for the plots' time axes.
    fn set_now(&self, stamp: Timestamp) {
        self.now_ns
            .set(i64::try_from(stamp.as_nanos()).unwrap_or(i64::MAX));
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
        if value.is_finite() && self.is_enabled() {
            let path = path.into();
            self.note_value(path.to_string().trim_start_matches('/'), value);
            self.log(path, &rr::Scalars::single(value));
        }
    }

    /// Flushes everything to the sinks; an error if a log call or the flush failed (the
    /// file then holds what was written before).
    pub fn finish(self) -> Result<()> {
        let Some(stream) = &self.stream else {
            return Ok(());
        };
        self.label_trajectories();
        self.fit_plot_axes();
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
