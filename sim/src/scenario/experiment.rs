//! What an experiment measures: reference points at corners and edges of the scene, and
//! stairs whose steps are recovered from the cloud, each tied to scene faces by name.

use crawler_robot::ConfigError;
use serde::{Deserialize, Serialize};

use super::Scene;

/// A face of the scene, as a scenario names it: `ground`; `<box name>:<side>` with side
/// one of `+x -x +y -y +z -z` (the box's own axes); `mesh:<mesh name>/<group>` for a named
/// group of a mesh's triangles (an OBJ's `g` or `o`), or `mesh:<mesh name>` for the whole
/// mesh; `heightmap:<name>` for a height map. Where a flat face is needed (reference
/// points, stairs, coverage), a mesh group or height map must be planar within 1 mm.
/// Parsed once, when the scenario is read.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum FaceRef {
    /// The ground plane's upper side.
    Ground,
    /// A side of a box.
    BoxSide {
        /// The box's name.
        name: String,
        /// 0, 1, 2 for the box's x, y, z axis.
        axis: usize,
        /// +1.0 or -1.0: which side along it.
        outward_positive: bool,
    },
    /// A named group of a mesh's triangles, or the whole mesh.
    Mesh {
        /// The mesh's name (`scene.mesh.name`, or a rubble rock's).
        mesh: String,
        /// The group's name in the file; `None` for every triangle.
        group: Option<String>,
    },
    /// A height map's surface.
    Heightmap {
        /// The height map's name.
        name: String,
    },
}

/// The six side tokens of a box face.
const BOX_SIDES: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

impl std::fmt::Display for FaceRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Ground => f.write_str("ground"),
            Self::BoxSide {
                name,
                axis,
                outward_positive,
            } => {
                let sign = if *outward_positive { '+' } else { '-' };
                let axis = ['x', 'y', 'z'].get(*axis).copied().unwrap_or('?');
                write!(f, "{name}:{sign}{axis}")
            }
            Self::Mesh { mesh, group: None } => write!(f, "mesh:{mesh}"),
            Self::Mesh {
                mesh,
                group: Some(group),
            } => write!(f, "mesh:{mesh}/{group}"),
            Self::Heightmap { name } => write!(f, "heightmap:{name}"),
        }
    }
}

impl TryFrom<String> for FaceRef {
    type Error = String;

    fn try_from(text: String) -> Result<Self, String> {
        Self::parse(&text)
    }
}

impl From<FaceRef> for String {
    fn from(face: FaceRef) -> Self {
        face.to_string()
    }
}

/// The faces that define a reference point: three planes meeting in a corner, or two in an
/// edge (the point on it nearest the given position).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "Vec<FaceRef>", into = "Vec<FaceRef>")]
pub enum ReferenceFaces {
    /// Three faces meeting in a point.
    Corner([FaceRef; 3]),
    /// Two faces meeting along a line.
    Edge([FaceRef; 2]),
}

impl ReferenceFaces {
    /// The faces, in the scenario's order.
    pub fn faces(&self) -> &[FaceRef] {
        match self {
            Self::Corner(faces) => faces,
            Self::Edge(faces) => faces,
        }
    }

    /// "corner" or "edge".
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Corner(_) => "corner",
            Self::Edge(_) => "edge",
        }
    }
}

impl TryFrom<Vec<FaceRef>> for ReferenceFaces {
    type Error = String;

    fn try_from(faces: Vec<FaceRef>) -> Result<Self, String> {
        let count = faces.len();
        match <[FaceRef; 3]>::try_from(faces) {
            Ok(three) => Ok(Self::Corner(three)),
            Err(faces) => <[FaceRef; 2]>::try_from(faces)
                .map(Self::Edge)
                .map_err(|_| {
                    format!("{count} faces given: a corner needs three, an edge point two")
                }),
        }
    }
}

impl From<ReferenceFaces> for Vec<FaceRef> {
    fn from(faces: ReferenceFaces) -> Self {
        faces.faces().to_vec()
    }
}

