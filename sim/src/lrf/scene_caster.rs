//! Ray casting against the static scene only: the ground half-space, a parry BVH over
//! the scenario's boxes, and a second BVH over its meshes and height maps (each of which
//! has a BVH of its own triangles inside parry), built once.
//!
//! The robot's own colliders are not in it, so the sensor never sees its own body (the
//! real URG-04LX, mounted on the arm, does not either except where its field of view
//! crosses the robot; the paper's sensing modes keep it clear). Casting here instead of
//! through rapier's query pipeline also skips the collision-group filter per candidate:
//! about 50 ns a ray instead of 160 ns (DESIGN.md).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::partitioning::{Bvh, BvhBuildStrategy, BvhLeafCost};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::{Cuboid, SharedShape};

use crate::convert;
use crate::scenario::{Scene, Surface};

/// Where a ray met the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Distance from the ray origin along its (unit) direction, m.
    pub range_m: f32,
    /// Cosine of the angle between the ray and the surface normal, 0..=1 (1 head-on; 0
    /// when the origin is inside a solid and there is no normal).
    pub cos_incidence: f32,
    /// The surface's unit normal, world frame, on the side the ray came from (zero when
    /// the origin is inside a solid).
    pub normal: Vector,
    /// How the surface reflects.
    pub surface: Surface,
}

/// Where a ray (origin, 1 / direction) enters the axis-aligned box `mins..maxs`, m: negative
/// from inside, `f32::MAX` for a miss. The BVH's node test: the ray's inverse direction is
/// computed once for the whole traversal.
fn slab_entry_m(mins: Vector, maxs: Vector, origin: Vector, inverse_direction: Vector) -> f32 {
    let to_low = (mins - origin) * inverse_direction;
    let to_high = (maxs - origin) * inverse_direction;
    let entry_m = to_low.min(to_high).max_element();
    let exit_m = to_low.max(to_high).min_element();
    if exit_m >= entry_m && exit_m >= 0.0 {
        entry_m
    } else {
        f32::MAX
    }
}

impl BvhLeafCost for RayHit {
    fn cost(&self) -> f32 {
        self.range_m
    }
}

/// A box as the ray caster keeps it: centre, half extents and, unless it is level, the
/// rotation from the world into its frame.
#[derive(Debug, Clone)]
struct SceneBox {
    center: Vector,
    half_extents: Vector,
    box_from_world: Option<Rotation>,
    /// Each face's surface, in `BOX_FACE_KEYS` order (+x, -x, +y, -y, +z, -z).
    faces: [Surface; 6],
}

impl SceneBox {
    /// The ray's entry into the (solid) box within `max_range_m`, by the slab method in
    /// the box frame: the entry is where the last of the three slabs is entered, and the
    /// cosine of the incidence is the ray's component along that slab's normal.
    fn cast(&self, ray: &Ray, max_range_m: f32) -> Option<RayHit> {
        let offset = ray.origin - self.center;
        let (origin, direction) = match self.box_from_world {
            Some(rotation) => (rotation * offset, rotation * ray.dir),
            None => (offset, ray.dir),
        };
        // A zero direction component gives infinite slab distances (or NaN exactly on a
        // slab's face, which min/max skip), so a parallel ray is inside or outside that
        // slab for good.
        let inverse = direction.recip();
        let to_low = (-self.half_extents - origin) * inverse;
        let to_high = (self.half_extents - origin) * inverse;
        let entries = to_low.min(to_high);
        let exits = to_low.max(to_high);
        let entry_m = entries.max_element();
        let exit_m = exits.min_element();
        if !(exit_m >= entry_m.max(0.0) && entry_m <= max_range_m) {
            return None;
        }
        if entry_m <= 0.0 {
            // The origin is inside the box.
            return Some(RayHit {
                range_m: 0.0,
                cos_incidence: 0.0,
                normal: Vector::ZERO,
                surface: self.faces[0],
            });
        }
        let axis = if entries.x == entry_m {
            0
        } else if entries.y == entry_m {
            1
        } else {
            2
        };
        // Entering while moving along +axis is through the -axis face.
        let from_below = direction[axis] > 0.0;
        let mut normal_in_box = Vector::ZERO;
        normal_in_box[axis] = if from_below { -1.0 } else { 1.0 };
        let normal = match self.box_from_world {
            Some(rotation) => rotation.inverse() * normal_in_box,
            None => normal_in_box,
        };
        Some(RayHit {
            range_m: entry_m,
            cos_incidence: direction[axis].abs().min(1.0),
            normal,
            surface: self.faces[2 * axis + usize::from(from_below)],
        })
    }
}

