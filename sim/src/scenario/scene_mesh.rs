//! Triangle meshes in the scene: a scenario's `[[scene.mesh]]` elements as read from their
//! files, and the rubble generator's rocks. Each is kept in the world frame with its named
//! groups, and as the parry triangle mesh every consumer (physics, ray casts, distances)
//! shares.

use std::collections::BTreeMap;

use crawler_robot::ConfigError;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rapier3d::math::Vector;
use rapier3d::parry::shape::{SharedShape, TriMeshFlags};
use serde::Deserialize;

use super::mesh_surfaces::triangle_surfaces;
use super::scene_faces::SceneFace;
use super::surface::Surface;

/// A `[[scene.mesh]]` element: a mesh file placed in the world.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshElement {
    /// A name for reports, faces (`mesh:<name>/<group>`) and the viewer.
    pub name: String,
    /// The mesh file, `.obj`, `.stl` or `.ply`, relative to the scenario's folder (as
    /// `robot.urdf` is). Triangles wound counter-clockwise seen from outside, as exporters
    /// write them: the physics keeps contacts on that side only.
    pub file: String,
    /// Where the file's origin goes in the world, m. Default the world origin.
    #[serde(default)]
    pub position_m: [f64; 3],
    /// Orientation: roll, pitch, yaw (fixed axes), deg. Default level.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    /// Scale of the file's coordinates to metres, per axis (0.001 for a file in mm).
    /// Default 1.
    #[serde(default = "unit_scale")]
    pub scale: [f64; 3],
    /// Friction coefficient. Default 0.8.
    #[serde(default = "super::scene::default_friction")]
    pub friction: f64,
    /// How it reflects the laser (see `scene.box.surface`). Default `matte`.
    #[serde(default)]
    pub surface: Surface,
    /// Groups with a surface of their own, by the file's group name (`{ top = "shiny" }`).
    /// Default none.
    #[serde(default)]
    pub group_surface: BTreeMap<String, Surface>,
}

fn unit_scale() -> [f64; 3] {
    [1.0; 3]
}

impl MeshElement {
    /// The file's frame in the world.
    pub fn world_from_file(&self) -> Isometry3<f64> {
        let [x, y, z] = self.position_m;
        let [roll, pitch, yaw] = self.rpy_deg.map(f64::to_radians);
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        )
    }

    /// `Ok`, or the error naming the field as `field` spells it.
    pub(super) fn validate(&self, field: &dyn Fn(&str) -> String) -> Result<(), ConfigError> {
        ConfigError::check_finite(&field("position_m"), &self.position_m)?;
        ConfigError::check_finite(&field("rpy_deg"), &self.rpy_deg)?;
        if !self.scale.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(ConfigError::new(
                field("scale"),
                format!("{:?}", self.scale),
                "three positive factors",
            ));
        }
        ConfigError::check_non_negative(&field("friction"), self.friction)
    }
}

/// A named set of a mesh's triangles (an OBJ group).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshGroup {
    /// The group's name in the file.
    pub name: String,
    /// Indices into the mesh's triangles.
    pub triangles: Vec<u32>,
}

/// A triangle mesh in the world.
#[derive(Debug, Clone)]
pub struct SceneMesh {
    /// The element's name (a rubble rock's is `<rubble name>_rock<k>`).
    pub name: String,
    /// Vertices in the world, m.
    pub vertices_m: Vec<Point3<f64>>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Named groups of triangles, usable as faces.
    pub groups: Vec<MeshGroup>,
    /// Friction coefficient.
    pub friction: f64,
    /// How it reflects the laser.
    pub surface: Surface,
    /// The surface of each of `shape`'s triangles where its groups have their own; empty
    /// when every triangle has `surface`.
    shape_triangle_surfaces: Vec<Surface>,
    /// The mesh as parry's triangle mesh (world frame, its own BVH), shared by the physics,
    /// the laser and the truth distances.
    shape: SharedShape,
}

/// How far a group's vertex may lie off the group's plane for the group to count as
/// planar, m: 1 mm, as a reference point may lie off its faces.
pub const PLANAR_TOLERANCE_M: f64 = 1e-3;

impl SceneMesh {
    /// A mesh from world-frame vertices and triangles. The parry mesh merges coincident
    /// vertices and fixes internal edges, so the tracks slide over the seams between
    /// triangles instead of catching on them (parry's FIX_INTERNAL_EDGES). `Err` is parry's
    /// reason the triangles make no usable mesh.
    pub fn new(
        name: String,
        vertices_m: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
        groups: Vec<MeshGroup>,
        surface: (f64, Surface),
    ) -> Result<Self, String> {
        let vertices: Vec<Vector> = vertices_m
            .iter()
            .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
            .collect();
        let flags = TriMeshFlags::FIX_INTERNAL_EDGES | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES;
        let shape = SharedShape::trimesh_with_flags(vertices, triangles.clone(), flags)
            .map_err(|err| err.to_string())?;
        let (friction, surface) = surface;
        Ok(Self {
            name,
            vertices_m,
            triangles,
            groups,
            friction,
            surface,
            shape_triangle_surfaces: Vec::new(),
            shape,
        })
    }