impl FaceRef {
    /// Parses `ground`, `name:+x`, `mesh:name/group`, `mesh:name` and `heightmap:name`
    /// face names (a box named `mesh` or `heightmap` keeps its `mesh:+x` sides).
    pub fn parse(text: &str) -> Result<Self, String> {
        if text == "ground" {
            return Ok(Self::Ground);
        }
        let named = |rest: &str| !rest.is_empty() && !BOX_SIDES.contains(&rest);
        if let Some(rest) = text.strip_prefix("mesh:").filter(|rest| named(rest)) {
            let (mesh, group) = match rest.split_once('/') {
                Some((mesh, group)) => (mesh, Some(group.to_owned())),
                None => (rest, None),
            };
            if mesh.is_empty() || group.as_deref() == Some("") {
                return Err(format!(
                    "face '{text}' must be 'mesh:<mesh name>/<group>' or 'mesh:<mesh name>'"
                ));
            }
            return Ok(Self::Mesh {
                mesh: mesh.to_owned(),
                group,
            });
        }
        if let Some(rest) = text.strip_prefix("heightmap:").filter(|rest| named(rest)) {
            return Ok(Self::Heightmap {
                name: rest.to_owned(),
            });
        }
        let Some((name, side)) = text.rsplit_once(':') else {
            return Err(format!(
                "face '{text}' must be 'ground', '<box name>:<+x|-x|+y|-y|+z|-z>', \
                 'mesh:<mesh name>/<group>' or 'heightmap:<name>'"
            ));
        };
        let (outward_positive, axis) = match side {
            "+x" => (true, 0),
            "-x" => (false, 0),
            "+y" => (true, 1),
            "-y" => (false, 1),
            "+z" => (true, 2),
            "-z" => (false, 2),
            _ => {
                return Err(format!(
                    "face '{text}': side '{side}' must be one of +x -x +y -y +z -z"
                ));
            }
        };
        Ok(Self::BoxSide {
            name: name.to_owned(),
            axis,
            outward_positive,
        })
    }
}

/// The point the paper's reference distances are measured from: a point on the robot, in
/// base_link as the scenario places the robot (eq. (1)'s base frame, as Tables I and II
/// read). Without it, distances are measured from the sensor.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DistanceOrigin {
    /// The point in base_link, m.
    pub in_base_m: [f64; 3],
}

impl DistanceOrigin {
    /// `Ok`, or the error naming `distance_origin.in_base_m`.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_finite("distance_origin.in_base_m", &self.in_base_m)
    }
}

/// What the paper's table gives for a reference point, for comparison.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PaperRow {
    /// The paper's actual distance (from the scenario's distance origin), mm.
    pub actual_mm: f64,
    /// The paper's measured distance, mm.
    pub measured_mm: f64,
    /// The paper's error ratio, %.
    pub error_ratio_pct: f64,
}

/// A reference point: a corner (three faces) or an edge point (two faces) of the scene.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// The paper's letter (a, b, ...).
    pub name: String,
    /// Its true position in the world, m; checked to lie on every face named.
    pub position_m: [f64; 3],
    /// The faces that meet there: three for a corner, two for an edge point.
    pub faces: ReferenceFaces,
    /// The paper's values for this point, if it tabulates one.
    #[serde(default)]
    pub paper: Option<PaperRow>,
}

/// Stairs to recover from the cloud: the floor and the tread tops bottom-up, the risers
/// front-to-back, and the true step size.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StairsSpec {
    /// The floor in front of the stairs, then the top of each step, bottom-up.
    pub treads: Vec<FaceRef>,
    /// The front face of each step, bottom-up.
    pub risers: Vec<FaceRef>,
    /// True rise of every step, mm.
    pub rise_mm: f64,
    /// True run of every step, mm.
    pub run_mm: f64,
}

/// Faces as a scenario lists them: `['step1:+z', 'ground']`.
fn face_list(faces: &[FaceRef]) -> String {
    let quoted: Vec<String> = faces.iter().map(|face| format!("'{face}'")).collect();
    format!("[{}]", quoted.join(", "))
}

/// How far a reference point may lie from a face it names, m.
const ON_FACE_TOLERANCE_M: f64 = 1e-3;

/// Checks a face name against the scene: the box exists, the ground is enabled, a mesh
/// group or height map is there and flat.
pub(super) fn check_face(scene: &Scene, field: &str, face: &FaceRef) -> Result<(), ConfigError> {
    let value = format!("'{face}'");
    match face {
        FaceRef::Ground if !scene.ground.enabled => Err(ConfigError::new(
            field,
            value,
            "a face of the scene, but scene.ground.enabled is false",
        )),
        FaceRef::BoxSide { name, .. } if !scene.boxes.iter().any(|b| &b.name == name) => {
            Err(ConfigError::new(
                field,
                value,
                format!(
                    "a side of a box scene.box defines (it names box '{name}', which it does not)"
                ),
            ))
        }
        FaceRef::Mesh { .. } | FaceRef::Heightmap { .. } => {
            scene.mesh_face(face).map(|_| ()).map_err(|detail| {
                ConfigError::new(field, value, format!("a flat face of the scene ({detail})"))
            })
        }
        _ => Ok(()),
    }
}

