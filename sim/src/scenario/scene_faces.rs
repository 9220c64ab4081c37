//! The scene's faces as planar rectangles in the world: what reference points and stairs
//! are measured against.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use super::Scene;
use super::experiment::FaceRef;
use super::scene_mesh::planar_face;

/// A face of the scene in the world frame: centre, outward normal, an in-plane axis, and
/// the half extents along it and along normal x axis, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneFace {
    /// Centre of the rectangle, m.
    pub center_m: Point3<f64>,
    /// Outward unit normal.
    pub normal: Unit<Vector3<f64>>,
    /// In-plane axis u.
    pub u_axis: Unit<Vector3<f64>>,
    /// Half extent along u, m.
    pub half_u_m: f64,
    /// Half extent along v = normal x u, m.
    pub half_v_m: f64,
}

/// Half extent given to the (infinite) ground's face, m.
const GROUND_HALF_EXTENT_M: f64 = 100.0;

impl Scene {
    /// The world pose of box `name`.
    pub fn box_pose(&self, name: &str) -> Option<(Isometry3<f64>, [f64; 3])> {
        let obstacle = self.boxes.iter().find(|b| b.name == name)?;
        let [roll, pitch, yaw] = obstacle.rpy_deg.map(f64::to_radians);
        let [x, y, z] = obstacle.center_m;
        Some((
            Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(roll, pitch, yaw),
            ),
            obstacle.size_m.map(|s| s / 2.0),
        ))
    }

    /// The face `face` as a rectangle in the world; `None` if the scene lacks it.
    pub fn face(&self, face: &FaceRef) -> Option<SceneFace> {
        match face {
            FaceRef::Ground => self.ground.enabled.then(|| SceneFace {
                center_m: Point3::origin(),
                normal: Vector3::z_axis(),
                u_axis: Vector3::x_axis(),
                half_u_m: GROUND_HALF_EXTENT_M,
                half_v_m: GROUND_HALF_EXTENT_M,
            }),
            FaceRef::Mesh { .. } | FaceRef::Heightmap { .. } => self.mesh_face(face).ok(),
            FaceRef::BoxSide {
                name,
                axis,
                outward_positive,
            } => {
                let (pose, half) = self.box_pose(name)?;
                let sign = if *outward_positive { 1.0 } else { -1.0 };
                let along = |i: usize| pose.rotation * Vector3::ith(i, 1.0);
                let u = (axis + 1) % 3;
                let v = (axis + 2) % 3;
                Some(SceneFace {
                    center_m: pose * Point3::from(Vector3::ith(*axis, sign * half[*axis])),
                    normal: Unit::new_normalize(along(*axis) * sign),
                    // v = normal x u must run along the box's v axis for either sign.
                    u_axis: Unit::new_normalize(along(u) * sign),
                    half_u_m: half[u],
                    half_v_m: half[v],
                })
            }
        }
    }

    /// A mesh group's or height map's plane as a face rectangle (see [`planar_face`]);
    /// `Err` says why there is none (no such mesh, group or height map, or not planar), in
    /// words that follow the face's name.
    pub fn mesh_face(&self, face: &FaceRef) -> Result<SceneFace, String> {
        let (vertices, triangles) = match face {
            FaceRef::Mesh { mesh, group } => {
                let found = self
                    .meshes
                    .iter()
                    .find(|m| &m.name == mesh)
                    .ok_or_else(|| {
                        format!("it names mesh '{mesh}', which scene.mesh does not define")
                    })?;
                let triangles = found.group_triangles(group.as_deref()).ok_or_else(|| {
                    let groups: Vec<&str> = found.groups.iter().map(|g| g.name.as_str()).collect();
                    format!(
                        "mesh '{mesh}' has no group '{}' (its groups: {})",
                        group.as_deref().unwrap_or(""),
                        if groups.is_empty() {
                            "none".to_owned()
                        } else {
                            groups.join(", ")
                        }
                    )
                })?;
                (found.vertices_m.clone(), triangles)
            }
            FaceRef::Heightmap { name } => {
                let found = self
                    .heightmaps
                    .iter()
                    .find(|h| &h.name == name)
                    .ok_or_else(|| {
                        format!(
                            "it names height map '{name}', which scene.heightmap does not define"
                        )
                    })?;
                (found.vertices_m(), found.triangles())
            }
            _ => {
                return self
                    .face(face)
                    .ok_or_else(|| "it is not in the scene".to_owned());
            }
        };
        planar_face(&vertices, &triangles)
    }

    /// Whether `point_m` (on the face's plane) lies on the face itself, not only in its
    /// rectangle: inside one of a mesh group's triangles, seen along the normal. Box
    /// sides, the ground and (flat, so rectangular) height maps fill their rectangles.
    pub fn face_contains(&self, face: &FaceRef, point_m: &Point3<f64>) -> bool {
        let FaceRef::Mesh { mesh, group } = face else {
            return true;
        };
        let Some(found) = self.meshes.iter().find(|m| &m.name == mesh) else {
            return false;
        };
        let Some(triangles) = found.group_triangles(group.as_deref()) else {
            return false;
        };
        triangles.iter().any(|t| {
            let [a, b, c] = t.map(|i| found.vertices_m[i as usize]);
            let normal = (b - a).cross(&(c - a));
            // Inside when the point is on the inner side of each edge, seen along the
            // triangle's normal (with a micrometre of slack for points on an edge).
            [(a, b), (b, c), (c, a)]
                .iter()
                .all(|(p, q)| (q - p).cross(&(point_m - p)).dot(&normal) >= -1e-6 * normal.norm())
        })
    }

    /// Every flat face of the scene: the ground (if there is one), each box's six sides,
    /// then each planar mesh group (or planar mesh without groups) and planar height map.
    pub fn face_refs(&self) -> Vec<FaceRef> {
        let ground = self.ground.enabled.then_some(FaceRef::Ground);
        let sides = self.boxes.iter().flat_map(|obstacle| {
            (0..3).flat_map(move |axis| {
                [true, false].map(|outward_positive| FaceRef::BoxSide {
                    name: obstacle.name.clone(),
                    axis,
                    outward_positive,
                })
            })
        });
        let mesh_faces = self.meshes.iter().flat_map(|mesh| {
            let groups: Vec<Option<String>> = if mesh.groups.is_empty() {
                vec![None]
            } else {
                mesh.groups.iter().map(|g| Some(g.name.clone())).collect()
            };
            groups.into_iter().map(|group| FaceRef::Mesh {
                mesh: mesh.name.clone(),
                group,
            })
        });
        let heightmaps = self.heightmaps.iter().map(|h| FaceRef::Heightmap {
            name: h.name.clone(),
        });
        let flat: Vec<FaceRef> = mesh_faces
            .chain(heightmaps)
            .filter(|face| self.mesh_face(face).is_ok())
            .collect();
        ground.into_iter().chain(sides).chain(flat).collect()
    }

    /// A point on the face's plane and its outward normal.
    pub fn face_plane(&self, face: &FaceRef) -> Option<(Point3<f64>, Unit<Vector3<f64>>)> {
        self.face(face).map(|f| (f.center_m, f.normal))
    }
}
