//! Ground truth for a map: how far a point is from the nearest surface of the scene.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::scenario::Scene;

/// The scene's surfaces (ground plane and box faces), for point-to-surface distances.
#[derive(Debug, Clone)]
pub struct SceneDistance {
    ground: bool,
    boxes: Vec<(Isometry3<f64>, Vector3<f64>)>,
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
        Self {
            ground: scene.ground.enabled,
            boxes,
        }
    }

    /// Distance from `point_world` to the nearest scene surface, m (inside a box, to its
    /// nearest face); infinite for an empty scene.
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
                dark: false,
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
