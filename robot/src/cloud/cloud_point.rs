//! One point of a cloud: where it is and which laser beam measured it.

use nalgebra::Point3;

/// One measured point in the robot's map frame, with the beam that measured it.
///
/// The scan index and step let a viewer colour the cloud by time or by beam angle, and let
/// an evaluation go back from a point to the scan that produced it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudPoint {
    /// Position in the map frame, m.
    pub position_m: Point3<f64>,
    /// Index of the scan (in acquisition order) the point comes from.
    pub scan_index: u32,
    /// Mirror step of the beam within that scan (see `ScanGeometry`).
    pub step: u16,
}

impl CloudPoint {
    /// The point at `position_m` (map frame, m), measured by beam `step` of scan `scan_index`.
    pub fn new(position_m: Point3<f64>, scan_index: u32, step: u16) -> Self {
        Self {
            position_m,
            scan_index,
            step,
        }
    }
}
