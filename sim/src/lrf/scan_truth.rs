//! The ground truth of one emulated scan, recorded by the simulator for evaluation: where
//! the robot and the sensor were during the sweep. The host code never sees it.

use crawler_robot::time::Timestamp;
use nalgebra::Isometry3;

/// Where the robot and the sensor were when the mirror passed the first measurable step
/// (44, 4.3 ms after the stamp): the scan's time in every output (ROS's LaserScan stamp),
/// at which the robot's own estimate is recorded too.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanTruth {
    /// The scan's timestamp (step 0).
    pub stamp: Timestamp,
    /// When the first measurable step passed: the time the poses hold at.
    pub first_beam_time: Timestamp,
    /// base_link in the world then.
    pub world_from_base: Isometry3<f64>,
    /// The laser frame in the world then.
    pub world_from_laser: Isometry3<f64>,
}
