//! The range finder's noise as the registration expects it: each reading's own noise (the
//! repeatability, which averages away over many readings) and the bias the readings of one
//! surface share (the accuracy, which does not). Together they set each correspondence's
//! weight, the robust kernel's scale, and so the information a registration reports.

use serde::{Deserialize, Serialize};

/// Default: the URG-04LX's. Accuracy from the datasheet, +-10 mm up to 1 m and +-1 % of the
/// range beyond, taken as one standard deviation: `max(floor_m, fraction * r)`.
/// Repeatability 4 mm: the measured standard deviation of single readings of a UBG-04LX
/// (same optics and electronics) is 1.5-3.6 mm at normal incidence and 3.2-4.7 mm at
/// 80 deg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RangeNoise {
    /// Standard deviation of a single reading about its surface's mean, m; finite and
    /// >= 0. Default 0.004.
    pub repeatability_m: f64,
    /// Standard deviation of the bias shared by a surface's readings at short range, m;
    /// finite and > 0. Default 0.010.
    pub floor_m: f64,
    /// ... and as a fraction of the range beyond `floor_m / fraction`; finite and >= 0.
    /// Default 0.01.
    pub fraction: f64,
}

impl Default for RangeNoise {
    fn default() -> Self {
        Self {
            repeatability_m: 0.004,
            floor_m: 0.010,
            fraction: 0.01,
        }
    }
}

impl RangeNoise {
    /// The standard deviation of the shared bias at `range_m`, m.
    pub fn accuracy_m(&self, range_m: f64) -> f64 {
        self.floor_m.max(self.fraction * range_m)
    }
}
