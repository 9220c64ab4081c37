//! A run's folder: `report.json`, `cloud.ply` and, for a mapping run, the TUM
//! trajectories ([`RunDir`]), and `scans.jsonl` written as the run goes
//! ([`ScanLogFile`]): two sinks of a run, and the folder `twin replay` recomputes a run
//! from.

mod replay;
mod run_dir;
mod scan_log_file;

use std::path::Path;

pub use replay::{ReplaySinks, replay, replay_into};
pub use run_dir::RunDir;
pub use scan_log_file::ScanLogFile;

use crate::error::Result;
use crate::experiment::RunSink;

/// The sinks that write the run folder `dir` (created if missing): the scan log as the
/// run goes, then the report, the cloud and the trajectories.
pub fn folder_sinks(dir: &Path) -> Result<Vec<Box<dyn RunSink>>> {
    let folder = RunDir::create(dir)?;
    let log = ScanLogFile::create(&folder.file("scans.jsonl"))?;
    Ok(vec![Box::new(log), Box::new(folder)])
}
