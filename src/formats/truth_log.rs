//! The ground truth `twin serve --truth-log` writes for the scans it serves, so a run
//! through the hardware path (`twin run --backend hw --truth FILE`) is measured against
//! the truth as a direct run is. Scans are matched by the sensor's own timestamp.

use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::path::Path;

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::{StoredPose, StoredTruth};
use crate::error::{Error, Result};

/// One line of a truth log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TruthLine {
    /// The first line: base_link in the world when serving began.
    Start {
        /// base_link in the world.
        world_from_base: StoredPose,
        /// How fast the served sensor's counter runs, ppm (`[sensors.lrf] clock_drift_ppm`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        clock_drift_ppm: Option<f64>,
    },
    /// A scan served: the sensor's 24-bit ms timestamp and the true poses.
    Scan {
        /// The timestamp the emulated sensor gave the scan.
        device_ms: u32,
        /// base_link in the world.
        world_from_base: StoredPose,
        /// The laser in the world.
        world_from_laser: StoredPose,
        /// When the scan's step 0 passed, on the machine's monotonic clock, ns (the time
        /// the server paced the twin to): the truth a host's stamp is measured against.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        step0_monotonic_ns: Option<u64>,
    },
    /// The arm began to touch the scene (the twin's physics).
    ArmContact(crawler_sim::ArmContact),
}

impl TruthLine {
    /// Writes the line and its end.
    pub fn write(&self, writer: &mut impl Write) -> std::io::Result<()> {
        serde_json::to_writer(&mut *writer, self)?;
        writer.write_all(b"\n")
    }
}

/// A truth log, read.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthLog {
    /// base_link in the world when serving began.
    pub start: Isometry3<f64>,
    /// How fast the served sensor's counter ran, ppm, if the log says.
    pub clock_drift_ppm: Option<f64>,
    /// Each touch of the arm and the scene the server's twin counted, in order.
    pub arm_contacts: Vec<crawler_sim::ArmContact>,
    scans: HashMap<u32, StoredTruth>,
    step0_monotonic_ns: HashMap<u32, u64>,
}

impl TruthLog {
    /// Reads the log at `path`; an error names the line that is not a truth line.
    pub fn read(path: &Path) -> Result<Self> {
        let file = std::fs::File::open(path).map_err(Error::io("opening", path))?;
        Self::from_reader(std::io::BufReader::new(file), &path.display().to_string())
    }

    /// Reads a log from `reader`; errors name `source` and the line.
    pub fn from_reader(reader: impl BufRead, source: &str) -> Result<Self> {
        let mut start = None;
        let mut clock_drift_ppm = None;
        let mut scans = HashMap::new();
        let mut step0_monotonic_ns = HashMap::new();
        let mut arm_contacts = Vec::new();
        for (number, line) in reader.lines().enumerate() {
            let location = format!("{source}:{}", number + 1);
            let line = line.map_err(|err| Error::format(&location, err))?;
            let parsed: TruthLine = serde_json::from_str(&line)
                .map_err(|err| Error::format(&location, format!("not a truth line: {err}")))?;
            match parsed {
                TruthLine::Start {
                    world_from_base,
                    clock_drift_ppm: drift,
                } => {
                    start = Some(world_from_base.to_isometry());
                    clock_drift_ppm = drift;
                }
                TruthLine::Scan {
                    device_ms,
                    world_from_base,
                    world_from_laser,
                    step0_monotonic_ns: monotonic,
                } => {
                    if let Some(ns) = monotonic {
                        step0_monotonic_ns.insert(device_ms, ns);
                    }
                    scans.insert(
                        device_ms,
                        StoredTruth {
                            world_from_base,
                            world_from_laser,
                        },
                    );
                }
                TruthLine::ArmContact(contact) => arm_contacts.push(contact),
            }
        }
        let start = start.ok_or_else(|| Error::format(source, "no start line"))?;
        Ok(Self {
            start,
            clock_drift_ppm,
            arm_contacts,
            scans,
            step0_monotonic_ns,
        })
    }

    /// The truth of the scan the sensor stamped `device_ms`.
    pub fn scan(&self, device_ms: u32) -> Option<StoredTruth> {
        self.scans.get(&device_ms).copied()
    }

    /// When the scan the sensor stamped `device_ms` started, on the machine's monotonic
    /// clock, ns, if the log says.
    pub fn step0_monotonic_ns(&self, device_ms: u32) -> Option<u64> {
        self.step0_monotonic_ns.get(&device_ms).copied()
    }

    /// Scans in the log.
    pub fn len(&self) -> usize {
        self.scans.len()
    }

    /// Whether the log holds no scan.
    pub fn is_empty(&self) -> bool {
        self.scans.is_empty()
    }
}
