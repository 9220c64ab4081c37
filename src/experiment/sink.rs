//! Where a run's results go: every output (the run folder, the scan log, the rerun
//! recording, the ROS 2 bag, or one of the user's own) is a [`RunSink`] handed to
//! [`Experiment::run`](super::Experiment::run). It sees the run as it goes (it is a
//! [`RunObserver`]) and is told once how it ended; the experiment knows none of them.

use std::path::PathBuf;
use std::time::Duration;

use crawler_robot::planner::{CoverageMap, TakenView};
use crawler_robot::sensing::RecordedScan;
use crawler_robot::time::Timestamp;

use crate::error::{Error, Result};
use crate::evaluation::Evaluation;
use crate::formats::RunReport;
use crate::session::{Loaded, RobotEvent, RunObserver, RunRecord, RunStart};

/// How a run ended, for the sinks' end-of-run hook.
#[derive(Debug, Clone, Copy)]
pub struct RunEnd<'a> {
    /// The scenario with its robot, as run.
    pub loaded: &'a Loaded,
    /// What the session recorded: every scan with its truth, the end time.
    pub record: &'a RunRecord,
    /// What the evaluation measured, clouds and maps included.
    pub evaluation: &'a Evaluation,
    /// The report (`report.json`'s content), wall time included.
    pub report: &'a RunReport,
}

/// One output of a run: an observer of the session with an end-of-run hook.
pub trait RunSink: RunObserver {
    /// The run ended and was evaluated: writes what is known only now and closes.
    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<()>;

    /// The run failed with `error` (the robot, the evaluation or another sink): keeps
    /// what was written, says how it ended where it can, and closes.
    fn failed(self: Box<Self>, _error: &Error) {}

    /// What went wrong in this output that did not spoil the run (a mesh not drawn).
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// The sinks of one run, seen by the session as one observer (in their order).
pub(crate) struct Sinks(pub(crate) Vec<Box<dyn RunSink>>);

impl Sinks {
    /// Every sink's warnings, in order.
    pub(crate) fn warnings(&self) -> Vec<String> {
        self.0.iter().flat_map(|sink| sink.warnings()).collect()
    }

    /// Ends every sink with `end`, in order; after the first that fails the rest are told
    /// of its error instead, and that error is returned.
    pub(crate) fn finish(self, end: &RunEnd<'_>) -> Result<()> {
        let mut first_error: Option<Error> = None;
        for sink in self.0 {
            match &first_error {
                None => {
                    if let Err(err) = sink.finish(end) {
                        first_error = Some(err);
                    }
                }
                Some(err) => sink.failed(err),
            }
        }
        first_error.map_or(Ok(()), Err)
    }

    /// Tells every sink the run failed with `error`.
    pub(crate) fn failed(self, error: &Error) {
        for sink in self.0 {
            sink.failed(error);
        }
    }
}

impl RunObserver for Sinks {
    fn started(&mut self, start: &RunStart<'_>) {
        for sink in &mut self.0 {
            sink.started(start);
        }
    }

    fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
        for sink in &mut self.0 {
            sink.event(at, event);
        }
    }

    fn scan(&mut self, scan: &RecordedScan) {
        for sink in &mut self.0 {
            sink.scan(scan);
        }
    }

    fn view(&mut self, view: &TakenView, map: &CoverageMap) {
        for sink in &mut self.0 {
            sink.view(view, map);
        }
    }

    fn pose_period(&self) -> Option<Duration> {
        self.0.iter().filter_map(|sink| sink.pose_period()).min()
    }

    fn imu_period(&self) -> Option<Duration> {
        self.0.iter().filter_map(|sink| sink.imu_period()).min()
    }

    fn scans_kept_in(&self) -> Option<PathBuf> {
        self.0.iter().find_map(|sink| sink.scans_kept_in())
    }
}
