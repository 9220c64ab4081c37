//! How sharp a map is, without the truth: a well-registered map puts every scan's view of
//! a wall on the same plane, a misregistered one thickens or doubles it. Three scores over
//! the neighbourhoods of the map's points (the points within a radius): how far apart the
//! scans put the same surface (each scan's mean offset from the neighbourhood's plane, the
//! spread of those offsets), the mean plane variance (its smallest eigenvalue, given as an
//! RMS thickness), and the mean map entropy of Droeschel and Behnke (the differential
//! entropy of the neighbourhood's Gaussian, ½ ln |2πe Σ|, averaged). All are smaller for a
//! better map of the same scene.
//!
//! Only neighbourhoods that spread in two directions count: a single scan line on a wall
//! has no thickness to measure (its smallest eigenvalue is the line's own noise across
//! the sweep plane, whatever the registration did).

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::nearest::NearestPoints;
use super::scatter::{PrincipalAxes, centroid_and_covariance};
use crate::ConfigError;
use crate::cloud::CloudPoint;

/// Settings of [`MapScore::of`]. Every field has a default, stated on the field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapScoreConfig {
    /// Radius of a point's neighbourhood, m. Default 0.1: wide enough that a wall patch
    /// holds the lines of several scans (the corridor's scans are some 16 mm apart in
    /// height), narrow against the obstacles (0.25 m and more), and ten times the
    /// URG-04LX's range noise, so a patch's thickness is the registration's and not its
    /// curvature's.
    pub radius_m: f64,
    /// Fewest points (itself included) a neighbourhood needs to be scored. Default 10.
    pub min_neighbours: usize,
    /// Smallest second-largest standard deviation of a scored neighbourhood, as a fraction
    /// of the radius. Default 0.2: a flat disc has 0.5, a single scan line only its noise
    /// (a few mm, 0.04 of 0.1 m).
    pub min_spread_fraction: f64,
    /// Every how many points (in the map's order, so spread over every scan) a
    /// neighbourhood is centred; its neighbours are drawn from all points. Default 4: a
    /// neighbourhood of 0.1 m holds some hundred points, so centring one on each of them
    /// measures the same patches many times over (4 costs a quarter of 1 and ranks the
    /// corridor's maps as 1 does, see docs/mapping.md). At least 1.
    pub centre_stride: usize,
}

impl Default for MapScoreConfig {
    fn default() -> Self {
        Self {
            radius_m: 0.1,
            min_neighbours: 10,
            min_spread_fraction: 0.2,
            centre_stride: 4,
        }
    }
}

