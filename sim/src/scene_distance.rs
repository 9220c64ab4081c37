//! Ground truth for a map: how far a point is from the nearest surface of the scene.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::shape::SharedShape;

use crate::scenario::Scene;

/// The scene's surfaces (ground plane, box faces, mesh triangles, height fields), for
/// point-to-surface distances.
#[derive(Debug, Clone)]
pub struct SceneDistance {
    ground: bool,
    boxes: Vec<(Isometry3<f64>, Vector3<f64>)>,
    /// Meshes (world frame) and height fields with their poses: distances by parry's point
    /// projection (f32, so good to about a micrometre at these ranges).
    shapes: Vec<(Pose, SharedShape)>,
}

impl SceneDistance {
    /// The surfaces of `scene`, posed as the physics world poses them.
    pub fn from_scene(scene: &Scene) -> Self {
        let boxes = scene
            .boxes
            .iter()
            .map(|b| {
                let [roll, pitch, yaw] = b.rpy_deg.map(f64::to_radians);
                let [x, y, z] = b.center_m;
                let [hx, hy, hz] = b.size_m.map(|s| s / 2.0);
                (
                    Isometry3::from_parts(
                        Translation3::new(x, y, z),
                        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
                    ),
                    Vector3::new(hx, hy, hz),
                )
            })
            .collect();
        let meshes = scene
            .meshes
            .iter()
            .map(|m| (Pose::IDENTITY, m.shape().clone()));
        let heightmaps = scene
            .heightmaps
            .iter()
            .map(|h| (h.world_from_shape(), h.shape().clone()));
        Self {
            ground: scene.ground.enabled,
            boxes,
            shapes: meshes.chain(heightmaps).collect(),
        }
    }

    /// Distance from `point_world` to the nearest scene surface, m (inside a box or a
    /// mesh, to its nearest face); infinite for an empty scene.
    pub fn distance_to_surface_m(&self, point_world: &Point3<f64>) -> f64 {
        let mut nearest = if self.ground {
            point_world.z.abs()
        } else {
            f64::INFINITY
        };
        for (world_from_box, half) in &self.boxes {
            let p = world_from_box
                .inverse_transform_point(point_world)
                .coords
                .abs();
            let q = p - half;
            let outside = q.map(|v| v.max(0.0)).norm();
            let distance = if outside > 0.0 { outside } else { -q.max() };
            nearest = nearest.min(distance);
        }
        if !self.shapes.is_empty() {
            let p = Vector::new(
                point_world.x as f32,
                point_world.y as f32,
                point_world.z as f32,
            );
            for (pose, shape) in &self.shapes {
                // Projected onto the surface (not solid): inside a rock, to its nearest face.
                let projection = shape.project_point(pose, p, false);
                nearest = nearest.min(f64::from((projection.point - p).length()));
            }
        }
        nearest
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{BoxObstacle, Scene};

    #[test]
    fn distances_to_a_box_and_the_ground() {
        let scene = Scene {
            boxes: vec![BoxObstacle {
                name: "b".into(),
                size_m: [2.0, 2.0, 2.0],
                center_m: [5.0, 0.0, 1.0],
                rpy_deg: [0.0, 0.0, 0.0],
                friction: 0.8,
                surface: Default::default(),
                face_surface: Default::default(),
            }],
            ..Scene::default()
        };
        let distance = SceneDistance::from_scene(&scene);
        let cases = [
            (Point3::new(0.0, 0.0, 0.3), 0.3),
            (Point3::new(3.5, 0.0, 1.0), 0.5),
            (Point3::new(5.0, 0.0, 1.8), 0.2),
            (Point3::new(3.0, 0.0, 3.0), 2.0f64.sqrt()),
        ];
        for (point, expected) in cases {
            let got = distance.distance_to_surface_m(&point);
            assert!(
                (got - expected).abs() < 1e-12,
                "{point:?}: {got} vs {expected}"
            );
        }
    }
}
