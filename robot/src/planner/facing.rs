//! Facing a given point: the paper's remedy for its worst reference point ("this error could
//! be improved if the location of the sensor so that it can face to the right position to
//! the point", sec. VII). A point the user names (on a face whose normal they may give) is
//! worth a weight of measured surfaces for how well a reading measures it; the planner adds
//! the poses whose scan plane passes through it, and sweeps whose every scan faces it.

use std::ops::ControlFlow;

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use super::coverage_map::{CoverageMap, VoxelState, incidence_deg};
use super::view_gain::{MIN_QUALITY_GAIN, PlanarView};
use crate::ConfigError;
use crate::kinematics::PlanarPose;

fn default_weight() -> f64 {
    100.0
}

/// A point to be read as well as the arm can (`[[planner.facing]]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FacingPoint {
    /// Where it is, in the map frame (as the region), m.
    pub point_m: [f64; 3],
    /// The normal of the face it lies on, map frame, when known (a corner's point on one
    /// of its faces); without it, the normal the map fits to its measured voxels there.
    #[serde(default)]
    pub normal: Option<[f64; 3]>,
    /// What reading it at full quality is worth, measured surfaces. Default 100: a
    /// reading 0.05 better (about 60 against 68 deg of incidence at 0.6 m) is then worth
    /// 5, more than a scan's time at the default threshold.
    #[serde(default = "default_weight")]
    pub weight: f64,
}

impl FacingPoint {
    /// Checks every value; the error names the field as the scenario writes it, with the
    /// entry's index.
    pub fn validate(&self, index: usize) -> Result<(), ConfigError> {
        let field = |name: &str| format!("planner.facing[{index}].{name}");
        if let Some(bad) = self.point_m.iter().find(|v| !v.is_finite()) {
            return Err(ConfigError::new(field("point_m"), bad, "finite"));
        }
        if let Some(normal) = self.normal {
            let norm = Vector3::from(normal).norm();
            if !(norm.is_finite() && norm > 1e-9) {
                return Err(ConfigError::new(
                    field("normal"),
                    format!("{normal:?}"),
                    "a non-zero finite vector",
                ));
            }
        }
        ConfigError::check_non_negative(&field("weight"), self.weight)
    }

    /// The point, map frame.
    pub fn point(&self) -> Point3<f64> {
        Point3::from(self.point_m)
    }

    /// The face's normal as given, map frame.
    fn given_normal(&self) -> Option<Unit<Vector3<f64>>> {
        self.normal
            .map(|normal| Unit::new_normalize(Vector3::from(normal)))
    }

    /// The pose at scan origin (`x_m`, `z_m`) in base_link whose scan plane passes through
    /// the point, nose towards it; `None` where the origin is on the point's vertical.
    pub fn pose_from(
        &self,
        x_m: f64,
        z_m: f64,
        map_from_base: &Isometry3<f64>,
    ) -> Option<PlanarPose> {
        let in_base = map_from_base.inverse() * self.point();
        let (dx, dz) = (in_base.x - x_m, in_base.z - z_m);
        (dx.hypot(dz) > 1e-6).then(|| PlanarPose::new(x_m, z_m, (-dz).atan2(dx)))
    }
}

/// The poses facing each of `points` from each scan origin of `targets` (base_link),
/// besides the targets themselves: the planner's candidates to read the points well.
pub fn facing_poses(
    points: &[FacingPoint],
    targets: &[PlanarPose],
    map_from_base: &Isometry3<f64>,
) -> Vec<PlanarPose> {
    let mut origins: Vec<(f64, f64)> = targets
        .iter()
        .map(|target| (target.x_m, target.z_m))
        .collect();
    origins.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    origins.dedup();
    points
        .iter()
        .flat_map(|point| {
            origins
                .iter()
                .filter_map(|&(x_m, z_m)| point.pose_from(x_m, z_m, map_from_base))
        })
        .collect()
}

/// What one reading of a facing point from a view is expected to be: the chance its beam
/// gets there past unseen surfaces, and the reading's quality.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FacingReading {
    reaches: f64,
    quality: f64,
}