/// A mesh or a height map as the ray caster keeps it: parry's shape and its pose.
#[derive(Debug, Clone)]
struct SceneShape {
    world_from_shape: Pose,
    shape: SharedShape,
    surface: Surface,
    /// The surface of each triangle where a mesh's groups have their own; empty otherwise.
    triangle_surfaces: Vec<Surface>,
}

impl SceneShape {
    /// The ray's first hit on the shape within `max_range_m` (a ray starting inside a
    /// closed mesh meets its inner side).
    fn cast(&self, ray: &Ray, max_range_m: f32) -> Option<RayHit> {
        let hit =
            self.shape
                .cast_ray_and_get_normal(&self.world_from_shape, ray, max_range_m, true)?;
        let cos = ray.dir.dot(hit.normal);
        Some(RayHit {
            range_m: hit.time_of_impact,
            cos_incidence: cos.abs().min(1.0),
            normal: if cos > 0.0 { -hit.normal } else { hit.normal },
            surface: self
                .triangle_surfaces
                .get(hit.subshape as usize)
                .copied()
                .unwrap_or(self.surface),
        })
    }
}

/// The static scene, ready for ray casts in world coordinates.
#[derive(Debug, Clone)]
pub struct SceneRayCaster {
    /// The ground half-space z <= 0, if the scene has one.
    ground: Option<Surface>,
    boxes: Vec<SceneBox>,
    /// Leaf `i` is `boxes[i]`.
    bvh: Bvh,
    /// Meshes, then height maps.
    shapes: Vec<SceneShape>,
    /// Leaf `i` is `shapes[i]`.
    shape_bvh: Bvh,
}

