//! One reference point's row of the report, and the points that could not be measured.

use crawler_robot::evaluation::{Distances, ReferenceRow};
use crawler_sim::scenario::PaperRow;
use serde::{Deserialize, Serialize};

/// What kind of point a reference is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceKind {
    /// Three faces meeting in a point.
    Corner,
    /// Two faces meeting along a line.
    Edge,
}

impl std::fmt::Display for ReferenceKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Corner => "corner",
            Self::Edge => "edge",
        })
    }
}

/// A reference point measured the paper's way: read off the cloud (the cloud point nearest
/// the point where the scene places it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CloudPointResult {
    /// Distances from the distance origin, as the main row.
    #[serde(flatten)]
    pub distances: Distances,
    /// |cloud point - true point|, mm.
    pub position_error_mm: f64,
    /// The cloud point carried into the world by the true map frame, m.
    pub measured_in_world_m: [f64; 3],
}

/// A reference point read on one of the faces that define it: the face's cloud point
/// nearest the point, the end of the outermost scan line that reaches that face.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceReading {
    /// The face, as the scenario names it.
    pub face: String,
    /// Angle between the true line of sight from the sensor origin and the face's normal,
    /// deg.
    pub incidence_deg: f64,
    /// The point read and its distances.
    #[serde(flatten)]
    pub point: CloudPointResult,
}

/// A way of reading a reference point from the cloud.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "reading", content = "face", rename_all = "snake_case")]
pub enum Reading {
    /// Planes fitted to the faces, intersected.
    Planes,
    /// The cloud point nearest the point.
    CloudPoint,
    /// The nearest point on this face.
    OnFace(String),
}

impl std::fmt::Display for Reading {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Planes => f.write_str("planes"),
            Self::CloudPoint => f.write_str("cloud point"),
            Self::OnFace(face) => write!(f, "on {face}"),
        }
    }
}

/// One reference point's row (the paper's columns and the 3D error), with the twin's
/// extras.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceResult {
    /// The paper's columns for the point measured by fitting planes to the faces that meet
    /// there and intersecting them: actual and measured distance from the scenario's
    /// distance origin (the sensor when it names none), their difference and ratio, and
    /// the 3D error.
    #[serde(flatten)]
    pub row: ReferenceRow,
    /// The same distances from the sensor origin (the mean over the scans, true and
    /// measured).
    pub from_sensor: Distances,
    /// The point read off the cloud, as the paper appears to measure it; `None` when no
    /// cloud point lies near it.
    pub cloud_point: Option<CloudPointResult>,
    /// The faces that define the point, as the scenario names them.
    #[serde(default)]
    pub faces: Vec<String>,
    /// Angle between the true line of sight from the sensor origin to the point and each
    /// face's normal, in the scenario's face order, deg: near 90 the face is seen grazing.
    pub incidence_deg: Vec<f64>,
    /// Corner or edge.
    pub feature: ReferenceKind,
    /// Points each face's plane was fitted to, in the scenario's face order.
    pub points_per_face: Vec<usize>,
    /// The true point in the world, m.
    pub true_in_world_m: [f64; 3],
    /// The measured point carried into the world by the true map frame, m.
    pub measured_in_world_m: [f64; 3],
    /// The paper's values for the point of the same letter.
    pub paper: Option<PaperRow>,
    /// The point read on each of its faces that has cloud points near it, in the
    /// scenario's face order.
    #[serde(default)]
    pub face_readings: Vec<FaceReading>,
    /// Of all the readings, the one whose measured distance is nearest the paper's; `None`
    /// without the paper's values.
    #[serde(default)]
    pub paper_match: Option<Reading>,
}

impl ReferenceResult {
    /// The reading on the face seen at the most grazing incidence among those with a
    /// reading, where the scan lines lie farthest apart: the paper's reading as the
    /// analysis of Table I suggests it (the corner taken from the far wall's lowest scan
    /// line); `None` when no face has one.
    pub fn grazing_face_reading(&self) -> Option<&FaceReading> {
        self.face_readings
            .iter()
            .max_by(|a, b| a.incidence_deg.total_cmp(&b.incidence_deg))
    }

    /// The distances of `reading`, if the point was read that way.
    pub fn distances_of(&self, reading: &Reading) -> Option<&Distances> {
        match reading {
            Reading::Planes => Some(&self.row.distances),
            Reading::CloudPoint => self.cloud_point.as_ref().map(|c| &c.distances),
            Reading::OnFace(face) => self
                .face_readings
                .iter()
                .find(|r| r.face == *face)
                .map(|r| &r.point.distances),
        }
    }

    /// Every reading the point has: planes, the cloud point, each face's.
    pub fn readings(&self) -> Vec<Reading> {
        let mut readings = vec![Reading::Planes];
        if self.cloud_point.is_some() {
            readings.push(Reading::CloudPoint);
        }
        readings.extend(
            self.face_readings
                .iter()
                .map(|r| Reading::OnFace(r.face.clone())),
        );
        readings
    }

    /// The reading whose measured distance is nearest `paper`'s.
    pub fn nearest_to(&self, paper: &PaperRow) -> Option<Reading> {
        self.readings().into_iter().min_by(|a, b| {
            let gap = |r: &Reading| {
                self.distances_of(r)
                    .map_or(f64::INFINITY, |d| (d.measured_mm - paper.measured_mm).abs())
            };
            gap(a).total_cmp(&gap(b))
        })
    }
}

/// A reference point that could not be measured, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Excluded {
    /// The reference's name.
    pub name: String,
    /// Why it was not measured.
    pub reason: String,
}