    /// The same mesh with the groups `by_group` names given their own surfaces; `Err`
    /// naming (as its field) a group the mesh does not have.
    pub fn with_group_surfaces(
        mut self,
        by_group: &BTreeMap<String, Surface>,
    ) -> Result<Self, ConfigError> {
        if by_group.is_empty() {
            return Ok(self);
        }
        let vertices: Vec<[f32; 3]> = self
            .vertices_m
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        self.shape_triangle_surfaces = triangle_surfaces(
            &self.shape,
            &vertices,
            &self.triangles,
            &self.groups,
            self.surface,
            by_group,
        )?;
        Ok(self)
    }

    /// The surface of each of the parry mesh's triangles (a ray hit's sub-shape) where its
    /// groups have their own; empty when every triangle has `surface`.
    pub fn shape_triangle_surfaces(&self) -> &[Surface] {
        &self.shape_triangle_surfaces
    }

    /// The parry triangle mesh, in the world frame.
    pub fn shape(&self) -> &SharedShape {
        &self.shape
    }

    /// The triangles of group `group`, or of the whole mesh for `None`; `None` if there is
    /// no such group.
    pub fn group_triangles(&self, group: Option<&str>) -> Option<Vec<[u32; 3]>> {
        match group {
            None => Some(self.triangles.clone()),
            Some(name) => {
                let group = self.groups.iter().find(|g| g.name == name)?;
                Some(
                    group
                        .triangles
                        .iter()
                        .filter_map(|&t| self.triangles.get(t as usize).copied())
                        .collect(),
                )
            }
        }
    }

    /// The lowest and highest z of the mesh, m.
    pub fn z_range_m(&self) -> (f64, f64) {
        self.vertices_m
            .iter()
            .fold((f64::MAX, f64::MIN), |(low, high), p| {
                (low.min(p.z), high.max(p.z))
            })
    }
}

/// The plane of a set of triangles as a face rectangle: the area-weighted normal, and the
/// smallest rectangle along the plane's axes (u: the world x projected into the plane, or
/// y for a plane facing along x) that holds every vertex. `Err` with the largest
/// distance off the plane when the triangles are not planar within
/// [`PLANAR_TOLERANCE_M`], or when they have no area.
pub fn planar_face(
    vertices_m: &[Point3<f64>],
    triangles: &[[u32; 3]],
) -> Result<SceneFace, String> {
    let corner = |t: &[u32; 3], k: usize| vertices_m[t[k] as usize];
    let mut normal_sum = Vector3::zeros();
    let mut area_sum = 0.0;
    let mut centroid = Vector3::zeros();
    for t in triangles {
        let (a, b, c) = (corner(t, 0), corner(t, 1), corner(t, 2));
        let cross = (b - a).cross(&(c - a));
        normal_sum += cross;
        let area = cross.norm() / 2.0;
        area_sum += area;
        centroid += (a.coords + b.coords + c.coords) / 3.0 * area;
    }
    let Some(normal) = Unit::try_new(normal_sum, 1e-12) else {
        return Err(
            "it is not planar: its triangles have no area or face every way (a closed solid \
             is not one flat face)"
                .to_owned(),
        );
    };
    let centroid = Point3::from(centroid / area_sum);
    let off_m = triangles
        .iter()
        .flatten()
        .map(|&i| (vertices_m[i as usize] - centroid).dot(&normal).abs())
        .fold(0.0_f64, f64::max);
    if off_m > PLANAR_TOLERANCE_M {
        return Err(format!(
            "it is not planar: a vertex lies {:.1} mm off its best plane (at most {:.1} mm \
             allowed)",
            off_m * 1e3,
            PLANAR_TOLERANCE_M * 1e3
        ));
    }
    let along_x = Vector3::x() - normal.into_inner() * normal.x;
    let u = Unit::try_new(along_x, 1e-6)
        .unwrap_or_else(|| Unit::new_normalize(Vector3::y() - normal.into_inner() * normal.y));
    let v = normal.cross(&u);
    let (mut u_range, mut v_range) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    for &i in triangles.iter().flatten() {
        let offset = vertices_m[i as usize] - centroid;
        let (cu, cv) = (offset.dot(&u), offset.dot(&v));
        u_range = (u_range.0.min(cu), u_range.1.max(cu));
        v_range = (v_range.0.min(cv), v_range.1.max(cv));
    }
    Ok(SceneFace {
        center_m: centroid
            + u.into_inner() * (u_range.0 + u_range.1) / 2.0
            + v * (v_range.0 + v_range.1) / 2.0,
        normal,
        u_axis: u,
        half_u_m: (u_range.1 - u_range.0) / 2.0,
        half_v_m: (v_range.1 - v_range.0) / 2.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_square_gives_its_plane_and_a_bent_one_an_error() {
        // A 2 x 1 m rectangle in the plane z = x (tilted 45 deg), two triangles.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let mut vertices = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 1.0),
            Point3::new(1.0, 2.0, 1.0),
            Point3::new(0.0, 2.0, 0.0),
        ];
        let triangles = [[0, 2, 1], [0, 3, 2]];
        let face = planar_face(&vertices, &triangles).expect("planar");
        assert!((face.normal.into_inner() - Vector3::new(s, 0.0, -s)).norm() < 1e-12);
        assert!((face.center_m - Point3::new(0.5, 1.0, 0.5)).norm() < 1e-12);
        let halves = [face.half_u_m, face.half_v_m];
        assert!((halves[0] - s).abs() < 1e-12 && (halves[1] - 1.0).abs() < 1e-12);
        vertices[2].z += 0.01;
        let message = planar_face(&vertices, &triangles).expect_err("an error");
        assert!(message.contains("not planar"), "{message}");
    }
}
