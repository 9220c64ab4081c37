//! Placing the scans of a run, one after the other.

use nalgebra::{Isometry3, Point3};
use serde::Serialize;

use super::{MapperConfig, MappingMethod};
use crate::cloud::{CloudPoint, PointCloud};
use crate::devices::RangeReading;
use crate::mapping::{
    Bracket, Dof, ModelScan, PlacedScan, choose_bracket, nearest_height, register_icp,
};
use crate::sensing::RecordedScan;

/// Which earlier scans a registration used as its model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ModelUsed {
    /// One earlier scan, as it was placed.
    Nearest { scan: u32 },
    /// The interpolated model between two earlier scans, with the ratio of eq. (3).
    Interpolated { lower: u32, upper: u32, r: f64 },
    /// No earlier scan brackets the height: the nearest-height one, as the fallback.
    NoBracket { scan: u32 },
}

/// What became of one scan.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ScanOutcome {
    /// Placed by odometry alone (the method, or the first scan, which starts the map).
    Odometry,
    /// Registered, and the correction accepted.
    Registered {
        model: ModelUsed,
        iterations: usize,
        rms_m: f64,
        inlier_ratio: f64,
        correction_m: f64,
        correction_deg: f64,
    },
    /// The registration failed or diverged (past the mapper's bounds): the odometry pose is
    /// kept.
    Rejected { reason: String },
}

/// One scan as placed.
#[derive(Debug, Clone, PartialEq)]
pub struct MappedScan {
    /// The scan's index in the run.
    pub index: u32,
    /// base_link in the map frame, as placed.
    pub map_from_base: Isometry3<f64>,
    /// The laser in the map frame, as placed.
    pub map_from_laser: Isometry3<f64>,
    /// How it was placed.
    pub outcome: ScanOutcome,
}

/// A mapped run: every scan's placement and the map.
#[derive(Debug, Clone)]
pub struct MapResult {
    /// The method.
    pub method: MappingMethod,
    /// Every scan, in order.
    pub scans: Vec<MappedScan>,
    /// All scans' points at their placed poses, map frame.
    pub cloud: PointCloud,
}

impl MapResult {
    /// Scans whose registration was rejected (odometry pose kept).
    pub fn rejected_scans(&self) -> usize {
        self.count(|o| matches!(o, ScanOutcome::Rejected { .. }))
    }

    /// Scans whose registration was accepted.
    pub fn registered_scans(&self) -> usize {
        self.count(|o| matches!(o, ScanOutcome::Registered { .. }))
    }

    fn count(&self, keep: impl Fn(&ScanOutcome) -> bool) -> usize {
        self.scans.iter().filter(|s| keep(&s.outcome)).count()
    }
}

/// Places `scans` (their `map_from_base` is the odometry pose) by `method`.
///
/// The correction of the latest accepted registration is carried forward: each scan's
/// prior is its odometry pose moved by it, so odometry drift is corrected once and not
/// re-accumulated. A registration is accepted if it converged, its RMS is within
/// `max_rms_m`, and it moves the prior by at most `max_jump_m` and `max_jump_deg`;
/// otherwise the scan keeps its prior and is counted as rejected.
pub fn map_scans(
    scans: &[RecordedScan],
    method: MappingMethod,
    config: &MapperConfig,
) -> MapResult {
    let mut placed: Vec<PlacedScan> = Vec::with_capacity(scans.len());
    let mut result = MapResult {
        method,
        scans: Vec::with_capacity(scans.len()),
        cloud: PointCloud::new(),
    };
    let mut map_from_odometry = Isometry3::identity();
    for scan in scans {
        let prior_base = map_from_odometry * scan.map_from_base;
        let prior_laser = prior_base * scan.base_from_laser;
        let points_in_laser: Vec<(u16, Point3<f64>)> = laser_points(scan);
        let height_m = prior_laser.translation.z;
        let model = match method {
            MappingMethod::Odometry => None,
            _ if placed.is_empty() => None,
            MappingMethod::IcpNearest => nearest_model(&placed, height_m)
                .map(|(index, points)| (ModelUsed::Nearest { scan: index as u32 }, points)),
            MappingMethod::IcpInterpolated => interpolated_model(&placed, height_m),
        };
        let (outcome, correction) = match model {
            None => (ScanOutcome::Odometry, Isometry3::identity()),
            Some((model_used, model_points)) => {
                let source: Vec<Point3<f64>> = points_in_laser
                    .iter()
                    .map(|(_, p)| prior_laser * p)
                    .collect();
                register(&source, &model_points, model_used, config)
            }
        };
        let map_from_base = correction * prior_base;
        let map_from_laser = correction * prior_laser;
        if matches!(outcome, ScanOutcome::Registered { .. }) {
            map_from_odometry = map_from_base * scan.map_from_base.inverse();
        }
        result.cloud.extend(
            points_in_laser
                .iter()
                .map(|(step, p)| CloudPoint::new(map_from_laser * p, scan.index, *step)),
        );
        placed.push(PlacedScan {
            world_from_base: map_from_base,
            base_from_laser: scan.base_from_laser,
            height_m,
            points_in_laser_m: points_in_laser.into_iter().map(|(_, p)| p).collect(),
        });
        result.scans.push(MappedScan {
            index: scan.index,
            map_from_base,
            map_from_laser,
            outcome,
        });
    }
    result
}

