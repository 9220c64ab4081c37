//! Where the scene is solid: what an exposed surface must lie outside of (coverage grids
//! count only the parts of a face that the sensor could see).

use nalgebra::Point3;
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::SharedShape;

use super::Scene;

/// How far up a ray looks for surfaces over a point, m.
const REACH_M: f32 = 1.0e3;
/// How far past a crossing the next cast starts, m.
const STEP_PAST_M: f32 = 1.0e-4;
/// Crossings counted at most (a pathological mesh cannot hold the count up).
const MAX_CROSSINGS: usize = 256;

impl Scene {
    /// Whether `point_m` (world) lies in the scene's solid: under the ground plane, inside
    /// a box, inside a mesh (behind its triangles, as their outward winding says: for an
    /// open mesh, behind the surface), or under a height map within its extent.
    pub fn is_solid_at(&self, point_m: &Point3<f64>) -> bool {
        if self.ground.enabled && point_m.z <= 0.0 {
            return true;
        }
        let in_box = self.boxes.iter().any(|obstacle| {
            let local = obstacle.world_from_box().inverse_transform_point(point_m);
            (0..3).all(|i| local[i].abs() < obstacle.size_m[i] / 2.0)
        });
        if in_box {
            return true;
        }
        let point = Vector::new(point_m.x as f32, point_m.y as f32, point_m.z as f32);
        let in_mesh = self
            .meshes
            .iter()
            .any(|mesh| crossings_above(mesh.shape(), &Pose::IDENTITY, point) % 2 == 1);
        in_mesh
            || self
                .heightmaps
                .iter()
                .any(|map| crossings_above(map.shape(), &map.world_from_shape(), point) > 0)
    }
}

/// How many times a ray up from `point` (tilted a little off the vertical, so that it
/// misses the edges of axis-aligned triangles) crosses `shape`'s surface: odd inside a
/// closed mesh, and at least once under an open surface or a height map.
fn crossings_above(shape: &SharedShape, pose: &Pose, point: Vector) -> usize {
    let direction = Vector::new(1.3e-3, 2.1e-3, 1.0).normalize();
    let mut origin = point;
    let mut crossings = 0;
    while crossings < MAX_CROSSINGS {
        let ray = Ray::new(origin, direction);
        let Some(time) = shape.cast_ray(pose, &ray, REACH_M, false) else {
            break;
        };
        crossings += 1;
        origin = ray.point_at(time + STEP_PAST_M);
    }
    crossings
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use nalgebra::Point3;

    use crate::scenario::Scenario;

    fn scenario(scene: &str) -> Scenario {
        let text = format!("name = \"t\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n{scene}");
        let source = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/inline.toml");
        Scenario::from_toml_str(&text, &source).unwrap_or_else(|err| panic!("{err}"))
    }

    #[test]
    fn points_inside_boxes_meshes_and_under_height_maps_are_solid() {
        let scene = scenario(
            "[[scene.box]]\nname = \"slab\"\nsize_m = [0.2, 0.2, 0.1]\ncenter_m = [-1.0, 0.0, 0.05]\n\
             [[scene.mesh]]\nname = \"block\"\nfile = \"meshes/block.obj\"\nposition_m = [1.0, 0.0, 0.0]\n\
             [[scene.heightmap]]\nname = \"hill\"\nheights_m = [[0.2, 0.2], [0.2, 0.2]]\n\
             size_x_m = 0.4\nsize_y_m = 0.4\ncenter_m = [0.0, 1.0, 0.0]\n",
        )
        .scene;
        let solid = |x: f64, y: f64, z: f64| scene.is_solid_at(&Point3::new(x, y, z));
        assert!(solid(0.0, 0.0, -0.01), "under the ground");
        assert!(!solid(0.0, 0.0, 0.01), "above the ground");
        assert!(
            solid(-1.0, 0.0, 0.05) && !solid(-1.0, 0.0, 0.15),
            "the slab"
        );
        // The block is 0.3 x 0.6 m, 0.25 m high over x 0.95..1.15.
        assert!(solid(1.05, 0.0, 0.1) && !solid(1.05, 0.0, 0.3), "the block");
        assert!(!solid(1.05, 0.5, 0.1), "beside the block");
        assert!(solid(0.0, 1.0, 0.1) && !solid(0.0, 1.0, 0.3), "the hill");
        assert!(!solid(0.5, 1.0, 0.1), "beside the hill");
    }
}
