//! The ground truth of one emulated scan, recorded by the simulator for evaluation: where
//! the robot and the sensor were during the sweep. The host code never sees it.

use crawler_robot::time::Timestamp;
use nalgebra::Isometry3;

/// Where the robot and the sensor were when the mirror passed the front step (384, the
/// middle of the measurable sweep, 37.5 ms after the stamp): the one pose that best
/// stands for a scan taken while moving, and the exact pose of a scan taken at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanTruth {
    /// The scan's timestamp (step 0).
    pub stamp: Timestamp,
    /// When the front step passed.
    pub front_time: Timestamp,
    /// base_link in the world then.
    pub world_from_base: Isometry3<f64>,
    /// The laser frame in the world then.
    pub world_from_laser: Isometry3<f64>,
}
