//! The correspondence distance over the iterations: constant, or shrinking from a wide
//! capture range to a tight gate.

use serde::{Deserialize, Serialize};

/// How far a correspondence may reach, iteration by iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DistanceSchedule {
    /// [`IcpConfig::max_correspondence_distance_m`](super::IcpConfig) in every iteration.
    Constant,
    /// Starts at [`IcpConfig::max_correspondence_distance_m`](super::IcpConfig) and is
    /// multiplied by `factor` after each iteration, down to `floor_m`: a wide capture range
    /// first, then a tight gate that leaves the outliers out. The ICP is converged only
    /// once the floor is reached. The default, with factor 0.7 and floor 0.05 m (reached
    /// after 5 iterations from 0.3 m; a few times the range noise of the URG-04LX).
    Geometric {
        /// Per-iteration factor, in (0, 1].
        factor: f64,
        /// Smallest distance, m; in (0, max_correspondence_distance_m].
        floor_m: f64,
    },
}

impl Default for DistanceSchedule {
    fn default() -> Self {
        Self::Geometric {
            factor: 0.7,
            floor_m: 0.05,
        }
    }
}

impl DistanceSchedule {
    /// The correspondence distance in iteration `iteration` (0-based), m, for a schedule
    /// that starts at `start_m`.
    pub fn distance_m(&self, start_m: f64, iteration: usize) -> f64 {
        match *self {
            Self::Constant => start_m,
            Self::Geometric { factor, floor_m } => {
                let exponent = i32::try_from(iteration).unwrap_or(i32::MAX);
                (start_m * factor.powi(exponent)).max(floor_m)
            }
        }
    }

    /// The distance the schedule ends at, m.
    pub fn final_distance_m(&self, start_m: f64) -> f64 {
        match *self {
            Self::Constant => start_m,
            Self::Geometric { floor_m, .. } => floor_m,
        }
    }
}
