//! Settings of a reference-point measurement.

use super::RobustFitConfig;
use crate::ConfigError;

/// How [`measure_reference`](super::measure_reference) picks and fits the faces of a
/// reference feature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasureConfig {
    /// Half thickness of a face's region of interest about its nominal plane, m: covers the
    /// scanner noise and the map's error at the reference. Default 0.03. Finite, > 0.
    pub band_m: f64,
    /// Shrinks each face's rectangle on every side, m, so points near an edge shared with
    /// another face (or on a rounded edge) are not mixed in. Default 0.02. Finite, >= 0.
    pub edge_margin_m: f64,
    /// Only points within this distance of the nominal point are used, m: the faces are
    /// measured close to the corner they define. Default 0.6. Finite, > 0.
    pub radius_m: f64,
    /// Fewest points a face needs, selected and kept by the robust fit. Default 12.
    pub min_points_per_face: usize,
    /// Smallest accepted independence of the fitted normals: |det| of the three normals
    /// for a corner, |sin| of the angle between the two for an edge (1 for perpendicular
    /// faces). Default 0.1 (about 6 degrees from dependent). Finite, > 0.
    pub min_independence: f64,
    /// The robust plane fit of each face. Default [`RobustFitConfig::default`].
    pub fit: RobustFitConfig,
}

impl Default for MeasureConfig {
    fn default() -> Self {
        Self {
            band_m: 0.03,
            edge_margin_m: 0.02,
            radius_m: 0.6,
            min_points_per_face: 12,
            min_independence: 0.1,
            fit: RobustFitConfig::default(),
        }
    }
}

impl MeasureConfig {
    /// An error naming the first field out of range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_length("band_m", self.band_m, false)?;
        ConfigError::check_length("edge_margin_m", self.edge_margin_m, true)?;
        ConfigError::check_length("radius_m", self.radius_m, false)?;
        ConfigError::check_positive("min_independence", self.min_independence)?;
        self.fit.validate().map_err(|err| err.in_table("fit"))
    }
}
