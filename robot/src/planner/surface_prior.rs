//! What the planner expects of space it has not seen: how often a beam meets a surface, and
//! how surfaces stand (in the map frame, whose z is the vertical).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::measurement_quality::MeasurementQuality;

/// Azimuths a vertical surface's expected quality is averaged over.
const AZIMUTHS: usize = 12;

/// The prior on unseen surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfacePrior {
    /// How far a beam goes through unseen space, on average, before it meets a surface, m.
    /// Default 0.5 (a planner setting: the scale of the scenes it looks into, not a
    /// measured figure).
    pub mean_free_path_m: f64,
    /// The fraction of unseen surfaces that lie level (floors, treads, tops); the rest
    /// stand vertical (walls, risers, faces) at any azimuth. Default 0.5.
    pub level_fraction: f64,
    /// The chance that an unseen voxel beside a measured one holds a surface: surfaces run
    /// on past where a scan ended them (the near block's top past the strip a scan saw of
    /// it). Default 0.2 (a planner setting, not a measured figure: on the valley 0.5 made
    /// the first views too wary of the near block's edge, docs/planner.md).
    pub continuity_chance: f64,
}

impl Default for SurfacePrior {
    fn default() -> Self {
        Self {
            mean_free_path_m: 0.5,
            level_fraction: 0.5,
            continuity_chance: 0.2,
        }
    }
}

impl SurfacePrior {
    /// The chance that a beam meets a surface within one voxel of `voxel_m`.
    pub fn chance_in(&self, voxel_m: f64) -> f64 {
        1.0 - (-voxel_m / self.mean_free_path_m.max(1e-9)).exp()
    }

    /// The expected quality of a reading along the unit `direction` (map frame) meeting an
    /// unseen surface at `range_m`: a level surface's, and a vertical one's averaged over
    /// its azimuth, by their fractions.
    pub fn expected_quality(
        &self,
        quality: &MeasurementQuality,
        range_m: f64,
        direction: &Vector3<f64>,
    ) -> f64 {
        let level = quality.of(
            range_m,
            direction.z.abs().clamp(0.0, 1.0).acos().to_degrees(),
        );
        let horizontal = direction.xy().norm().clamp(0.0, 1.0);
        let vertical = (0..AZIMUTHS)
            .map(|index| {
                let relative = std::f64::consts::PI * (index as f64 + 0.5) / AZIMUTHS as f64;
                let cos = (horizontal * relative.cos()).abs();
                quality.of(range_m, cos.acos().to_degrees())
            })
            .sum::<f64>()
            / AZIMUTHS as f64;
        self.level_fraction * level + (1.0 - self.level_fraction) * vertical
    }
}
