//! A sensing run evaluated: the cloud by eq. (1) from the scan lines, each reference point
//! and the stairs measured against the truth the lines carry.

use crawler_robot::cloud::PointCloud;
use crawler_robot::sensing::{ScanTarget, scan_points};
use crawler_sim::SceneDistance;
use crawler_sim::scenario::Scenario;
use std::collections::HashMap;

use nalgebra::{Isometry3, Point3, Vector3};

use super::metrics::{percentile, rms};
use super::references::{Origin, Origins};
use super::{evaluate_references, evaluate_stairs};
use crate::error::Result;
use crate::formats::report::{SensingReport, Summary, SurfaceError};
use crate::formats::{RunHeader, ScanLine};
use crate::truth::{MapTruth, nominal_start};

/// The cloud and the report of a sensing run.
#[derive(Debug, Clone)]
pub struct SensingEvaluation {
    /// Every valid beam by eq. (1), map frame.
    pub cloud: PointCloud,
    /// What it measured.
    pub report: SensingReport,
}

/// Builds the cloud from `lines` by eq. (1) and evaluates it against the ground truth the
/// lines carry. Lines without truth (the real robot, or the virtual hardware without a
/// truth log) are evaluated as if the robot stood where the scenario places it: its
/// nominal start pose stands in for the true one. `header` describes the run; its scan
/// and point counts are filled in here.
pub fn evaluate_sensing(
    scenario: &Scenario,
    lines: &[ScanLine],
    mut header: RunHeader,
) -> Result<SensingEvaluation> {
    let nominal = nominal_start(scenario);
    let world_from_nominal_map = MapTruth::from_start(&nominal).world_from_map;
    let mut cloud = PointCloud::new();
    // The stairs are measured from each kind of sweep on its own.
    let (mut vertical_cloud, mut tilt_cloud) = (PointCloud::new(), PointCloud::new());
    let mut error_beams = 0;
    let mut measured_origins = Vector3::zeros();
    let mut true_origins = Vector3::zeros();
    let mut truth_start = None;
    let mut map_from_base_start = None;
    let mut scan_origins_m = HashMap::new();
    for line in lines {
        let scan = line.to_recorded()?;
        map_from_base_start.get_or_insert(scan.map_from_base);
        let (points, stats) = scan_points(&scan, &scan.map_from_base);
        match scan.target {
            ScanTarget::Height { .. } => vertical_cloud.extend(points.iter().copied()),
            ScanTarget::Pitch { .. } | ScanTarget::Rig { .. } | ScanTarget::View { .. } => {
                tilt_cloud.extend(points.iter().copied())
            }
        }
        cloud.extend(points);
        error_beams += stats.error_codes;
        measured_origins += scan.map_from_laser().translation.vector;
        scan_origins_m.insert(
            scan.index,
            Point3::from(scan.map_from_laser().translation.vector),
        );
        match line.truth {
            Some(truth) => {
                truth_start.get_or_insert(truth.world_from_base.to_isometry());
                true_origins += truth.world_from_laser.to_isometry().translation.vector;
            }
            None => {
                truth_start.get_or_insert(nominal);
                true_origins += (world_from_nominal_map * scan.map_from_laser())
                    .translation
                    .vector;
            }
        }
    }
    let count = lines.len().max(1) as f64;
    let measured_origin = Point3::from(measured_origins / count);
    let true_origin = Point3::from(true_origins / count);
    let world_from_base = truth_start.unwrap_or_else(Isometry3::identity);
    let truth = MapTruth::from_start(&world_from_base);
    let sensor = Origin {
        true_world: true_origin,
        measured_map: measured_origin,
    };
    let table = match &scenario.distance_origin {
        Some(origin) => {
            let in_base = Point3::from(origin.in_base_m);
            Origin {
                true_world: world_from_base * in_base,
                measured_map: map_from_base_start.unwrap_or_else(Isometry3::identity) * in_base,
            }
        }
        None => sensor,
    };
    let (reference_points, excluded) = evaluate_references(
        scenario,
        &truth,
        &cloud,
        &scan_origins_m,
        &Origins { table, sensor },
    )?;
    // The paper's stairs are its vertical sweep's; a tilt sweep beside it is its own result.
    let both_kinds = !vertical_cloud.is_empty() && !tilt_cloud.is_empty();
    let stairs = scenario
        .stairs
        .as_ref()
        .map(|spec| {
            let from = if both_kinds { &vertical_cloud } else { &cloud };
            evaluate_stairs(scenario, spec, &truth, from, &scan_origins_m, both_kinds)
        })
        .transpose()?;
    let stairs_tilt_sweep = match (&scenario.stairs, both_kinds) {
        (Some(spec), true) => Some(evaluate_stairs(
            scenario,
            spec,
            &truth,
            &tilt_cloud,
            &scan_origins_m,
            false,
        )?),
        _ => None,
    };
    header.scans = lines.len();
    header.points = cloud.len();
    let report = SensingReport {
        header,
        error_beams,
        distance_origin_in_base_m: scenario.distance_origin.map(|o| o.in_base_m),
        summary: Summary::new(&reference_points, excluded.len()),
        reference_points,
        excluded_reference_points: excluded,
        stairs,
        stairs_tilt_sweep,
        surface_error: surface_error(scenario, &truth, &cloud),
    };
    Ok(SensingEvaluation { cloud, report })
}

/// How far the cloud's points (map frame) lie from the scene's surfaces, the map put into
/// the world by `truth`.
fn surface_error(
    scenario: &Scenario,
    truth: &MapTruth,
    cloud: &PointCloud,
) -> Option<SurfaceError> {
    if cloud.is_empty() {
        return None;
    }
    let surfaces = SceneDistance::from_scene(&scenario.scene);
    let distances_m: Vec<f64> = cloud
        .iter()
        .map(|p| surfaces.distance_to_surface_m(&(truth.world_from_map * p.position_m)))
        .collect();
    let within = distances_m.iter().filter(|d| **d <= 0.01).count();
    Some(SurfaceError {
        points: distances_m.len(),
        rms_mm: rms(&distances_m) * 1e3,
        p95_mm: percentile(&distances_m, 0.95) * 1e3,
        max_mm: distances_m.iter().copied().fold(0.0, f64::max) * 1e3,
        within_10mm_pct: 100.0 * within as f64 / distances_m.len() as f64,
    })
}
