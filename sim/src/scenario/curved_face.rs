//! Scene faces that are not flat (a rock, a mound of a height map, a mesh group on no
//! single plane) as their triangles: points spread over them for judging how much a cloud
//! covers, and a point's distance to them.

use nalgebra::{Point3, Unit, Vector3};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::shape::{SharedShape, TriMeshFlags};

use super::Scene;
use super::experiment::FaceRef;

/// A point standing for a small patch of a curved face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// The patch's centre, world, m.
    pub point_m: Point3<f64>,
    /// The triangle's unit normal, by its winding (a mesh file's may face either way).
    pub normal: Unit<Vector3<f64>>,
    /// The patch's area, m².
    pub area_m2: f64,
}

/// A curved face: its triangles in the world and parry's mesh of them.
#[derive(Clone)]
pub struct CurvedFace {
    triangles_m: Vec<[Point3<f64>; 3]>,
    shape: SharedShape,
}

impl std::fmt::Debug for CurvedFace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CurvedFace")
            .field("triangles", &self.triangles_m.len())
            .finish()
    }
}

impl CurvedFace {
    /// The face of `triangles` over `vertices_m` (world); `Err` is parry's reason they make
    /// no usable mesh.
    pub fn new(vertices_m: &[Point3<f64>], triangles: &[[u32; 3]]) -> Result<Self, String> {
        let corner = |i: u32| {
            vertices_m
                .get(i as usize)
                .copied()
                .ok_or_else(|| format!("a triangle names vertex {i} of {}", vertices_m.len()))
        };
        let triangles_m = triangles
            .iter()
            .map(|t| Ok([corner(t[0])?, corner(t[1])?, corner(t[2])?]))
            .collect::<Result<Vec<_>, String>>()?;
        let vertices = vertices_m
            .iter()
            .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
            .collect();
        let shape = SharedShape::trimesh_with_flags(
            vertices,
            triangles.to_vec(),
            TriMeshFlags::DELETE_DEGENERATE_TRIANGLES,
        )
        .map_err(|err| err.to_string())?;
        Ok(Self { triangles_m, shape })
    }

    /// Points spread evenly over every triangle, none further than `spacing_m` from the
    /// next: each triangle cut into k² equal ones (k its longest edge over the spacing,
    /// rounded up), one sample at each one's centroid, standing for its area.
    pub fn samples(&self, spacing_m: f64) -> Vec<SurfaceSample> {
        let mut samples = Vec::new();
        for &[a, b, c] in &self.triangles_m {
            let (ab, ac) = (b - a, c - a);
            let cross = ab.cross(&ac);
            let area_m2 = cross.norm() / 2.0;
            let Some(normal) = Unit::try_new(cross, 1e-12) else {
                continue;
            };
            let longest = ab.norm().max(ac.norm()).max((c - b).norm());
            let k = (longest / spacing_m).ceil().max(1.0) as usize;
            let piece_m2 = area_m2 / (k * k) as f64;
            let at = |s: f64, t: f64| a + ab * (s / k as f64) + ac * (t / k as f64);
            for i in 0..k {
                for j in 0..k - i {
                    let (s, t) = (i as f64, j as f64);
                    samples.push(SurfaceSample {
                        point_m: at(s + 1.0 / 3.0, t + 1.0 / 3.0),
                        normal,
                        area_m2: piece_m2,
                    });
                    if i + j + 1 < k {
                        samples.push(SurfaceSample {
                            point_m: at(s + 2.0 / 3.0, t + 2.0 / 3.0),
                            normal,
                            area_m2: piece_m2,
                        });
                    }
                }
            }
        }
        samples
    }

    /// Distance from `point_m` (world) to the nearest point of the face, m (parry's point
    /// projection, f32: good to about a micrometre at these ranges).
    pub fn distance_m(&self, point_m: &Point3<f64>) -> f64 {
        let p = Vector::new(point_m.x as f32, point_m.y as f32, point_m.z as f32);
        let projection = self.shape.project_point(&Pose::IDENTITY, p, false);
        f64::from((projection.point - p).length())
    }
}

impl Scene {
    /// Every face of a mesh group (or mesh without groups) and height map that is not flat
    /// (which [`Scene::face_refs`] leaves out), with its triangles.
    pub fn curved_faces(&self) -> Vec<(FaceRef, CurvedFace)> {
        let meshes = self.meshes.iter().flat_map(|mesh| {
            let groups: Vec<Option<&str>> = if mesh.groups.is_empty() {
                vec![None]
            } else {
                mesh.groups.iter().map(|g| Some(g.name.as_str())).collect()
            };
            groups.into_iter().filter_map(move |group| {
                let face = FaceRef::Mesh {
                    mesh: mesh.name.clone(),
                    group: group.map(str::to_owned),
                };
                let triangles = mesh.group_triangles(group)?;
                Some((face, mesh.vertices_m.clone(), triangles))
            })
        });
        let heightmaps = self.heightmaps.iter().map(|h| {
            let face = FaceRef::Heightmap {
                name: h.name.clone(),
            };
            (face, h.vertices_m(), h.triangles())
        });
        meshes
            .chain(heightmaps)
            .filter(|(face, _, _)| self.mesh_face(face).is_err())
            .filter_map(|(face, vertices, triangles)| {
                CurvedFace::new(&vertices, &triangles)
                    .ok()
                    .map(|curved| (face, curved))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_cover_a_triangle_evenly_and_sum_to_its_area() {
        let vertices = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(0.1, 0.0, 0.0),
            Point3::new(0.0, 0.05, 0.02),
        ];
        let face = CurvedFace::new(&vertices, &[[0, 1, 2]]).expect("a triangle");
        let samples = face.samples(0.01);
        let area: f64 = samples.iter().map(|s| s.area_m2).sum();
        let expected = (vertices[1] - vertices[0])
            .cross(&(vertices[2] - vertices[0]))
            .norm()
            / 2.0;
        assert!((area - expected).abs() < 1e-12, "area {area}, {expected}");
        // The longest edge, 0.114 m, in 12 pieces: 144 triangles.
        assert_eq!(samples.len(), 144);
        // Every sample on the triangle, and every point of it near a sample.
        for sample in &samples {
            assert!(face.distance_m(&sample.point_m) < 1e-6);
        }
        for (s, t) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.3, 0.3), (0.5, 0.5)] {
            let p = vertices[0] + (vertices[1] - vertices[0]) * s + (vertices[2] - vertices[0]) * t;
            let nearest = samples
                .iter()
                .map(|q| (q.point_m - p).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 0.01, "({s}, {t}): nearest sample {nearest} m");
        }
    }

    #[test]
    fn distance_to_a_face_off_it() {
        let vertices = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        let face = CurvedFace::new(&vertices, &[[0, 1, 2]]).expect("a triangle");
        let d = face.distance_m(&Point3::new(0.2, 0.2, 0.03));
        assert!((d - 0.03).abs() < 1e-6, "{d}");
    }
}
