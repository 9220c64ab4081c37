//! The laser range finder: a planar scan of range readings at fixed angular steps.

use std::f64::consts::TAU;
use std::time::Duration;

use super::DeviceError;
use crate::time::Timestamp;

/// The step geometry and limits of a Hokuyo scanner, as SCIP's `PP` reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanGeometry {
    /// First measurable step (SCIP AMIN).
    pub first_step: u16,
    /// Last measurable step (SCIP AMAX).
    pub last_step: u16,
    /// The step straight ahead, along the laser frame's x (SCIP AFRT).
    pub front_step: u16,
    /// Steps in a full turn of the mirror (SCIP ARES).
    pub steps_per_turn: u16,
    /// Time of one mirror turn (SCIP SCAN is its rate in rpm).
    pub scan_period: Duration,
    /// Shortest reported distance; smaller values are error codes (SCIP DMIN), mm.
    pub min_range_mm: u16,
    /// Longest reported distance (SCIP DMAX), mm.
    pub max_range_mm: u16,
}

impl ScanGeometry {
    /// The URG-04LX: steps 44..=725 of 1024, front 384, 600 rpm, 20..5600 mm.
    pub const URG_04LX: Self = Self {
        first_step: 44,
        last_step: 725,
        front_step: 384,
        steps_per_turn: 1024,
        scan_period: Duration::from_millis(100),
        min_range_mm: 20,
        max_range_mm: 5600,
    };

    /// Number of measurable beams (682 on the URG-04LX).
    pub fn beam_count(&self) -> usize {
        usize::from(self.last_step.saturating_sub(self.first_step)) + 1
    }

    /// Beam angle of `step` in the laser frame, counter-clockwise about z from x, rad.
    pub fn angle_rad(&self, step: u16) -> f64 {
        (f64::from(step) - f64::from(self.front_step)) * TAU / f64::from(self.steps_per_turn)
    }

    /// When the mirror passes `step`, after the scan's timestamp (taken at step 0).
    pub fn time_of_step(&self, step: u16) -> Duration {
        self.scan_period
            .mul_f64(f64::from(step) / f64::from(self.steps_per_turn))
    }
}

/// One range reading, classified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RangeReading {
    /// A measured distance, m.
    Distance { range_m: f64 },
    /// A device error code (a raw value below the minimum range); never a distance.
    Error { code: u16 },
}

/// A planar scan as the device delivered it: raw values, error codes kept.
#[derive(Debug, Clone, PartialEq)]
pub struct LaserScan {
    /// When the mirror passed step 0 of this scan.
    pub stamp: Timestamp,
    /// The device's step geometry.
    pub geometry: ScanGeometry,
    /// Raw readings for steps `first_step..=last_step`, mm; values below `min_range_mm`
    /// are error codes.
    pub ranges_mm: Vec<u16>,
    /// The device's own stamp of step 0 of this scan, when the device gives one: the
    /// URG-04LX's 24-bit millisecond counter (it wraps every 2^24 ms, 4.66 h), as its scan
    /// reply's timestamp line carries it, on the device's clock, not the host's (`stamp`).
    /// The twin's emulated URG-04LX gives its sim time of step 0 in ms, masked to 24 bits.
    /// `None` for a scan read back from a log that did not keep it.
    pub device_stamp_ms: Option<u32>,
}

impl LaserScan {
    /// Every beam: its step, its angle in the laser frame (rad) and its reading.
    pub fn beams(&self) -> impl Iterator<Item = (u16, f64, RangeReading)> + '_ {
        let geometry = self.geometry;
        (geometry.first_step..=geometry.last_step)
            .zip(&self.ranges_mm)
            .map(move |(step, &raw_mm)| {
                let reading = if raw_mm < geometry.min_range_mm {
                    RangeReading::Error { code: raw_mm }
                } else {
                    RangeReading::Distance {
                        range_m: f64::from(raw_mm) / 1000.0,
                    }
                };
                (step, geometry.angle_rad(step), reading)
            })
    }

    /// When the mirror passed `step` of this scan.
    pub fn time_of_step(&self, step: u16) -> Timestamp {
        self.stamp + self.geometry.time_of_step(step)
    }

    /// The scan's one time everywhere past the device: when its first beam was taken (step
    /// `first_step`, 4.3 ms after `stamp` on the URG-04LX), ROS's stamp of a LaserScan.
    /// The poses recorded with a scan hold at this time.
    pub fn first_beam_stamp(&self) -> Timestamp {
        self.time_of_step(self.geometry.first_step)
    }

    /// The `stamp` (step 0) of a scan whose first beam was taken at `first_beam` with
    /// `geometry`: the inverse of [`Self::first_beam_stamp`].
    pub fn stamp_of_first_beam(first_beam: Timestamp, geometry: &ScanGeometry) -> Timestamp {
        first_beam.saturating_sub(geometry.time_of_step(geometry.first_step))
    }
}

/// A scanning laser range finder.
pub trait RangeFinder {
    /// The next complete scan whose sweep starts at or after this call; returns when the
    /// sweep has ended.
    fn scan(&mut self) -> Result<LaserScan, DeviceError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urg_04lx_geometry_matches_the_datasheet() {
        let g = ScanGeometry::URG_04LX;
        assert_eq!(g.beam_count(), 682);
        let first_rad = g.angle_rad(g.first_step);
        let last_rad = g.angle_rad(g.last_step);
        assert!((first_rad + 2.08621).abs() < 1e-5, "{first_rad}");
        assert!((last_rad - 2.09235).abs() < 1e-5, "{last_rad}");
        // 681 steps between the first and last beam centres; 682 beams of 0.3516 deg each
        // cover the 239.77 deg the datasheet quotes.
        let span_deg = (last_rad - first_rad).to_degrees();
        assert!((span_deg - 239.414).abs() < 0.001, "{span_deg}");
        let coverage_deg = g.beam_count() as f64 * 360.0 / f64::from(g.steps_per_turn);
        assert!((coverage_deg - 239.77).abs() < 0.01, "{coverage_deg}");
        let step_us = g.time_of_step(1).as_secs_f64() * 1e6;
        assert!((step_us - 97.66).abs() < 0.01, "{step_us}");
    }

    #[test]
    fn readings_below_the_minimum_are_error_codes() {
        let scan = LaserScan {
            stamp: Timestamp::ZERO,
            geometry: ScanGeometry::URG_04LX,
            ranges_mm: vec![0, 19, 20, 5600],
            device_stamp_ms: None,
        };
        let readings: Vec<RangeReading> = scan.beams().map(|(_, _, r)| r).collect();
        assert_eq!(readings[0], RangeReading::Error { code: 0 });
        assert_eq!(readings[1], RangeReading::Error { code: 19 });
        assert_eq!(readings[2], RangeReading::Distance { range_m: 0.02 });
        assert_eq!(readings[3], RangeReading::Distance { range_m: 5.6 });
    }
}