/// The scan's valid beams as points in the laser frame, with their steps.
fn laser_points(scan: &RecordedScan) -> Vec<(u16, Point3<f64>)> {
    scan.scan
        .beams()
        .filter_map(|(step, angle, reading)| match reading {
            RangeReading::Distance { range_m } => Some((
                step,
                Point3::new(range_m * angle.cos(), range_m * angle.sin(), 0.0),
            )),
            RangeReading::Error { .. } => None,
        })
        .collect()
}

fn heights(placed: &[PlacedScan]) -> Vec<f64> {
    placed.iter().map(|p| p.height_m).collect()
}

fn nearest_model(placed: &[PlacedScan], height_m: f64) -> Option<(usize, Vec<Point3<f64>>)> {
    let index = nearest_height(&heights(placed), height_m).ok().flatten()?;
    Some((index, placed[index].points_in_world_m()))
}

fn interpolated_model(
    placed: &[PlacedScan],
    height_m: f64,
) -> Option<(ModelUsed, Vec<Point3<f64>>)> {
    match choose_bracket(&heights(placed), height_m).ok()? {
        Bracket::Interpolated { lower, upper, .. } => {
            let model = ModelScan::interpolate(&placed[lower], &placed[upper], height_m).ok()?;
            Some((
                ModelUsed::Interpolated {
                    lower: lower as u32,
                    upper: upper as u32,
                    r: model.r,
                },
                model.points_in_world_m,
            ))
        }
        Bracket::NoBracket { nearest } => Some((
            ModelUsed::NoBracket {
                scan: nearest as u32,
            },
            placed[nearest].points_in_world_m(),
        )),
        Bracket::Empty => None,
    }
}

/// `points` moved onto the plane z = 0.
fn level(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    points.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect()
}

/// Registers `source` (the scan at its prior, map frame) onto `model`; the correction to
/// apply to the prior, identity if rejected.
fn register(
    source: &[Point3<f64>],
    model: &[Point3<f64>],
    model_used: ModelUsed,
    config: &MapperConfig,
) -> (ScanOutcome, Isometry3<f64>) {
    let rejected = |reason: String| (ScanOutcome::Rejected { reason }, Isometry3::identity());
    // A levelled planar registration (x, y, yaw) matches the scans as 2-d shapes: a model
    // taken at another height pairs with the scan by its outline, not by the height gap.
    let (source, model) = match config.icp.dof {
        Dof::Planar if config.level_scans => (level(source), level(model)),
        Dof::Planar | Dof::Full6 => (source.to_vec(), model.to_vec()),
    };
    let result = match register_icp(&source, &model, &Isometry3::identity(), &config.icp) {
        Ok(result) => result,
        Err(err) => return rejected(format!("registration failed: {err}")),
    };
    let correction = result.target_from_source;
    let correction_m = correction.translation.vector.norm();
    let correction_deg = correction.rotation.angle().to_degrees();
    if !result.converged {
        return rejected(format!(
            "did not converge in {} iterations",
            result.iterations
        ));
    }
    if result.inlier_ratio < config.min_inlier_ratio {
        return rejected(format!(
            "only {:.0} % of the scan's points matched the model (at least {:.0} % needed)",
            result.inlier_ratio * 100.0,
            config.min_inlier_ratio * 100.0
        ));
    }
    if result.rms_m > config.max_rms_m {
        return rejected(format!(
            "RMS {:.1} mm exceeds {:.1} mm",
            result.rms_m * 1e3,
            config.max_rms_m * 1e3
        ));
    }
    if correction_m > config.max_jump_m || correction_deg > config.max_jump_deg {
        return rejected(format!(
            "the correction ({:.0} mm, {:.1} deg) exceeds {:.0} mm / {:.1} deg",
            correction_m * 1e3,
            correction_deg,
            config.max_jump_m * 1e3,
            config.max_jump_deg
        ));
    }
    (
        ScanOutcome::Registered {
            model: model_used,
            iterations: result.iterations,
            rms_m: result.rms_m,
            inlier_ratio: result.inlier_ratio,
            correction_m,
            correction_deg,
        },
        correction,
    )
}
