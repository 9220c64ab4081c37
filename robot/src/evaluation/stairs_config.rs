//! Settings of a stairs measurement.

use super::RobustFitConfig;
use crate::ConfigError;

/// How [`measure_stairs`](super::measure_stairs) picks and fits treads and risers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StairsConfig {
    /// Half thickness of a face's region of interest about its nominal plane, m. Keep it
    /// below the rise and the run, or a tread picks up the next tread. Default 0.03.
    /// Finite, > 0.
    pub band_m: f64,
    /// Shrinks each face's rectangle on every side, m, keeping the nosing and the inner
    /// corner (where tread and riser meet) out of both. Default 0.02. Finite, >= 0.
    pub edge_margin_m: f64,
    /// Fewest points a face needs, selected and kept by the robust fit. Default 12.
    pub min_points_per_face: usize,
    /// The robust plane fit of each face. Default [`RobustFitConfig::default`].
    pub fit: RobustFitConfig,
    /// Measure along the faces' declared normals, never fitted ones: for a cloud of level
    /// scans (a vertical sweep), whose lines all run along the risers and so can never
    /// fix a riser's or a tread's orientation. Default false.
    pub declared_directions: bool,
}

impl Default for StairsConfig {
    fn default() -> Self {
        Self {
            band_m: 0.03,
            edge_margin_m: 0.02,
            min_points_per_face: 12,
            fit: RobustFitConfig::default(),
            declared_directions: false,
        }
    }
}

impl StairsConfig {
    /// An error naming the first field out of range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_length("band_m", self.band_m, false)?;
        ConfigError::check_length("edge_margin_m", self.edge_margin_m, true)?;
        self.fit.validate().map_err(|err| err.in_table("fit"))
    }
}