impl SceneRayCaster {
    /// The ground and boxes of `scene`, posed as the physics world poses them.
    pub fn from_scene(scene: &Scene) -> Self {
        let boxes: Vec<SceneBox> = scene
            .boxes
            .iter()
            .map(|obstacle| {
                let [hx, hy, hz] = obstacle.size_m.map(|s| (s / 2.0) as f32);
                let [x, y, z] = obstacle.center_m;
                let [roll, pitch, yaw] = obstacle.rpy_deg.map(f64::to_radians);
                let world_from_box = Isometry3::from_parts(
                    Translation3::new(x, y, z),
                    UnitQuaternion::from_euler_angles(roll, pitch, yaw),
                );
                let pose = convert::pose_from_isometry(&world_from_box);
                let level = obstacle.rpy_deg == [0.0; 3];
                SceneBox {
                    center: pose.translation,
                    half_extents: Vector::new(hx, hy, hz),
                    box_from_world: (!level).then_some(pose.rotation.inverse()),
                    faces: obstacle.face_surface.resolve(obstacle.surface),
                }
            })
            .collect();
        let leaves: Vec<Aabb> = boxes
            .iter()
            .map(|b| {
                let rotation = b.box_from_world.map_or(Rotation::IDENTITY, |r| r.inverse());
                Cuboid::new(b.half_extents).aabb(&Pose::from_parts(b.center, rotation))
            })
            .collect();
        let meshes = scene.meshes.iter().map(|m| SceneShape {
            world_from_shape: Pose::IDENTITY,
            shape: m.shape().clone(),
            surface: m.surface,
            triangle_surfaces: m.shape_triangle_surfaces().to_vec(),
        });
        let heightmaps = scene.heightmaps.iter().map(|h| SceneShape {
            world_from_shape: h.world_from_shape(),
            shape: h.shape().clone(),
            surface: h.surface,
            triangle_surfaces: Vec::new(),
        });
        let shapes: Vec<SceneShape> = meshes.chain(heightmaps).collect();
        let shape_leaves: Vec<Aabb> = shapes
            .iter()
            .map(|s| s.shape.compute_aabb(&s.world_from_shape))
            .collect();
        Self {
            ground: scene.ground.enabled.then_some(scene.ground.surface),
            boxes,
            bvh: Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves),
            shapes,
            shape_bvh: Bvh::from_leaves(BvhBuildStrategy::Binned, &shape_leaves),
        }
    }

    /// Number of meshes and height maps in the second BVH.
    pub fn shape_count(&self) -> usize {
        self.shapes.len()
    }

    /// Number of boxes in the BVH.
    pub fn box_count(&self) -> usize {
        self.boxes.len()
    }

    /// The nearest surface along the ray from `origin_in_world` along the unit vector
    /// `direction_in_world`, within `max_range_m`. A ray starting inside a solid hits it at
    /// range 0.
    pub fn cast_ray_in_world(
        &self,
        origin_in_world: Vector,
        direction_in_world: Vector,
        max_range_m: f32,
    ) -> Option<RayHit> {
        let ray = Ray::new(origin_in_world, direction_in_world);
        let ground = self.cast_ground(&ray, max_range_m);
        // Best-first through the BVH, within the ground's range: only a nearer box counts.
        let limit_m = ground.map_or(max_range_m, |hit| hit.range_m);
        let inverse_direction = ray.dir.recip();
        let nearest_box = self.bvh.find_best(
            limit_m,
            |node, _| slab_entry_m(node.mins(), node.maxs(), ray.origin, inverse_direction),
            |leaf, best_so_far_m| self.boxes.get(leaf as usize)?.cast(&ray, best_so_far_m),
        );
        let nearest = match nearest_box {
            Some((_, hit)) if ground.is_none_or(|g| hit.range_m < g.range_m) => Some(hit),
            _ => ground,
        };
        if self.shapes.is_empty() {
            return nearest;
        }
        let limit_m = nearest.map_or(max_range_m, |hit| hit.range_m);
        let nearest_shape = self.shape_bvh.find_best(
            limit_m,
            |node, _| slab_entry_m(node.mins(), node.maxs(), ray.origin, inverse_direction),
            |leaf, best_so_far_m| self.shapes.get(leaf as usize)?.cast(&ray, best_so_far_m),
        );
        match nearest_shape {
            Some((_, hit)) if nearest.is_none_or(|n| hit.range_m < n.range_m) => Some(hit),
            _ => nearest,
        }
    }

    fn cast_ground(&self, ray: &Ray, max_range_m: f32) -> Option<RayHit> {
        let surface = self.ground?;
        let height_m = ray.origin.z;
        if height_m <= 0.0 {
            // Inside (or on) the solid ground.
            return Some(RayHit {
                range_m: 0.0,
                cos_incidence: 0.0,
                normal: Vector::ZERO,
                surface,
            });
        }
        let down = -ray.dir.z;
        if down <= 0.0 {
            return None;
        }
        let range_m = height_m / down;
        (range_m <= max_range_m).then_some(RayHit {
            range_m,
            cos_incidence: down.min(1.0),
            normal: Vector::Z,
            surface,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{BoxObstacle, FaceSurfaces, Scene};

    fn wall(name: &str, center_m: [f64; 3], yaw_deg: f64, dark: bool) -> BoxObstacle {
        BoxObstacle {
            name: name.into(),
            size_m: [0.1, 4.0, 2.0],
            center_m,
            rpy_deg: [0.0, 0.0, yaw_deg],
            friction: 0.8,
            surface: if dark { Surface::Dark } else { Surface::Matte },
            face_surface: Default::default(),
        }
    }

    fn scene(boxes: Vec<BoxObstacle>) -> Scene {
        Scene {
            boxes,
            ..Scene::default()
        }
    }

    #[test]
    fn the_nearest_of_two_walls_is_hit_head_on() {
        let caster = SceneRayCaster::from_scene(&scene(vec![
            wall("far", [3.05, 0.0, 1.0], 0.0, false),
            wall("near", [1.05, 0.0, 1.0], 0.0, true),
        ]));
        let hit = caster
            .cast_ray_in_world(Vector::new(0.0, 0.0, 0.5), Vector::X, 10.0)
            .expect("a hit");
        assert!((hit.range_m - 1.0).abs() < 1e-5, "{hit:?}");
        assert!((hit.cos_incidence - 1.0).abs() < 1e-6, "{hit:?}");
        assert_eq!(hit.surface, Surface::Dark);
    }

    #[test]
    fn a_turned_wall_gives_its_incidence() {
        // A wall turned 30 deg about z: a ray along x meets it 30 deg off its normal.
        let caster =
            SceneRayCaster::from_scene(&scene(vec![wall("w", [2.0, 0.0, 1.0], 30.0, false)]));
        let hit = caster
            .cast_ray_in_world(Vector::new(0.0, 0.0, 0.5), Vector::X, 10.0)
            .expect("a hit");
        let expected_m = 2.0 - 0.05 / 30f32.to_radians().cos();
        assert!((hit.range_m - expected_m).abs() < 1e-5, "{hit:?}");
        let incidence_deg = hit.cos_incidence.acos().to_degrees();
        assert!((incidence_deg - 30.0).abs() < 0.01, "{incidence_deg}");
    }

    #[test]
    fn the_ground_is_hit_at_height_over_sine_of_depression() {
        let caster = SceneRayCaster::from_scene(&Scene::default());
        let depression = 20f32.to_radians();
        let direction = Vector::new(depression.cos(), 0.0, -depression.sin());
        let hit = caster
            .cast_ray_in_world(Vector::new(0.0, 0.0, 0.3), direction, 10.0)
            .expect("a hit");
        assert!(
            (hit.range_m - 0.3 / depression.sin()).abs() < 1e-5,
            "{hit:?}"
        );
        let incidence_deg = hit.cos_incidence.acos().to_degrees();
        assert!((incidence_deg - 70.0).abs() < 0.01, "{incidence_deg}");
        assert_eq!(
            caster.cast_ray_in_world(Vector::new(0.0, 0.0, 0.3), Vector::X, 10.0),
            None,
            "a level ray never meets the ground"
        );
        assert_eq!(
            caster.cast_ray_in_world(Vector::new(0.0, 0.0, 0.3), direction, 0.5),
            None,
            "the ground beyond the limit"
        );
    }

    #[test]
    fn a_face_with_its_own_surface_is_told_apart_with_its_normal() {
        let mut turned = wall("w", [2.0, 0.0, 1.0], 30.0, false);
        turned.face_surface =
            FaceSurfaces([("-x".to_owned(), Surface::Shiny)].into_iter().collect());
        let caster = SceneRayCaster::from_scene(&scene(vec![turned]));
        let hit = caster
            .cast_ray_in_world(Vector::new(0.0, 0.0, 0.5), Vector::X, 10.0)
            .expect("a hit");
        assert_eq!(hit.surface, Surface::Shiny, "{hit:?}");
        let yaw = 30f32.to_radians();
        let expected = Vector::new(-yaw.cos(), -yaw.sin(), 0.0);
        assert!((hit.normal - expected).length() < 1e-5, "{hit:?}");
        // From behind, the +x face: the box's own surface.
        let back = caster
            .cast_ray_in_world(Vector::new(4.0, 0.0, 0.5), -Vector::X, 10.0)
            .expect("a hit");
        assert_eq!(back.surface, Surface::Matte, "{back:?}");
        assert!(back.normal.dot(Vector::X) > 0.8, "{back:?}");
    }

    #[test]
    fn a_mesh_groups_surface_is_the_one_its_triangles_are_hit_with() {
        use crate::scenario::{MeshGroup, SceneMesh};
        use nalgebra::Point3;
        // Two wall quads at x = 2, one left (y > 0) and one right (y < 0) of the x axis, and
        // a degenerate triangle first, which the parry mesh drops (so its triangle numbers
        // are not the file's).
        let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        let vertices = vec![
            p(2.0, 0.1, 0.0),
            p(2.0, 1.0, 0.0),
            p(2.0, 1.0, 1.0),
            p(2.0, 0.1, 1.0),
            p(2.0, -1.0, 0.0),
            p(2.0, -0.1, 0.0),
            p(2.0, -0.1, 1.0),
            p(2.0, -1.0, 1.0),
        ];
        let triangles = vec![[0, 0, 1], [0, 2, 1], [0, 3, 2], [4, 6, 5], [4, 7, 6]];
        let groups = vec![
            MeshGroup {
                name: "left".into(),
                triangles: vec![1, 2],
            },
            MeshGroup {
                name: "right".into(),
                triangles: vec![3, 4],
            },
        ];
        let mesh = SceneMesh::new(
            "w".into(),
            vertices,
            triangles,
            groups,
            (0.8, Surface::Matte),
        )
        .expect("a mesh");
        let shiny_left = [("left".to_owned(), Surface::Shiny)].into_iter().collect();
        let mesh = mesh.with_group_surfaces(&shiny_left).expect("its groups");
        let caster = SceneRayCaster::from_scene(&Scene {
            meshes: vec![mesh.clone()],
            ..Scene::default()
        });
        let hit_at = |y: f32| {
            caster
                .cast_ray_in_world(Vector::new(0.0, y, 0.5), Vector::X, 10.0)
                .expect("a hit")
        };
        assert_eq!(hit_at(0.5).surface, Surface::Shiny);
        assert_eq!(hit_at(-0.5).surface, Surface::Matte);
        assert!((hit_at(0.5).range_m - 2.0).abs() < 1e-5);
        let unknown = [("top".to_owned(), Surface::Dark)].into_iter().collect();
        let message = mesh
            .with_group_surfaces(&unknown)
            .expect_err("no such group")
            .to_string();
        assert!(
            message.contains("no group 'top'") && message.contains("left, right"),
            "{message}"
        );
    }

    #[test]
    fn a_ray_from_inside_a_box_hits_at_zero() {
        let caster =
            SceneRayCaster::from_scene(&scene(vec![wall("w", [0.0, 0.0, 1.0], 0.0, false)]));
        let hit = caster
            .cast_ray_in_world(Vector::new(0.0, 0.0, 0.5), Vector::X, 10.0)
            .expect("a hit");
        assert_eq!(hit.range_m, 0.0, "{hit:?}");
    }
}
