//! A point cloud: the points of many scans, in the map frame.

use nalgebra::Point3;

use super::CloudPoint;

/// Points in the robot's map frame, in the order they were added (acquisition order).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// The points, in acquisition order.
    pub points: Vec<CloudPoint>,
}

impl PointCloud {
    /// An empty cloud.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the cloud has no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Appends one point.
    pub fn push(&mut self, point: CloudPoint) {
        self.points.push(point);
    }

    /// The points, in acquisition order, as a slice.
    pub fn points(&self) -> &[CloudPoint] {
        &self.points
    }

    /// The points, in acquisition order.
    pub fn iter(&self) -> std::slice::Iter<'_, CloudPoint> {
        self.points.iter()
    }

    /// The positions alone (map frame, m), for the evaluation functions that take plain
    /// points.
    pub fn positions_m(&self) -> Vec<Point3<f64>> {
        self.points.iter().map(|point| point.position_m).collect()
    }
}

impl Extend<CloudPoint> for PointCloud {
    fn extend<I: IntoIterator<Item = CloudPoint>>(&mut self, points: I) {
        self.points.extend(points);
    }
}

impl FromIterator<CloudPoint> for PointCloud {
    fn from_iter<I: IntoIterator<Item = CloudPoint>>(points: I) -> Self {
        Self {
            points: points.into_iter().collect(),
        }
    }
}

impl IntoIterator for PointCloud {
    type Item = CloudPoint;
    type IntoIter = std::vec::IntoIter<CloudPoint>;

    fn into_iter(self) -> Self::IntoIter {
        self.points.into_iter()
    }
}

impl<'a> IntoIterator for &'a PointCloud {
    type Item = &'a CloudPoint;
    type IntoIter = std::slice::Iter<'a, CloudPoint>;

    fn into_iter(self) -> Self::IntoIter {
        self.points.iter()
    }
}
