//! How well one reading measures a surface, from its range and incidence: the planner's
//! sensor model, which prefers views that measure well to views that merely see.

use serde::{Deserialize, Serialize};

use crate::mapping::RangeNoise;

/// Incidence angles of [`MeasurementQuality::incidence_bias_m`], deg.
const INCIDENCE_DEG: [f64; 5] = [0.0, 20.0, 40.0, 60.0, 80.0];
/// The size of the range shortening at those angles against a normal reading, m: the
/// mean over 0.25..1.0 m of the readings of a UBG-04LX (the URG-04LX's sibling, same optics
/// and ranging) at each angle minus those at 0 deg, from the measured table of
/// `MontielAbello/ObserverProject` (`noiserange.mat`, 1200 scans a cell).
const INCIDENCE_BIAS_M: [f64; 5] = [0.0, 0.0103, 0.0139, 0.0223, 0.0309];

/// A reading's quality in (0, 1]: the accuracy of a normal reading at close range over the
/// expected error of this one (the range's accuracy and the incidence's bias together), 0
/// where no return is to be expected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasurementQuality {
    /// The range's accuracy.
    pub noise: RangeNoise,
    /// No return beyond this range at more than `no_return_incidence_deg`, m. Default 0.8:
    /// the same project's model of that sensor drops such returns.
    pub no_return_range_m: f64,
    /// ..., deg. Default 75.
    pub no_return_incidence_deg: f64,
    /// The sensor's range, m. Default 5.6 (the URG-04LX's 4 m guaranteed, 5.6 m measured).
    pub max_range_m: f64,
}

impl Default for MeasurementQuality {
    fn default() -> Self {
        Self {
            noise: RangeNoise::default(),
            no_return_range_m: 0.8,
            no_return_incidence_deg: 75.0,
            max_range_m: 5.6,
        }
    }
}

impl MeasurementQuality {
    /// The range shortening a reading at `incidence_deg` shows, m (linear between the
    /// measured angles, the last beyond them).
    pub fn incidence_bias_m(&self, incidence_deg: f64) -> f64 {
        let angle = incidence_deg.abs().min(INCIDENCE_DEG[4]);
        let upper = INCIDENCE_DEG
            .iter()
            .position(|&at| at >= angle)
            .unwrap_or(4)
            .max(1);
        let (a, b) = (INCIDENCE_DEG[upper - 1], INCIDENCE_DEG[upper]);
        let r = (angle - a) / (b - a);
        INCIDENCE_BIAS_M[upper - 1] + r * (INCIDENCE_BIAS_M[upper] - INCIDENCE_BIAS_M[upper - 1])
    }

    /// The quality of a reading at `range_m` meeting its surface at `incidence_deg` from
    /// the normal.
    pub fn of(&self, range_m: f64, incidence_deg: f64) -> f64 {
        if !(range_m.is_finite() && incidence_deg.is_finite())
            || range_m > self.max_range_m
            || incidence_deg.abs() >= 90.0
            || (range_m > self.no_return_range_m
                && incidence_deg.abs() > self.no_return_incidence_deg)
        {
            return 0.0;
        }
        let accuracy_m = self.noise.accuracy_m(range_m);
        let bias_m = self.incidence_bias_m(incidence_deg);
        self.noise.floor_m / accuracy_m.hypot(bias_m)
    }
}