impl MapScoreConfig {
    /// Checks the settings: a radius > 0, at least 4 neighbours (a plane and its
    /// thickness), a spread fraction in (0, 1); the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_positive("radius_m", self.radius_m)?;
        if self.min_neighbours < 4 {
            return Err(ConfigError::new(
                "min_neighbours",
                self.min_neighbours,
                "at least 4",
            ));
        }
        if self.centre_stride == 0 {
            return Err(ConfigError::new("centre_stride", 0, "at least 1"));
        }
        if !(self.min_spread_fraction > 0.0 && self.min_spread_fraction < 1.0) {
            return Err(ConfigError::new(
                "min_spread_fraction",
                self.min_spread_fraction,
                "a fraction in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// A map's sharpness: smaller is better for maps of the same scene. `None` figures when no
/// neighbourhood could be scored (the default: nothing scored).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MapScore {
    /// Mean over the scored points of ½ ln |2πe Σ| (Σ the neighbourhood's covariance, m²),
    /// nats.
    pub mean_entropy_nats: Option<f64>,
    /// Square root of the mean smallest eigenvalue of Σ (the mean plane variance), mm: how
    /// thick the map's surfaces are, the range noise included.
    pub plane_rms_mm: Option<f64>,
    /// How far apart the scans put the same surface, mm: in each scored neighbourhood, each
    /// scan's mean offset from the neighbourhood's plane (over its points there, so the
    /// range noise averages out), their spread about their mean; the root of its mean over
    /// the neighbourhoods that hold at least two scans.
    #[serde(default)]
    pub scan_offset_rms_mm: Option<f64>,
    /// Neighbourhood centres scored.
    pub scored_points: usize,
    /// Points in the map (finite ones).
    pub points: usize,
}

/// Fewest points of one scan in a neighbourhood for its mean offset to count.
const MIN_SCAN_POINTS: usize = 3;

impl MapScore {
    /// The score of the map `points` (non-finite points are left out).
    pub fn of(points: &[CloudPoint], config: &MapScoreConfig) -> Self {
        let finite: Vec<&CloudPoint> = points
            .iter()
            .filter(|p| p.position_m.coords.iter().all(|c| c.is_finite()))
            .collect();
        let positions_m: Vec<Point3<f64>> = finite.iter().map(|p| p.position_m).collect();
        let empty = Self {
            points: finite.len(),
            ..Self::default()
        };
        let Some(tree) = (!positions_m.is_empty())
            .then(|| NearestPoints::new(&positions_m))
            .flatten()
        else {
            return empty;
        };
        let min_spread_m2 = (config.min_spread_fraction * config.radius_m).powi(2);
        let gaussian = 2.0 * std::f64::consts::PI * std::f64::consts::E;
        let (mut scored, mut entropy_sum, mut variance_sum) = (0_usize, 0.0, 0.0);
        let (mut offset_patches, mut offset_sum) = (0_usize, 0.0);
        for point_m in positions_m.iter().step_by(config.centre_stride.max(1)) {
            let indices = tree.within(point_m, config.radius_m);
            if indices.len() < config.min_neighbours {
                continue;
            }
            let neighbourhood = indices.iter().filter_map(|&i| positions_m.get(i));
            let Some((centroid, sigma)) = centroid_and_covariance(neighbourhood) else {
                continue;
            };
            let Some(PrincipalAxes { variances, axes }) = PrincipalAxes::of(sigma) else {
                continue;
            };
            let [smallest, middle, largest] = variances;
            if middle < min_spread_m2 || smallest <= 0.0 {
                continue;
            }
            let determinant = smallest * middle * largest;
            entropy_sum += 0.5 * (gaussian.powi(3) * determinant).ln();
            variance_sum += smallest;
            scored += 1;
            let normal = axes[0];
            if let Some(spread_m2) = scan_offset_spread_m2(
                indices
                    .iter()
                    .filter_map(|&i| Some((finite.get(i)?.scan_index, positions_m.get(i)?)))
                    .map(|(scan, p)| (scan, normal.dot(&(p.coords - centroid)))),
            ) {
                offset_sum += spread_m2;
                offset_patches += 1;
            }
        }
        if scored == 0 {
            return empty;
        }
        let n = scored as f64;
        Self {
            mean_entropy_nats: Some(entropy_sum / n),
            plane_rms_mm: Some((variance_sum / n).sqrt() * 1e3),
            scan_offset_rms_mm: (offset_patches > 0)
                .then(|| (offset_sum / offset_patches as f64).sqrt() * 1e3),
            scored_points: scored,
            points: finite.len(),
        }
    }
}

/// The spread (variance, m², weighted by points) of the scans' mean offsets, from `(scan,
/// offset)` pairs, over the scans with [`MIN_SCAN_POINTS`]; `None` with fewer than two.
fn scan_offset_spread_m2(offsets: impl Iterator<Item = (u32, f64)>) -> Option<f64> {
    let mut per_scan: Vec<(u32, f64, usize)> = Vec::new();
    for (scan, offset_m) in offsets {
        match per_scan.iter_mut().find(|(s, _, _)| *s == scan) {
            Some((_, sum, count)) => {
                *sum += offset_m;
                *count += 1;
            }
            None => per_scan.push((scan, offset_m, 1)),
        }
    }
    let means: Vec<(f64, f64)> = per_scan
        .into_iter()
        .filter(|&(_, _, count)| count >= MIN_SCAN_POINTS)
        .map(|(_, sum, count)| (sum / count as f64, count as f64))
        .collect();
    if means.len() < 2 {
        return None;
    }
    let weight: f64 = means.iter().map(|(_, w)| w).sum();
    let mean = means.iter().map(|(m, w)| m * w).sum::<f64>() / weight;
    Some(
        means
            .iter()
            .map(|(m, w)| w * (m - mean).powi(2))
            .sum::<f64>()
            / weight,
    )
}
