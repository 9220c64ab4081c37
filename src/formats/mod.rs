//! The files a run gives and reads back, as typed data: the scan log (`scans.jsonl`), the
//! truth log of `twin serve`, the report (`report.json`) and its table, and TUM
//! trajectories. Every format round-trips: what is written reads back equal.

mod noise;
mod pose;
pub mod report;
mod scan_log;
mod scan_log_legacy;
mod truth_log;
mod tum;

pub use noise::NoiseLabel;
pub use pose::StoredPose;
pub use report::{RunHeader, RunReport};
pub use scan_log::{ScanLine, StoredTruth, append as append_scan_line, read as read_scan_log};
pub use truth_log::{TruthLine, TruthLog};
pub use tum::write_tum;

#[cfg(test)]
mod tests;
