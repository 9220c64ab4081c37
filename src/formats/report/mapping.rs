//! The report of a moving-mapping run (paper sec. VI): each method's trajectory and map
//! against the truth.

use std::collections::BTreeMap;

use crawler_robot::mapper::{MappingMethod, ScanOutcome};
use crawler_robot::mapping::MapScore;
use serde::{Deserialize, Serialize};

use super::RunHeader;
use crate::formats::StoredPose;

/// An obstacle face as the map places it, against the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceError {
    /// The face, as the scenario names it.
    pub face: String,
    /// Fitted plane minus true plane along the true outward normal, mm.
    pub offset_mm: Option<f64>,
    /// Angle between the fitted and the true normal, deg.
    pub angle_deg: Option<f64>,
    /// Points the plane was fitted to.
    pub points: usize,
    /// Why a value is missing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub missing: Option<String>,
}

/// How one scan was placed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScanDiagnostics {
    /// The scan's index in the run.
    pub index: u32,
    /// Sensor height in the map frame as placed, m.
    pub height_m: f64,
    /// |placed - true| base_link position, mm; absent without the truth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_error_mm: Option<f64>,
    /// How it was placed: the model and ICP diagnostics, or why the prior was kept.
    pub outcome: ScanOutcome,
}

/// What one method's map and trajectory measure against the truth (only where it is
/// known: the twin's, or a `twin serve` truth log).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthFigures {
    /// RMS over the scans of |estimated - true| base_link position, mm.
    pub ate_rms_mm: f64,
    /// |estimated - true| base_link position at the last scan, mm.
    pub final_drift_mm: f64,
    /// RMS distance of the map's points from the true scene surfaces, mm.
    pub map_rms_mm: f64,
    /// 95th percentile of that distance, mm.
    pub map_p95_mm: f64,
    /// Each obstacle face of the scenario's evaluation.
    pub obstacle_faces: Vec<FaceError>,
}

/// One method's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodMetrics {
    /// The figures against the truth; `None` for a run without it (a real robot's), whose
    /// map is judged by its `map_score` alone.
    #[serde(flatten)]
    pub truth: Option<TruthFigures>,
    /// The map's sharpness scored without the truth, as on the real robot: how far apart
    /// the scans put the same surface, the walls' thickness and the mean map entropy
    /// (smaller is better).
    #[serde(default)]
    pub map_score: MapScore,
    /// Registrations rejected (odometry pose kept).
    pub rejected_scans: usize,
    /// Registrations accepted.
    pub registered_scans: usize,
    /// Interpolated-model registrations without a bracketing pair (nearest-height model).
    pub no_bracket_scans: usize,
    /// Scans for which no model could be built (odometry pose kept).
    #[serde(default)]
    pub model_failed_scans: usize,
    /// Every scan: its height and how it was placed.
    pub scans: Vec<ScanDiagnostics>,
}

impl MethodMetrics {
    /// The figures against the truth, or an error saying the run had none.
    pub fn truth(&self) -> crate::Result<&TruthFigures> {
        self.truth.as_ref().ok_or_else(|| {
            crate::Error::MissingTruth(
                "the run had no ground truth: only its map score measures its map".into(),
            )
        })
    }
}

/// The report of a mapping run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MappingReport {
    /// Which run.
    #[serde(flatten)]
    pub header: RunHeader,
    /// The map frame (base_link at the start, levelled) in the world.
    pub map_origin_in_world: StoredPose,
    /// Each method's figures, keyed `odometry`, `icp_nearest`, `icp_interpolated`.
    pub mapping: BTreeMap<MappingMethod, MethodMetrics>,
    /// The methods ordered by ATE, best first, as measured; empty without the truth.
    pub ate_order: Vec<MappingMethod>,
}
