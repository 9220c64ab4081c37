//! The run's evaluation against ground truth: each reference point measured from the cloud
//! as the paper tabulates it, and the stairs' steps.

use crawler_robot::cloud::PointCloud;
use crawler_robot::evaluation::{
    Face, MeasureConfig, ReferenceFeature, ReferenceRow, measure_reference,
};
use crawler_sim::scenario::{PaperRow, Scenario};
use nalgebra::Point3;
use serde::Serialize;

use super::truth::MapTruth;

/// One reference point's row (the paper's columns and the 3D error), with the twin's
/// extras.
#[derive(Debug, Clone, Serialize)]
pub struct ReferenceResult {
    /// The paper's columns: actual and measured distance from the sensor origin, their
    /// difference and ratio, and the 3D error.
    #[serde(flatten)]
    pub row: ReferenceRow,
    /// "corner" or "edge".
    pub feature: &'static str,
    /// Points each face's plane was fitted to, in the scenario's face order.
    pub points_per_face: Vec<usize>,
    /// The true point in the world, m.
    pub true_in_world_m: [f64; 3],
    /// The measured point carried into the world by the true map frame, m.
    pub measured_in_world_m: [f64; 3],
    /// The paper's values for the point of the same letter.
    pub paper: Option<PaperRow>,
}

/// A reference point that could not be measured, and why.
#[derive(Debug, Clone, Serialize)]
pub struct Excluded {
    pub name: String,
    pub reason: String,
}

/// Everything measured against ground truth.
#[derive(Debug, Clone, Default)]
pub struct ReferenceEvaluation {
    pub rows: Vec<ReferenceResult>,
    pub excluded: Vec<Excluded>,
}

/// Measures every reference point of `scenario` in `cloud` (map frame), given the true and
/// measured sensor origins (world and map frame).
pub fn evaluate_references(
    scenario: &Scenario,
    truth: &MapTruth,
    cloud: &PointCloud,
    true_sensor_origin_world: &Point3<f64>,
    measured_sensor_origin_map: &Point3<f64>,
) -> anyhow::Result<ReferenceEvaluation> {
    let config = MeasureConfig::default();
    let points: Vec<Point3<f64>> = cloud.iter().map(|p| p.position_m).collect();
    let mut evaluation = ReferenceEvaluation::default();
    for spec in &scenario.reference {
        let faces: Vec<Face> = spec
            .faces
            .iter()
            .map(|text| truth.face(scenario, text))
            .collect::<anyhow::Result<_>>()?;
        let true_world = Point3::from(spec.position_m);
        let nominal_map = truth.map_point(&true_world);
        let feature = match <[Face; 3]>::try_from(faces.clone()) {
            Ok(three) => ReferenceFeature::corner(spec.name.clone(), three, nominal_map),
            Err(faces) => match <[Face; 2]>::try_from(faces) {
                Ok(two) => ReferenceFeature::edge(spec.name.clone(), two, nominal_map),
                Err(faces) => anyhow::bail!(
                    "reference '{}': {} faces (a corner needs three, an edge two)",
                    spec.name,
                    faces.len()
                ),
            },
        };
        let usable = without_shared_edges(&points, &faces, config.band_m);
        match measure_reference(&feature, &usable, &config) {
            Ok(measurement) => {
                let row = ReferenceRow::from_positions(
                    spec.name.clone(),
                    true_sensor_origin_world,
                    &true_world,
                    measured_sensor_origin_map,
                    &measurement.measured_m,
                    &truth.world_from_map,
                )?;
                evaluation.rows.push(ReferenceResult {
                    row,
                    feature: if faces.len() == 3 { "corner" } else { "edge" },
                    points_per_face: measurement.faces.iter().map(|f| f.points_used()).collect(),
                    true_in_world_m: true_world.coords.into(),
                    measured_in_world_m: (truth.world_from_map * measurement.measured_m)
                        .coords
                        .into(),
                    paper: spec.paper,
                });
            }
            Err(err) => evaluation.excluded.push(Excluded {
                name: spec.name.clone(),
                reason: err.to_string(),
            }),
        }
    }
    Ok(evaluation)
}

/// The points that lie within `band_m` of at most one of `faces` (inside its rectangle,
/// grown by the band): points near an edge where two faces meet belong to neither for
/// certain, and would tilt both fits.
pub fn without_shared_edges(
    points: &[Point3<f64>],
    faces: &[Face],
    band_m: f64,
) -> Vec<Point3<f64>> {
    points
        .iter()
        .filter(|p| {
            faces
                .iter()
                .filter(|face| near_face(face, p, band_m))
                .count()
                <= 1
        })
        .copied()
        .collect()
}

fn near_face(face: &Face, point: &Point3<f64>, band_m: f64) -> bool {
    let d = point - face.center_m();
    face.normal().dot(&d).abs() <= band_m
        && face.u_axis().dot(&d).abs() <= face.half_extent_u_m() + band_m
        && face.v_axis().dot(&d).abs() <= face.half_extent_v_m() + band_m
}
