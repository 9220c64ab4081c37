//! A mapped run measured against the truth: trajectory error, map error and each
//! obstacle face's position.

use crawler_robot::evaluation::{Face, fit_plane_robust};
use crawler_robot::mapper::{MapResult, ScanOutcome};
use crawler_sim::SceneDistance;
use nalgebra::{Isometry3, Point3};
use serde::Serialize;

/// An obstacle face as the map places it, against the truth.
#[derive(Debug, Clone, Serialize)]
pub struct FaceError {
    pub face: String,
    /// Fitted plane minus true plane along the true outward normal, mm.
    pub offset_mm: Option<f64>,
    /// Angle between the fitted and the true normal, deg.
    pub angle_deg: Option<f64>,
    pub points: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub missing: Option<String>,
}

/// One method's figures.
#[derive(Debug, Clone, Serialize)]
pub struct MethodMetrics {
    /// RMS over the scans of |estimated - true| base_link position, mm.
    pub ate_rms_mm: f64,
    /// |estimated - true| base_link position at the last scan, mm.
    pub final_drift_mm: f64,
    /// RMS distance of the map's points from the true scene surfaces, mm.
    pub map_rms_mm: f64,
    /// 95th percentile of that distance, mm.
    pub map_p95_mm: f64,
    /// Registrations rejected (odometry pose kept).
    pub rejected_scans: usize,
    /// Registrations accepted.
    pub registered_scans: usize,
    /// Interpolated-model registrations without a bracketing pair (nearest-height model).
    pub no_bracket_scans: usize,
    pub obstacle_faces: Vec<FaceError>,
    /// Every scan: its height and how it was placed (model, ICP iterations and RMS, or why
    /// rejected).
    pub scans: Vec<ScanDiagnostics>,
}

/// How one scan was placed.
#[derive(Debug, Clone, Serialize)]
pub struct ScanDiagnostics {
    pub index: u32,
    /// Sensor height in the map frame as placed, m.
    pub height_m: f64,
    /// |placed - true| base_link position, mm.
    pub position_error_mm: f64,
    pub outcome: ScanOutcome,
}

/// Half thickness of an obstacle face's region of interest, m: the map's error there is
/// odometry drift plus noise, a few centimetres.
const FACE_BAND_M: f64 = 0.08;
/// Margin from the face's edges, m.
const FACE_MARGIN_M: f64 = 0.03;
/// Smallest narrow-over-wide spread (eigenvalue ratio) of a face's points for its fitted
/// normal to be reported: a single scan line across a face has none.
const MIN_ORIENTED_ASPECT: f64 = 1e-3;
/// Largest off-plane over narrow in-plane spread for the normal to be reported.
const MAX_ORIENTED_THICKNESS: f64 = 0.05;

/// Measures `map` against the truth: `true_base` (map frame, per scan), the scene
/// `distance` (world) and `world_from_map`.
pub fn measure(
    map: &MapResult,
    true_map_from_base: &[Isometry3<f64>],
    world_from_map: &Isometry3<f64>,
    distance: &SceneDistance,
    obstacle_faces: &[Face],
) -> MethodMetrics {
    let errors: Vec<f64> = map
        .scans
        .iter()
        .zip(true_map_from_base)
        .map(|(scan, truth)| {
            (scan.map_from_base.translation.vector - truth.translation.vector).norm()
        })
        .collect();
    let ate_rms_mm = rms(&errors) * 1e3;
    let final_drift_mm = errors.last().copied().unwrap_or(0.0) * 1e3;
    let mut distances: Vec<f64> = map
        .cloud
        .iter()
        .map(|p| distance.distance_to_surface_m(&(world_from_map * p.position_m)))
        .collect();
    let map_rms_mm = rms(&distances) * 1e3;
    distances.sort_by(f64::total_cmp);
    let map_p95_mm = distances
        .get((distances.len() as f64 * 0.95) as usize)
        .or(distances.last())
        .copied()
        .unwrap_or(0.0)
        * 1e3;
    let points: Vec<Point3<f64>> = map.cloud.iter().map(|p| p.position_m).collect();
    let no_bracket_scans = map
        .scans
        .iter()
        .filter(|s| {
            matches!(
                s.outcome,
                ScanOutcome::Registered {
                    model: crawler_robot::mapper::ModelUsed::NoBracket { .. },
                    ..
                }
            )
        })
        .count();
    MethodMetrics {
        ate_rms_mm,
        final_drift_mm,
        map_rms_mm,
        map_p95_mm,
        rejected_scans: map.rejected_scans(),
        registered_scans: map.registered_scans(),
        no_bracket_scans,
        obstacle_faces: obstacle_faces
            .iter()
            .map(|face| face_error(face, &points))
            .collect(),
        scans: map
            .scans
            .iter()
            .zip(&errors)
            .map(|(scan, error_m)| ScanDiagnostics {
                index: scan.index,
                height_m: scan.map_from_laser.translation.z,
                position_error_mm: error_m * 1e3,
                outcome: scan.outcome.clone(),
            })
            .collect(),
    }
}

fn face_error(face: &Face, points: &[Point3<f64>]) -> FaceError {
    let selected = face.select(points, FACE_BAND_M, FACE_MARGIN_M, None);
    let missing = |reason: String| FaceError {
        face: face.name().to_owned(),
        offset_mm: None,
        angle_deg: None,
        points: selected.len(),
        missing: Some(reason),
    };
    match fit_plane_robust(&selected, 5, 3.0) {
        Ok(fit) => {
            let plane = fit.fit.plane.oriented_like(&face.normal());
            let offset_m = face.normal().dot(&(fit.fit.centroid_m - face.center_m()));
            // Points along one or two scan lines place the face (their centroid) but do not
            // orient it: its normal is reported only when the points spread over the face
            // well beyond their scatter off it.
            let oriented = fit.fit.aspect_ratio >= MIN_ORIENTED_ASPECT
                && fit.fit.thickness_ratio <= MAX_ORIENTED_THICKNESS;
            FaceError {
                face: face.name().to_owned(),
                offset_mm: Some(offset_m * 1e3),
                angle_deg: oriented.then(|| {
                    plane
                        .normal
                        .dot(&face.normal())
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees()
                }),
                points: fit.fit.count,
                missing: (!oriented).then(|| {
                    format!(
                        "its points do not spread over the face (spread ratio {:.1e}, thickness \
                         ratio {:.2}): placed, not oriented",
                        fit.fit.aspect_ratio, fit.fit.thickness_ratio
                    )
                }),
            }
        }
        Err(err) => missing(err.to_string()),
    }
}

fn rms(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}
