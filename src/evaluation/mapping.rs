//! A moving-mapping run evaluated (paper sec. VI): the scans placed by every
//! [`MappingMethod`] (odometry only, ICP against the nearest-height scan, against the
//! interpolated model, against a local map of the last scans) and each
//! map and trajectory measured against the ground truth the lines carry.

use std::collections::BTreeMap;

use crawler_robot::evaluation::Face;
use crawler_robot::mapper::{MapResult, MappingMethod, ModelUsed, map_scans};
use crawler_robot::sensing::RecordedScan;
use crawler_robot::time::Timestamp;
use crawler_sim::SceneDistance;
use crawler_sim::scenario::{MappingSpec, Scenario};
use nalgebra::{Isometry3, Point3};

use super::metrics::{face_error, percentile, position_errors_m, rms};
use crate::error::{Error, Result};
use crate::formats::report::{MappingReport, MethodMetrics, ScanDiagnostics, TruthFigures};
use crate::formats::{RunHeader, ScanLine, StoredPose};
use crate::truth::MapTruth;

/// One method's map.
#[derive(Debug, Clone)]
pub struct MethodMap {
    /// The method.
    pub method: MappingMethod,
    /// Its placements and map.
    pub map: MapResult,
}

/// The report of a mapping run and what it was computed from.
#[derive(Debug, Clone)]
pub struct MappingEvaluation {
    /// What it measured.
    pub report: MappingReport,
    /// Each method's map, in [`MappingMethod::ALL`] order.
    pub maps: Vec<MethodMap>,
    /// Each scan's time (its first beam's), at which its poses hold.
    pub stamps: Vec<Timestamp>,
    /// Each scan's true base_link pose, map frame; `None` for a run without the truth.
    pub true_map_from_base: Option<Vec<Isometry3<f64>>>,
    /// The map frame in the world (without the truth: the scenario's nominal start).
    pub world_from_map: Isometry3<f64>,
}

impl MappingEvaluation {
    /// The map of `method`.
    pub fn map(&self, method: MappingMethod) -> Option<&MapResult> {
        self.maps
            .iter()
            .find(|m| m.method == method)
            .map(|m| &m.map)
    }
}

/// Maps `lines` by every method, scores each map without the truth, and, where every line
/// carries its truth, measures each map and trajectory against it; the map frame lies at
/// `world_from_map`. `header` describes the run; its scan and point counts (the paper's
/// method's map) are filled in here. An error if some lines have the truth and others not.
pub fn evaluate_mapping(
    scenario: &Scenario,
    spec: &MappingSpec,
    lines: &[ScanLine],
    world_from_map: &Isometry3<f64>,
    mut header: RunHeader,
) -> Result<MappingEvaluation> {
    let scans = lines
        .iter()
        .map(ScanLine::to_recorded)
        .collect::<Result<Vec<_>>>()?;
    let true_map_from_base = true_poses(lines, world_from_map)?;
    let stamps: Vec<Timestamp> = scans.iter().map(RecordedScan::stamp).collect();
    let judge = true_map_from_base
        .as_deref()
        .map(|poses| TruthJudge::new(scenario, spec, world_from_map, poses))
        .transpose()?;

    let mut mapping = BTreeMap::new();
    let mut maps = Vec::new();
    for method in MappingMethod::ALL {
        let map = map_scans(&scans, method, &spec.mapper);
        let (truth, errors_m) = match &judge {
            Some(judge) => {
                let (figures, errors_m) = judge.measure(&map);
                (Some(figures), errors_m.into_iter().map(Some).collect())
            }
            None => (None, vec![None; map.scans.len()]),
        };
        let metrics = MethodMetrics {
            truth,
            map_score: map.score(&spec.mapper.map_score),
            rejected_scans: map.rejected_scans(),
            registered_scans: map.registered_scans(),
            no_bracket_scans: map
                .scans
                .iter()
                .filter(|s| {
                    s.outcome
                        .registration()
                        .is_some_and(|r| matches!(r.model, ModelUsed::NoBracket { .. }))
                })
                .count(),
            model_failed_scans: map.model_failed_scans(),
            scans: map
                .scans
                .iter()
                .zip(&errors_m)
                .map(|(scan, error_m)| ScanDiagnostics {
                    index: scan.index,
                    height_m: scan.map_from_laser.translation.z,
                    position_error_mm: error_m.map(|e| e * 1e3),
                    outcome: scan.outcome.clone(),
                })
                .collect(),
        };
        if method == MappingMethod::IcpInterpolated {
            header.points = map.cloud.len();
        }
        mapping.insert(method, metrics);
        maps.push(MethodMap { method, map });
    }
    let mut ate_order: Vec<(MappingMethod, f64)> = mapping
        .iter()
        .filter_map(|(method, m)| Some((*method, m.truth.as_ref()?.ate_rms_mm)))
        .collect();
    ate_order.sort_by(|a, b| a.1.total_cmp(&b.1));
    header.scans = lines.len();
    Ok(MappingEvaluation {
        report: MappingReport {
            header,
            map_origin_in_world: StoredPose::from_isometry(world_from_map),
            mapping,
            ate_order: ate_order.into_iter().map(|(method, _)| method).collect(),
        },
        maps,
        stamps,
        true_map_from_base,
        world_from_map: *world_from_map,
    })
}

