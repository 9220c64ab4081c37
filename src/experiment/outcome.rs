//! What a run is asked for (which robot) and what it gives back.

use std::path::PathBuf;

use crate::formats::{RunReport, ScanLine};

/// Which robot a run drives.
#[derive(Debug, Clone, Default)]
pub enum Backend {
    /// The twin, in this process.
    #[default]
    Twin,
    /// The devices of a DEVICES.toml through the real drivers (the robot, or `twin serve`).
    Hardware {
        /// The DEVICES.toml.
        devices: PathBuf,
        /// The truth log of the `twin serve` behind the devices, to measure against.
        truth_log: Option<PathBuf>,
    },
}

/// What a run gave.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The report, as `report.json` holds it.
    pub report: RunReport,
    /// Every scan with its truth, as `scans.jsonl` holds them.
    pub lines: Vec<ScanLine>,
    /// The device links' health, for a run through the drivers.
    pub link_summary: Option<String>,
    /// What went wrong that did not spoil the run (a mesh not drawn, heights of a drive
    /// out of the arm's reach, the laser not turned off).
    pub warnings: Vec<String>,
}