impl ReferenceSpec {
    /// `Ok`, or the error naming the field (`reference[2] ('c').faces`).
    pub(super) fn validate(&self, index: usize, scene: &Scene) -> Result<(), ConfigError> {
        let field = |name: &str| format!("reference[{index}] ('{}').{name}", self.name);
        ConfigError::check_finite(&field("position_m"), &self.position_m)?;
        for face in self.faces.faces() {
            check_face(scene, &field("faces"), face)?;
            let (point, normal) = scene.face_plane(face).ok_or_else(|| {
                ConfigError::new(field("faces"), format!("'{face}'"), "a face of the scene")
            })?;
            let p = nalgebra::Point3::from(self.position_m);
            let off_m = (p - point).dot(&normal);
            if off_m.abs() > ON_FACE_TOLERANCE_M {
                return Err(ConfigError::new(
                    field("position_m"),
                    format!("{:?}", self.position_m),
                    format!(
                        "a point on every face it names, within {:.1} mm (it is {:.1} mm off \
                         face '{face}')",
                        ON_FACE_TOLERANCE_M * 1e3,
                        off_m * 1e3
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl StairsSpec {
    /// `Ok`, or the error naming the field (`stairs.rise_mm`).
    pub(super) fn validate(&self, scene: &Scene) -> Result<(), ConfigError> {
        if self.treads.len() < 2 || self.risers.is_empty() {
            return Err(ConfigError::new(
                "stairs",
                format!(
                    "{} treads and {} risers",
                    self.treads.len(),
                    self.risers.len()
                ),
                "the floor and at least one tread, and at least one riser",
            ));
        }
        for face in &self.treads {
            check_face(scene, "stairs.treads", face)?;
        }
        for face in &self.risers {
            check_face(scene, "stairs.risers", face)?;
        }
        if self.risers.len() + 1 != self.treads.len() {
            return Err(ConfigError::new(
                "stairs.risers",
                format!(
                    "{} risers for {} treads",
                    self.risers.len(),
                    self.treads.len()
                ),
                format!(
                    "{} risers: one per step, the steps being the treads after the floor",
                    self.treads.len().saturating_sub(1)
                ),
            ));
        }
        if !(self.rise_mm.is_finite() && self.rise_mm != 0.0) {
            return Err(ConfigError::new(
                "stairs.rise_mm",
                self.rise_mm,
                "a finite non-zero rise, mm: positive for stairs going up, negative going down",
            ));
        }
        if !(self.run_mm.is_finite() && self.run_mm > 0.0) {
            return Err(ConfigError::new(
                "stairs.run_mm",
                self.run_mm,
                "a finite positive run, mm",
            ));
        }
        self.check_against_scene(scene)
    }

    /// Each step's rise and run as the scene's faces make them must be the declared ones
    /// (within 1 mm): the rise along the treads' common normal, the run between risers
    /// along their common horizontal normal, taken in the direction the stairs go.
    fn check_against_scene(&self, scene: &Scene) -> Result<(), ConfigError> {
        let faces = |refs: &[FaceRef]| -> Vec<super::SceneFace> {
            refs.iter().filter_map(|f| scene.face(f)).collect()
        };
        let (treads, risers) = (faces(&self.treads), faces(&self.risers));
        let up = treads.iter().fold(nalgebra::Vector3::zeros(), |acc, f| {
            acc + f.normal.into_inner()
        });
        let Some(up) = nalgebra::Unit::try_new(up, 1e-6) else {
            return Err(ConfigError::new(
                "stairs.treads",
                face_list(&self.treads),
                "treads whose normals do not cancel out",
            ));
        };
        for (k, pair) in treads.windows(2).enumerate() {
            let rise_mm = up.dot(&(pair[1].center_m - pair[0].center_m)) * 1e3;
            if (rise_mm - self.rise_mm).abs() > 1.0 {
                return Err(ConfigError::new(
                    "stairs.rise_mm",
                    self.rise_mm,
                    format!(
                        "the rise the faces give, within 1 mm: step {} rises {rise_mm:.1} mm \
                         from tread '{}' to '{}' (stairs going down have a negative rise)",
                        k + 1,
                        self.treads[k],
                        self.treads[k + 1],
                    ),
                ));
            }
        }
        let normal = risers.iter().fold(nalgebra::Vector3::zeros(), |acc, f| {
            acc + f.normal.into_inner()
        });
        let horizontal = normal - up.into_inner() * normal.dot(&up);
        let (Some(first), Some(last)) = (risers.first(), risers.last()) else {
            return Ok(());
        };
        let along = last.center_m - first.center_m;
        let Some(mut forward) = nalgebra::Unit::try_new(horizontal, 1e-6) else {
            return Err(ConfigError::new(
                "stairs.risers",
                face_list(&self.risers),
                "risers whose normals have a common horizontal direction",
            ));
        };
        if forward.dot(&along) < 0.0 {
            forward = -forward;
        }
        for (k, pair) in risers.windows(2).enumerate() {
            let run_mm = forward.dot(&(pair[1].center_m - pair[0].center_m)) * 1e3;
            if (run_mm - self.run_mm).abs() > 1.0 {
                return Err(ConfigError::new(
                    "stairs.run_mm",
                    self.run_mm,
                    format!(
                        "the run the faces give, within 1 mm: step {} runs {run_mm:.1} mm \
                         from riser '{}' to '{}'",
                        k + 1,
                        self.risers[k],
                        self.risers[k + 1],
                    ),
                ));
            }
        }
        Ok(())
    }
}
