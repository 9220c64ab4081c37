//! The outputs of a run beyond its folder: the rerun recording (feature `rerun`) and the
//! ROS 2 bag (feature `mcap`), each a [`RunSink`] of the experiment library that observes
//! the session as it goes, so a run that stops keeps what it measured, and [`Outputs`],
//! which opens every sink of a `twin run`, the folder's included.
//!
//! Role and layers: this crate depends on the experiment library (`crawler-twin`),
//! `crawler-robot`, `crawler-sim` and the writers' crates (`re_sdk`, `mcap`); nothing of
//! the experiment library depends on it, and it knows neither the command line nor the
//! virtual hardware.

#[cfg(feature = "mcap")]
pub mod mcap;
#[cfg(feature = "rerun")]
pub mod recording;

use std::path::PathBuf;

use crawler_twin::Result;
use crawler_twin::RunSink;
use crawler_twin::run_folder::folder_sinks;
use crawler_twin::session::Loaded;

#[cfg(feature = "mcap")]
pub use mcap::McapSink;
#[cfg(feature = "rerun")]
pub use recording::{CompareRecording, Recording, RecordingSink};

/// Where a run's recording goes: a file, a viewer started for it, both or neither.
#[derive(Debug, Clone, Default)]
pub struct RecordOptions {
    /// Write the recording to this `.rrd` file, as the run goes.
    pub rrd: Option<PathBuf>,
    /// Start a rerun viewer (the `rerun` program on PATH) and stream to it.
    pub spawn: bool,
}

impl RecordOptions {
    /// Whether anything is to be recorded.
    pub fn enabled(&self) -> bool {
        self.rrd.is_some() || self.spawn
    }
}

/// Where a run's outputs go. The default writes nothing.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// The run folder (`report.json`, `cloud.ply`, `scans.jsonl`, trajectories); `None`
    /// writes no files.
    pub dir: Option<PathBuf>,
    /// The rerun recording.
    pub record: RecordOptions,
    /// The ROS 2 bag (an MCAP file), written as the run goes; `None` writes none.
    pub mcap: Option<PathBuf>,
}

impl Outputs {
    /// Opens the sinks of a run of `loaded`: the run folder's, the recording's and the
    /// bag's, in that order (the order they are told how the run ended). An output this
    /// build leaves out (a feature off) is an error when asked for.
    #[cfg_attr(not(any(feature = "rerun", feature = "mcap")), allow(unused_variables))]
    pub fn sinks(&self, loaded: &Loaded) -> Result<Vec<Box<dyn RunSink>>> {
        let mut sinks: Vec<Box<dyn RunSink>> = Vec::new();
        if let Some(dir) = &self.dir {
            sinks.extend(folder_sinks(dir)?);
        }
        #[cfg(feature = "rerun")]
        sinks.push(Box::new(RecordingSink::open(&self.record, loaded)?));
        #[cfg(not(feature = "rerun"))]
        if self.record.enabled() {
            return Err(left_out("the rerun recording", "rerun"));
        }
        if let Some(path) = &self.mcap {
            #[cfg(feature = "mcap")]
            sinks.push(Box::new(McapSink::create(path, loaded)?));
            #[cfg(not(feature = "mcap"))]
            return Err(left_out(
                &format!("the ROS 2 bag {}", path.display()),
                "mcap",
            ));
        }
        Ok(sinks)
    }
}

/// The error for an output this build was compiled without.
#[cfg(not(all(feature = "rerun", feature = "mcap")))]
fn left_out(what: &str, feature: &str) -> crawler_twin::Error {
    crawler_twin::Error::setting(
        what.to_owned(),
        format!("this build of crawler-outputs has no '{feature}' feature"),
    )
}
