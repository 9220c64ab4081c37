//! The static scene as rapier colliders.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rapier3d::prelude::*;

use crate::convert;
use crate::robot_build::{ROBOT_GROUP, SCENE_GROUP};
use crate::scenario::Scene;

/// Inserts the scene's ground, boxes, meshes and height maps as fixed colliders; returns
/// each collider with its name (`ground`, or the element's). Meshes are parry triangle
/// meshes with internal edges fixed, and height maps height fields likewise, so the tracks
/// slide over the seams between triangles instead of catching on them.
pub(crate) fn build_scene(
    scene: &Scene,
    colliders: &mut ColliderSet,
) -> Vec<(ColliderHandle, String)> {
    let groups = InteractionGroups::new(SCENE_GROUP, ROBOT_GROUP, InteractionTestMode::And);
    let mut named = Vec::with_capacity(scene.boxes.len() + 1);
    if scene.ground.enabled {
        let handle = colliders.insert(
            ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(Vector::Z))
                .friction(scene.ground.friction as f32)
                .collision_groups(groups)
                .build(),
        );
        named.push((handle, "ground".to_owned()));
    }
    for obstacle in &scene.boxes {
        let [hx, hy, hz] = obstacle.size_m.map(|s| (s / 2.0) as f32);
        let [x, y, z] = obstacle.center_m;
        let [roll, pitch, yaw] = obstacle.rpy_deg.map(f64::to_radians);
        let pose = Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        let handle = colliders.insert(
            ColliderBuilder::cuboid(hx, hy, hz)
                .position(convert::pose_from_isometry(&pose))
                .friction(obstacle.friction as f32)
                .collision_groups(groups)
                .build(),
        );
        named.push((handle, obstacle.name.clone()));
    }
    for mesh in &scene.meshes {
        let handle = colliders.insert(
            ColliderBuilder::new(mesh.shape().clone())
                .friction(mesh.friction as f32)
                .collision_groups(groups)
                .build(),
        );
        named.push((handle, mesh.name.clone()));
    }
    for map in &scene.heightmaps {
        let handle = colliders.insert(
            ColliderBuilder::new(map.shape().clone())
                .position(map.world_from_shape())
                .friction(map.friction as f32)
                .collision_groups(groups)
                .build(),
        );
        named.push((handle, map.name.clone()));
    }
    named
}
