//! The ground truth `twin serve --truth-log` writes for the scans it serves, so a run
//! through the hardware path (`twin run --backend hw --truth FILE`) is measured against
//! the truth as a direct run is. Scans are matched by the sensor's own timestamp.

use std::collections::HashMap;
use std::io::BufRead;
use std::path::Path;

use anyhow::Context;
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::scan_log::{StoredPose, StoredTruth};

/// One line of a truth log.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TruthLine {
    /// The first line: base_link in the world when serving began.
    Start { world_from_base: StoredPose },
    /// A scan served: the sensor's 24-bit ms timestamp and the true poses.
    Scan {
        device_ms: u32,
        world_from_base: StoredPose,
        world_from_laser: StoredPose,
    },
}

/// A truth log, read.
#[derive(Debug, Clone)]
pub struct TruthLog {
    /// base_link in the world when serving began.
    pub start: Isometry3<f64>,
    scans: HashMap<u32, StoredTruth>,
}

impl TruthLog {
    /// Reads the log at `path`; an error names the line that is not a truth line.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let file =
            std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
        let mut start = None;
        let mut scans = HashMap::new();
        for (number, line) in std::io::BufReader::new(file).lines().enumerate() {
            let line = line.with_context(|| format!("reading {}", path.display()))?;
            let parsed: TruthLine = serde_json::from_str(&line)
                .with_context(|| format!("{}:{}: not a truth line", path.display(), number + 1))?;
            match parsed {
                TruthLine::Start { world_from_base } => start = Some(world_from_base.to_isometry()),
                TruthLine::Scan {
                    device_ms,
                    world_from_base,
                    world_from_laser,
                } => {
                    scans.insert(
                        device_ms,
                        StoredTruth {
                            world_from_base,
                            world_from_laser,
                        },
                    );
                }
            }
        }
        let start = start.with_context(|| format!("{}: no start line", path.display()))?;
        Ok(Self { start, scans })
    }

    /// The truth of the scan the sensor stamped `device_ms`.
    pub fn scan(&self, device_ms: u32) -> Option<StoredTruth> {
        self.scans.get(&device_ms).copied()
    }
}
