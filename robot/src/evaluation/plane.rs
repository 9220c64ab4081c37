//! An oriented plane in the map frame.

use nalgebra::{Point3, Unit, Vector3};

/// The plane `normal · p = offset_m` (map frame), with an orientation: points on the side
/// the normal points to have a positive [`distance_m`](Self::distance_m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal, map frame.
    pub normal: Unit<Vector3<f64>>,
    /// Signed distance of the plane from the map origin along `normal`, m.
    pub offset_m: f64,
}

impl Plane {
    /// The plane through `point_m` (map frame, m) with `normal`.
    pub fn through(point_m: &Point3<f64>, normal: Unit<Vector3<f64>>) -> Self {
        Self {
            normal,
            offset_m: normal.dot(&point_m.coords),
        }
    }

    /// Signed distance of `point_m` from the plane, positive on the normal's side, m.
    pub fn distance_m(&self, point_m: &Point3<f64>) -> f64 {
        self.normal.dot(&point_m.coords) - self.offset_m
    }

    /// The foot of the perpendicular from `point_m` onto the plane, m.
    pub fn project_m(&self, point_m: &Point3<f64>) -> Point3<f64> {
        point_m - self.normal.into_inner() * self.distance_m(point_m)
    }

    /// The same plane with the opposite orientation.
    pub fn flipped(&self) -> Self {
        Self {
            normal: -self.normal,
            offset_m: -self.offset_m,
        }
    }

    /// The same plane, oriented so that its normal makes an acute angle with `direction`
    /// (a fitted plane's sign is arbitrary; this gives it the one a face declares).
    pub fn oriented_like(&self, direction: &Vector3<f64>) -> Self {
        if self.normal.dot(direction) < 0.0 {
            self.flipped()
        } else {
            *self
        }
    }
}