/// Each line's true base_link pose in the map frame, `None` when no line has its truth;
/// an error naming the first line without it when the others have theirs.
fn true_poses(
    lines: &[ScanLine],
    world_from_map: &Isometry3<f64>,
) -> Result<Option<Vec<Isometry3<f64>>>> {
    if lines.iter().all(|line| line.truth.is_none()) {
        return Ok(None);
    }
    let map_from_world = world_from_map.inverse();
    lines
        .iter()
        .map(|line| {
            line.truth
                .map(|t| map_from_world * t.world_from_base.to_isometry())
                .ok_or_else(|| {
                    Error::MissingTruth(format!(
                        "scan {} has no ground truth while the run's other scans have theirs",
                        line.index
                    ))
                })
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// What measures a map against the truth: the true poses, the scene's surfaces and the
/// obstacle faces of the evaluation.
struct TruthJudge<'a> {
    true_map_from_base: &'a [Isometry3<f64>],
    world_from_map: Isometry3<f64>,
    distance: SceneDistance,
    faces: Vec<Face>,
}

impl<'a> TruthJudge<'a> {
    fn new(
        scenario: &Scenario,
        spec: &MappingSpec,
        world_from_map: &Isometry3<f64>,
        true_map_from_base: &'a [Isometry3<f64>],
    ) -> Result<Self> {
        let truth = MapTruth {
            world_from_map: *world_from_map,
        };
        let faces = spec
            .evaluation
            .obstacle_faces
            .iter()
            .map(|face| truth.face(scenario, face))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            true_map_from_base,
            world_from_map: *world_from_map,
            distance: SceneDistance::from_scene(&scenario.scene),
            faces,
        })
    }

    /// The figures of `map` and each scan's position error, m.
    fn measure(&self, map: &MapResult) -> (TruthFigures, Vec<f64>) {
        let placed: Vec<Isometry3<f64>> = map.scans.iter().map(|s| s.map_from_base).collect();
        let errors_m = position_errors_m(&placed, self.true_map_from_base);
        let distances_m: Vec<f64> = map
            .cloud
            .iter()
            .map(|p| {
                self.distance
                    .distance_to_surface_m(&(self.world_from_map * p.position_m))
            })
            .collect();
        let points: Vec<Point3<f64>> = map.cloud.iter().map(|p| p.position_m).collect();
        let figures = TruthFigures {
            ate_rms_mm: rms(&errors_m) * 1e3,
            final_drift_mm: errors_m.last().copied().unwrap_or(0.0) * 1e3,
            map_rms_mm: rms(&distances_m) * 1e3,
            map_p95_mm: percentile(&distances_m, 0.95) * 1e3,
            obstacle_faces: self
                .faces
                .iter()
                .map(|face| face_error(face, &points))
                .collect(),
        };
        (figures, errors_m)
    }
}
