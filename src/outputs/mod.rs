//! What a run leaves a user beyond its folder: the rerun recording and the ROS 2 bag
//! (MCAP), each a sink of the run that observes the session as it goes, so a run that
//! stops keeps what it measured. [`Outputs`] names every output of a run, the folder
//! included, and opens their sinks.

pub mod mcap;
pub mod recording;

use std::path::PathBuf;

pub use mcap::McapSink;
pub use recording::{RecordOptions, Recording, RecordingSink};

use crate::error::Result;
use crate::experiment::RunSink;
use crate::run_folder::folder_sinks;
use crate::session::Loaded;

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
    /// bag's, in that order (the order they are told how the run ended).
    pub fn sinks(&self, loaded: &Loaded) -> Result<Vec<Box<dyn RunSink>>> {
        let mut sinks: Vec<Box<dyn RunSink>> = Vec::new();
        if let Some(dir) = &self.dir {
            sinks.extend(folder_sinks(dir)?);
        }
        sinks.push(Box::new(RecordingSink::open(&self.record, loaded)?));
        if let Some(path) = &self.mcap {
            sinks.push(Box::new(McapSink::create(path, loaded)?));
        }
        Ok(sinks)
    }
}
