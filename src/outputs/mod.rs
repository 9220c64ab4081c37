//! What a run leaves a user: the run folder (`report.json`, `cloud.ply`, `scans.jsonl`,
//! TUM trajectories), the rerun recording and the ROS 2 bag (MCAP). Both observe the session as it goes, so a
//! run that stops keeps what it measured.

pub mod mcap;
pub mod recording;
mod run_dir;
mod scan_log_file;

pub use mcap::McapObserver;
pub use recording::{RecordOptions, Recording, RecordingObserver};
pub use run_dir::RunDir;
pub use scan_log_file::ScanLogFile;
