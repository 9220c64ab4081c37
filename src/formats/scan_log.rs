//! The raw scans of a run with the poses they were taken at, one JSON object per line
//! (`scans.jsonl`), and the ground truth when it is known: what `twin replay` rebuilds a
//! run's report from.

use std::io::{BufRead, Write};

use crawler_robot::devices::{LaserScan, ScanGeometry};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::sensing::{RecordedScan, ScanMotion, ScanTarget, TiltEstimate};
use crawler_robot::time::Timestamp;
use serde::{Deserialize, Serialize};

use super::StoredPose;
use crate::error::{Error, Result};

/// What the simulator knew when a scan was taken, for evaluation (never used by the
/// robot's own computation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StoredTruth {
    /// base_link in the world.
    pub world_from_base: StoredPose,
    /// The laser in the world.
    pub world_from_laser: StoredPose,
}

/// One line of `scans.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScanLine {
    /// Position in the run, from 0.
    pub index: u32,
    /// Which sweep of the plan (0 for a moving run).
    pub sweep: usize,
    /// The arm target the scan was taken at.
    pub target: ScanTarget,
    /// The scan's time, ns of simulated (or robot) time: when its first beam (`first_step`)
    /// was taken, as ROS stamps a LaserScan. Every pose of the line holds at this time.
    pub first_beam_ns: u64,
    /// The device's own 24-bit millisecond timestamp of the scan, when it gave one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device_stamp_ms: Option<u32>,
    /// First step of `ranges_mm`.
    pub first_step: u16,
    /// Last step of `ranges_mm`.
    pub last_step: u16,
    /// Raw readings, mm; values below 20 are the device's error codes.
    pub ranges_mm: Vec<u16>,
    /// The arm's measured joint angles, rad.
    pub joints_rad: [f64; 3],
    /// The body tilt estimate.
    pub tilt: TiltEstimate,
    /// rH_s of eq. (1).
    pub base_from_laser: StoredPose,
    /// 0H_r of eq. (1): the robot's own estimate.
    pub map_from_base: StoredPose,
    /// The calibrated range offset eq. (1) took off every reading, m (absent: none).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub range_offset_m: f64,
    /// How the robot and the arm moved during the sweep (absent: standing still).
    #[serde(default, skip_serializing_if = "ScanMotion::is_still")]
    pub motion: ScanMotion,
    /// Ground truth, when the run's robot (the twin, or a server's truth log) knows it.
    #[serde(default)]
    pub truth: Option<StoredTruth>,
}

impl ScanLine {
    /// The line of `scan`, without truth.
    pub fn new(scan: &RecordedScan) -> Self {
        Self {
            index: scan.index,
            sweep: scan.sweep,
            target: scan.target,
            first_beam_ns: scan.stamp().as_nanos(),
            device_stamp_ms: scan.scan.device_stamp_ms,
            first_step: scan.scan.geometry.first_step,
            last_step: scan.scan.geometry.last_step,
            ranges_mm: scan.scan.ranges_mm.clone(),
            joints_rad: scan.joints.to_array(),
            tilt: scan.tilt,
            base_from_laser: StoredPose::from_isometry(&scan.base_from_laser),
            map_from_base: StoredPose::from_isometry(&scan.map_from_base),
            range_offset_m: scan.range_offset_m,
            motion: scan.motion,
            truth: None,
        }
    }

    /// The device's geometry with this line's step range (the URG-04LX's otherwise).
    pub fn geometry(&self) -> ScanGeometry {
        ScanGeometry {
            first_step: self.first_step,
            last_step: self.last_step,
            ..ScanGeometry::URG_04LX
        }
    }

    /// The scan's time: its first beam's.
    pub fn first_beam(&self) -> Timestamp {
        Timestamp::from_nanos(self.first_beam_ns)
    }

    /// When the scan's mirror passed step 0 (the device's own stamp is of this moment).
    pub fn step0_stamp(&self) -> Timestamp {
        LaserScan::stamp_of_first_beam(self.first_beam(), &self.geometry())
    }

    /// The recorded scan this line holds; the geometry is the URG-04LX's, with the stored
    /// step range. An error if the readings do not fill the step range.
    pub fn to_recorded(&self) -> Result<RecordedScan> {
        self.check_steps(&format!("scan {}", self.index))?;
        let geometry = self.geometry();
        Ok(RecordedScan {
            index: self.index,
            sweep: self.sweep,
            target: self.target,
            scan: LaserScan {
                stamp: self.step0_stamp(),
                device_stamp_ms: self.device_stamp_ms,
                geometry,
                ranges_mm: self.ranges_mm.clone(),
            },
            joints: ArmJoints::from_array(self.joints_rad),
            tilt: self.tilt,
            base_from_laser: self.base_from_laser.to_isometry(),
            map_from_base: self.map_from_base.to_isometry(),
            range_offset_m: self.range_offset_m,
            motion: self.motion,
        })
    }

    /// An error naming `location` if the readings do not fill the step range.
    fn check_steps(&self, location: &str) -> Result<()> {
        let fills = self.last_step >= self.first_step
            && self.geometry().beam_count() == self.ranges_mm.len();
        if fills {
            return Ok(());
        }
        Err(Error::format(
            location,
            format!(
                "ranges_mm holds {} readings for steps first_step..=last_step = {}..={}",
                self.ranges_mm.len(),
                self.first_step,
                self.last_step
            ),
        ))
    }
}

/// Appends one line and flushes it, so the file holds every scan taken so far.
pub fn append(writer: &mut impl Write, line: &ScanLine) -> std::io::Result<()> {
    serde_json::to_writer(&mut *writer, line)?;
    writer.write_all(b"\n")?;
    writer.flush()
}

/// Reads every line of a `scans.jsonl`, each checked to hold a reading per step; errors
/// name `source` and the line.
pub fn read(reader: impl BufRead, source: &str) -> Result<Vec<ScanLine>> {
    let mut lines = Vec::new();
    for (number, text) in reader.lines().enumerate() {
        let location = format!("{source}:{}", number + 1);
        let text = text.map_err(|err| Error::format(&location, err))?;
        if text.trim().is_empty() {
            continue;
        }
        let line = if super::scan_log_legacy::is_legacy(&text) {
            super::scan_log_legacy::read_line(&text)
        } else {
            serde_json::from_str(&text)
        }
        .map_err(|err| Error::format(&location, format!("not a scan record: {err}")))?;
        line.check_steps(&location)?;
        lines.push(line);
    }
    Ok(lines)
}

fn is_zero(value: &f64) -> bool {
    *value == 0.0
}
