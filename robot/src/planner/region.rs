//! The region of interest: the box, in the map frame, whose surfaces the robot is to
//! measure.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// An axis-aligned box in the map frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// The lowest corner (x, y, z), m.
    pub min_m: [f64; 3],
    /// The highest corner, m.
    pub max_m: [f64; 3],
}

impl Region {
    /// An error naming the first corner coordinate that is not finite or not below the
    /// other corner's.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for axis in 0..3 {
            let (low, high) = (self.min_m[axis], self.max_m[axis]);
            if !(low.is_finite() && high.is_finite() && low < high) {
                return Err(ConfigError::new(
                    format!("min_m[{axis}]"),
                    low,
                    format!("a finite coordinate below max_m[{axis}] ({high}), m"),
                ));
            }
        }
        Ok(())
    }

    /// `true` when `point` (map frame) lies inside the box.
    pub fn contains(&self, point: &nalgebra::Point3<f64>) -> bool {
        (0..3).all(|axis| (self.min_m[axis]..=self.max_m[axis]).contains(&point[axis]))
    }

    /// The box's edge lengths, m.
    pub fn size_m(&self) -> [f64; 3] {
        std::array::from_fn(|axis| self.max_m[axis] - self.min_m[axis])
    }
}
