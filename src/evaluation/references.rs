//! Each reference point of a scenario measured from the cloud: by planes fitted to the
//! faces that meet there and intersected, and read off the cloud as the paper appears to
//! (the nearest cloud point, and the nearest point on each face); its distances from the
//! scenario's distance origin and from the sensor, and which reading the paper's matches.

use crawler_robot::cloud::PointCloud;
use crawler_robot::evaluation::{
    Distances, Face, MeasureConfig, ReferenceFeature, ReferenceRow, measure_reference,
    read_off_cloud, read_on_face,
};
use crawler_sim::scenario::{ReferenceFaces, Scenario};
use std::collections::HashMap;

use nalgebra::Point3;

use super::shared_edges::{seen_points, without_shared_edges};
use crate::error::{Error, Result};
use crate::formats::report::{
    CloudPointResult, Excluded, FaceReading, ReferenceKind, ReferenceResult,
};
use crate::truth::MapTruth;

/// How far from where the scene places a reference point the nearest cloud point may lie
/// for it to be read off the cloud, m: beyond, no scan line passed near it.
const CLOUD_POINT_SEARCH_RADIUS_M: f64 = 0.1;

/// How far from the reference point the nearest point on one face may lie, m: on a face
/// seen at a grazing angle the paper's sweeps space their scan lines up to 150 mm apart
/// (the valley's far wall seen from above at 78 deg, 1.8 deg steps at 1 m), so a face's
/// outermost line may end that far short of the corner; a point farther off is no reading
/// of the corner.
const FACE_READING_SEARCH_RADIUS_M: f64 = 0.15;

/// A point the distances are measured from: where it truly is (world frame) and where the
/// robot measures it (map frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Origin {
    /// The truth, world frame, m.
    pub true_world: Point3<f64>,
    /// The robot's own estimate, map frame, m.
    pub measured_map: Point3<f64>,
}

/// The two origins of a sensing run's table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Origins {
    /// The scenario's distance origin (the sensor when it names none).
    pub table: Origin,
    /// The sensor's scan origin, the mean over the scans.
    pub sensor: Origin,
}

/// Measures every reference point of `scenario` in `cloud` (map frame; `scan_origins_m`
/// the laser's origin of each scan index), the distances taken from `origins`: the rows
/// measured, and the points that could not be, with why.
pub fn evaluate_references(
    scenario: &Scenario,
    truth: &MapTruth,
    cloud: &PointCloud,
    scan_origins_m: &HashMap<u32, Point3<f64>>,
    origins: &Origins,
) -> Result<(Vec<ReferenceResult>, Vec<Excluded>)> {
    let config = MeasureConfig::default();
    let points: Vec<Point3<f64>> = cloud.iter().map(|p| p.position_m).collect();
    let evaluation_error = |name: &str, err: &dyn std::fmt::Display| Error::Evaluation {
        what: format!("reference '{name}'"),
        detail: err.to_string(),
    };
    // A face's points never include another face's: the points near two faces of the
    // scene (an edge, or another face that comes within the band) go to neither.
    let usable = without_shared_edges(
        &seen_points(cloud, scan_origins_m),
        &truth.scene_faces(scenario)?,
        config.band_m,
    );
    let (mut rows, mut excluded) = (Vec::new(), Vec::new());
    for spec in &scenario.reference {
        let faces: Vec<Face> = spec
            .faces
            .faces()
            .iter()
            .map(|face| truth.face(scenario, face))
            .collect::<Result<_>>()?;
        let true_world = Point3::from(spec.position_m);
        let nominal_map = truth.map_point(&true_world);
        let (feature, kind) = match &spec.faces {
            ReferenceFaces::Corner(_) => (
                ReferenceFeature::corner(
                    spec.name.clone(),
                    [faces[0].clone(), faces[1].clone(), faces[2].clone()],
                    nominal_map,
                ),
                ReferenceKind::Corner,
            ),
            ReferenceFaces::Edge(_) => (
                ReferenceFeature::edge(
                    spec.name.clone(),
                    [faces[0].clone(), faces[1].clone()],
                    nominal_map,
                ),
                ReferenceKind::Edge,
            ),
        };
        let measurement = match measure_reference(&feature, &usable, &config) {
            Ok(measurement) => measurement,
            Err(err) => {
                excluded.push(Excluded {
                    name: spec.name.clone(),
                    reason: err.to_string(),
                });
                continue;
            }
        };
        let measured_map = measurement.measured_m;
        let row = ReferenceRow::from_positions(
            spec.name.clone(),
            &origins.table.true_world,
            &true_world,
            &origins.table.measured_map,
            &measured_map,
            &truth.world_from_map,
        )
        .map_err(|err| evaluation_error(&spec.name, &err))?;
        let from_sensor = Distances::between(
            &spec.name,
            &origins.sensor.true_world,
            &true_world,
            &origins.sensor.measured_map,
            &measured_map,
        )
        .map_err(|err| evaluation_error(&spec.name, &err))?;
        let picked = |picked_map: Point3<f64>| {
            let picked_world = truth.world_from_map * picked_map;
            Distances::between(
                &spec.name,
                &origins.table.true_world,
                &true_world,
                &origins.table.measured_map,
                &picked_map,
            )
            .map(|distances| CloudPointResult {
                distances,
                position_error_mm: (picked_world - true_world).norm() * 1e3,
                measured_in_world_m: picked_world.coords.into(),
            })
            .map_err(|err| evaluation_error(&spec.name, &err))
        };
        let cloud_point = read_off_cloud(&points, &nominal_map, CLOUD_POINT_SEARCH_RADIUS_M)
            .map(picked)
            .transpose()?;
        let sight_map = nominal_map - truth.map_point(&origins.sensor.true_world);
        let incidence_deg: Vec<f64> = faces
            .iter()
            .map(|face| {
                let cos = (sight_map.dot(&face.normal()) / sight_map.norm()).abs();
                cos.clamp(0.0, 1.0).acos().to_degrees()
            })
            .collect();
        let face_names: Vec<String> = spec.faces.faces().iter().map(|f| f.to_string()).collect();
        let mut face_readings = Vec::new();
        for (index, name) in face_names.iter().enumerate() {
            let read = read_on_face(
                &points,
                &faces,
                index,
                &nominal_map,
                FACE_READING_SEARCH_RADIUS_M,
                config.band_m,
            );
            if let Some(point) = read.map(picked).transpose()? {
                face_readings.push(FaceReading {
                    face: name.clone(),
                    incidence_deg: incidence_deg[index],
                    point,
                });
            }
        }
        let mut result = ReferenceResult {
            row,
            from_sensor,
            cloud_point,
            incidence_deg,
            feature: kind,
            points_per_face: measurement.faces.iter().map(|f| f.points_used()).collect(),
            true_in_world_m: true_world.coords.into(),
            measured_in_world_m: (truth.world_from_map * measured_map).coords.into(),
            paper: spec.paper,
            faces: face_names,
            face_readings,
            paper_match: None,
        };
        result.paper_match = spec.paper.as_ref().and_then(|p| result.nearest_to(p));
        rows.push(result);
    }
    Ok((rows, excluded))
}
