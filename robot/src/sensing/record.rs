//! What a sensing run records: every scan with the poses eq. (1) needs.

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::scan_motion::ScanMotion;
use super::tilt::TiltEstimate;
use crate::devices::LaserScan;
use crate::kinematics::ArmJoints;

/// The arm target a scan was taken at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ScanTarget {
    /// Vertical sweep: flat at this height above the upper surface, m.
    Height { above_top_m: f64 },
    /// Tilt sweep: this sensor pitch in base_link, rad.
    Pitch { pitch_rad: f64 },
    /// A conventional rig's scan (`twin compare`): its sensor `sensor` (the rig's laser
    /// links in file order, from 0) with the rig's one joint at `angle_rad` (0 for a rig of
    /// fixed sensors).
    Rig { sensor: usize, angle_rad: f64 },
    /// A view the planner chose: the laser at (`x_m`, `z_m`) in base_link, pitched
    /// `pitch_rad` (positive nose-down).
    View { x_m: f64, z_m: f64, pitch_rad: f64 },
}

impl std::fmt::Display for ScanTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Height { above_top_m } => write!(f, "height {:.0} mm", above_top_m * 1e3),
            Self::Pitch { pitch_rad } => write!(f, "pitch {:.1} deg", pitch_rad.to_degrees()),
            Self::Rig { sensor, angle_rad } => {
                write!(f, "sensor {sensor} at {:.1} deg", angle_rad.to_degrees())
            }
            Self::View {
                x_m,
                z_m,
                pitch_rad,
            } => write!(
                f,
                "view x {:.0} mm, z {:.0} mm, pitch {:.1} deg",
                x_m * 1e3,
                z_m * 1e3,
                pitch_rad.to_degrees()
            ),
        }
    }
}

/// One scan and the poses it was taken at: the raw readings (error codes kept), the arm's
/// measured angles, and the transforms of eq. (1).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedScan {
    /// Position in the run, from 0.
    pub index: u32,
    /// Which sweep of the plan.
    pub sweep: usize,
    /// The target the arm was commanded to.
    pub target: ScanTarget,
    /// The scan as the device gave it.
    pub scan: LaserScan,
    /// The arm's measured joint angles, the mean of the readings before and after the scan.
    pub joints: ArmJoints,
    /// The body tilt estimated before the sweep.
    pub tilt: TiltEstimate,
    /// rH_s of eq. (1): the laser in base_link, from the measured joint angles.
    pub base_from_laser: Isometry3<f64>,
    /// 0H_r of eq. (1): base_link in the robot's gravity-aligned map frame (its start pose).
    pub map_from_base: Isometry3<f64>,
    /// The range finder's calibrated reading offset eq. (1) takes off every reading, m (0
    /// uncalibrated); the scan itself keeps the readings as the device gave them.
    pub range_offset_m: f64,
    /// How the robot and the arm moved during the sweep; the poses above hold at the scan's
    /// time ([`Self::stamp`], its first beam), and each beam is placed by this motion at its
    /// own time.
    pub motion: ScanMotion,
}

impl RecordedScan {
    /// The scan's time, at which its poses hold: its first beam's
    /// ([`LaserScan::first_beam_stamp`]).
    pub fn stamp(&self) -> crate::time::Timestamp {
        self.scan.first_beam_stamp()
    }

    /// The laser in the map frame: 0H_r * rH_s.
    pub fn map_from_laser(&self) -> Isometry3<f64> {
        self.map_from_base * self.base_from_laser
    }
}

/// Everything a sensing run produced, in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensingRun {
    /// The scans in the order taken.
    pub scans: Vec<RecordedScan>,
}