impl CoverageMap {
    /// How well `point` is read now: the best reading among the measured voxels within
    /// one of its own (a reading shortened by its bias, or the face a little off the
    /// voxel's centre, lands beside it), judged with the face's normal where it is given;
    /// 0 where none is measured or the point is outside the map.
    pub fn facing_quality(&self, point: &FacingPoint) -> f64 {
        let Some(voxel) = self.grid().voxel_of(&point.point()) else {
            return 0.0;
        };
        let normal = point.given_normal();
        self.grid()
            .neighbours(voxel, 1)
            .filter_map(|near| match (self.cell(near), normal) {
                ((VoxelState::Measured, _), Some(normal)) => {
                    let (range_m, direction) = self.best_reading(near);
                    Some(
                        self.quality_model()
                            .of(range_m, incidence_deg(&direction, &normal)),
                    )
                }
                ((VoxelState::Measured, quality), None) => Some(quality),
                _ => None,
            })
            .fold(0.0, f64::max)
    }

    /// What reading `points` as they are read now is worth, measured surfaces.
    pub fn facing_value(&self, points: &[FacingPoint]) -> f64 {
        points
            .iter()
            .map(|point| point.weight * self.facing_quality(point))
            .sum()
    }

    /// Each of `views`' expected gain on `points`, taken one after another: a point's
    /// weight times how much better than its best reading so far (the map's, then the
    /// earlier views') a view is expected to read it, where that is more than the margin
    /// of the estimate, times the chance its beam gets there.
    pub fn facing_gains(&self, views: &[PlanarView], points: &[FacingPoint]) -> Vec<f64> {
        let mut gains = vec![0.0; views.len()];
        for point in points {
            let mut best = self.facing_quality(point);
            for (gain, view) in gains.iter_mut().zip(views) {
                let Some(reading) = self.facing_reading(view, point) else {
                    continue;
                };
                let better = reading.quality - best;
                if better > MIN_QUALITY_GAIN {
                    *gain += point.weight * reading.reaches * better;
                    best = reading.quality;
                }
            }
        }
        gains
    }

    /// Whether `view`'s scan plane passes through `point` (within half a voxel) inside
    /// the device's field and range.
    pub fn faces(&self, view: &PlanarView, point: &FacingPoint) -> bool {
        self.facing_beam(view, point).is_some()
    }

    /// The beam of `view` that meets `point`: its origin, unit direction and range (map
    /// frame), if the point is in the scan plane, field and range.
    fn facing_beam(
        &self,
        view: &PlanarView,
        point: &FacingPoint,
    ) -> Option<(Point3<f64>, Vector3<f64>, f64)> {
        let target = point.point();
        let in_laser = view.map_from_laser.inverse() * target;
        if in_laser.z.abs() > 0.5 * self.voxel_m() {
            return None;
        }
        let geometry = &view.geometry;
        let angle_rad = in_laser.y.atan2(in_laser.x);
        let (first, last) = (
            geometry.angle_rad(geometry.first_step),
            geometry.angle_rad(geometry.last_step),
        );
        let range_m = in_laser.coords.norm();
        let in_field = (first.min(last)..=first.max(last)).contains(&angle_rad);
        let in_range = range_m >= f64::from(geometry.min_range_mm) * 1e-3
            && range_m <= f64::from(geometry.max_range_mm) * 1e-3;
        if !(in_field && in_range) {
            return None;
        }
        let origin = view.map_from_laser * Point3::origin();
        Some((origin, (target - origin) / range_m, range_m))
    }

    /// The reading of `point` from `view`, walked through the map: stopped by a measured
    /// voxel before it comes within one voxel of the point's own, past unseen ones by the surface prior's chance; its
    /// quality with the face's normal (given, or the map's, or the prior's orientations).
    fn facing_reading(&self, view: &PlanarView, point: &FacingPoint) -> Option<FacingReading> {
        let (origin, direction, range_m) = self.facing_beam(view, point)?;
        let target_voxel = self.grid().voxel_of(&point.point())?;
        let mut reaches = 1.0;
        let mut arrived = false;
        self.grid()
            .walk(&origin, &direction, range_m + self.voxel_m(), |voxel, _| {
                let beside = voxel
                    .iter()
                    .zip(&target_voxel)
                    .all(|(a, b)| a.abs_diff(*b) <= 1);
                if beside {
                    arrived = true;
                    return ControlFlow::Break(());
                }
                self.pass_through(voxel, &mut reaches)
            });
        if !arrived {
            return None;
        }
        let quality = match (point.given_normal(), self.cell(target_voxel).0) {
            (Some(normal), _) => self
                .quality_model()
                .of(range_m, incidence_deg(&direction, &normal)),
            (None, VoxelState::Measured) => self.quality_along(target_voxel, range_m, &direction),
            (None, _) => {
                self.surface_prior()
                    .expected_quality(self.quality_model(), range_m, &direction)
            }
        };
        Some(FacingReading { reaches, quality })
    }
}
