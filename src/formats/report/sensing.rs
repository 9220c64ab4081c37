//! The report of a sensing run (a paper experiment of sec. V).

use serde::{Deserialize, Serialize};

use super::{Excluded, ReferenceResult, RunHeader, StairsResult};

/// Max and mean of the error ratios, ours and the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Reference points measured.
    pub reference_points_measured: usize,
    /// Reference points that could not be measured.
    pub reference_points_excluded: usize,
    /// Largest error ratio, %.
    pub max_error_ratio_pct: Option<f64>,
    /// Mean error ratio, %.
    pub mean_error_ratio_pct: Option<f64>,
    /// Largest 3D error, mm.
    pub max_position_error_mm: Option<f64>,
    /// Largest error ratio of the points read off the cloud (the paper's way), %.
    #[serde(default)]
    pub cloud_point_max_error_ratio_pct: Option<f64>,
    /// Mean error ratio of the points read off the cloud, %.
    #[serde(default)]
    pub cloud_point_mean_error_ratio_pct: Option<f64>,
    /// Largest error ratio of the points read on their most grazing face, %.
    #[serde(default)]
    pub grazing_face_max_error_ratio_pct: Option<f64>,
    /// Mean error ratio of the points read on their most grazing face, %.
    #[serde(default)]
    pub grazing_face_mean_error_ratio_pct: Option<f64>,
    /// The paper's largest error ratio over the same letters, %.
    pub paper_max_error_ratio_pct: Option<f64>,
    /// The paper's mean error ratio over the same letters, %.
    pub paper_mean_error_ratio_pct: Option<f64>,
}

impl Summary {
    /// The summary of `rows`, with `excluded` points not measured.
    pub fn new(rows: &[ReferenceResult], excluded: usize) -> Self {
        let ratios: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.row.distances.error_ratio_pct)
            .collect();
        let cloud: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.cloud_point.as_ref()?.distances.error_ratio_pct)
            .collect();
        let grazing: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.grazing_face_reading()?.point.distances.error_ratio_pct)
            .collect();
        let paper: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.paper.map(|p| p.error_ratio_pct))
            .collect();
        let position: Vec<f64> = rows.iter().map(|r| r.row.position_error_mm).collect();
        Self {
            reference_points_measured: rows.len(),
            reference_points_excluded: excluded,
            max_error_ratio_pct: max(&ratios),
            mean_error_ratio_pct: mean(&ratios),
            max_position_error_mm: max(&position),
            cloud_point_max_error_ratio_pct: max(&cloud),
            cloud_point_mean_error_ratio_pct: mean(&cloud),
            grazing_face_max_error_ratio_pct: max(&grazing),
            grazing_face_mean_error_ratio_pct: mean(&grazing),
            paper_max_error_ratio_pct: max(&paper),
            paper_mean_error_ratio_pct: mean(&paper),
        }
    }
}

fn max(values: &[f64]) -> Option<f64> {
    values.iter().copied().reduce(f64::max)
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The cloud against the scene's true surfaces: each point's distance to the nearest
/// surface (ground, box, mesh, height map), the cloud put into the world by the true start
/// pose (the nominal one for a run without truth).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceError {
    /// Points measured.
    pub points: usize,
    /// Root mean square distance, mm.
    pub rms_mm: f64,
    /// 95th percentile, mm.
    pub p95_mm: f64,
    /// Largest distance, mm (a mixed pixel or a stray beam shows here first).
    pub max_mm: f64,
    /// Points within 10 mm of a surface, %.
    pub within_10mm_pct: f64,
}

/// The report of a sensing run (schema in the README).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensingReport {
    /// Which run.
    #[serde(flatten)]
    pub header: RunHeader,
    /// Beams that gave an error code (never points).
    pub error_beams: usize,
    /// The point on the robot (base_link as placed, m) the reference distances are measured
    /// from; `None`: from the sensor.
    #[serde(default)]
    pub distance_origin_in_base_m: Option<[f64; 3]>,
    /// Each reference point measured.
    pub reference_points: Vec<ReferenceResult>,
    /// Each reference point that could not be measured.
    pub excluded_reference_points: Vec<Excluded>,
    /// Max and mean errors.
    pub summary: Summary,
    /// The stairs, for a scenario with stairs: from its vertical sweeps when it also has
    /// tilt sweeps (the paper's), else from every scan.
    pub stairs: Option<StairsResult>,
    /// The stairs from the tilt sweeps alone, when the scenario has both kinds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stairs_tilt_sweep: Option<StairsResult>,
    /// The cloud's distances to the true surfaces; `None` for an empty cloud.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_error: Option<SurfaceError>,
}
