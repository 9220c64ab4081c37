//! Clearance of the arm against the scene: would a link, placed at a given pose, overlap a
//! scene shape? The twin checks every sweep target this way before the arm moves, so a plan
//! that would drive the arm into the scene gets a clear error instead of a blocked servo.

use nalgebra::Isometry3;
use rapier3d::parry::query;

use crate::convert;
use crate::world::SimWorld;

impl SimWorld {
    /// The name of the first scene shape (`ground` or a box) that the colliders of link
    /// `link` would overlap with the link at `world_from_link`; `None` when clear, or when
    /// the robot has no such link.
    pub fn link_scene_contact(
        &self,
        link: &str,
        world_from_link: &Isometry3<f64>,
    ) -> Option<String> {
        let placement = self.link_placements().iter().find(|p| p.name == link)?;
        let body = self.bodies.get(placement.body)?;
        let world_from_body = world_from_link * placement.body_from_link.inverse();
        for &handle in body.colliders() {
            let Some(collider) = self.colliders.get(handle) else {
                continue;
            };
            let body_from_collider = collider
                .position_wrt_parent()
                .map_or_else(Isometry3::identity, convert::isometry_from_pose);
            let pose = convert::pose_from_isometry(&(world_from_body * body_from_collider));
            for (scene_handle, name) in &self.scene_colliders {
                let Some(scene) = self.colliders.get(*scene_handle) else {
                    continue;
                };
                let overlaps = query::intersection_test(
                    &pose,
                    collider.shape(),
                    scene.position(),
                    scene.shape(),
                )
                .is_ok_and(|hit| hit.intersecting);
                if overlaps {
                    return Some(name.clone());
                }
            }
        }
        None
    }
}
