//! Ground truth in the robot's map frame: the frame the robot measures in is base_link at
//! the start, levelled (gravity-aligned, keeping the robot's heading). The twin knows where
//! that frame truly is, so scene faces and reference points can be put into it.

use anyhow::Context;
use crawler_robot::evaluation::Face;
use crawler_sim::scenario::{FaceRef, Scenario};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

/// Where the robot's map frame truly lies.
#[derive(Debug, Clone, Copy)]
pub struct MapTruth {
    /// The map frame in the world.
    pub world_from_map: Isometry3<f64>,
}

impl MapTruth {
    /// The levelled frame of base_link's true start pose.
    pub fn from_start(world_from_base: &Isometry3<f64>) -> Self {
        let (_, _, yaw) = world_from_base.rotation.euler_angles();
        Self {
            world_from_map: Isometry3::from_parts(
                Translation3::from(world_from_base.translation.vector),
                UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
            ),
        }
    }

    /// A world point in the map frame.
    pub fn map_point(&self, point_world: &Point3<f64>) -> Point3<f64> {
        self.world_from_map.inverse_transform_point(point_world)
    }

    /// The scene face `text` of `scenario` as an evaluation face in the map frame.
    pub fn face(&self, scenario: &Scenario, text: &str) -> anyhow::Result<Face> {
        let face_ref = FaceRef::parse(text).map_err(anyhow::Error::msg)?;
        let face = scenario
            .scene
            .face(&face_ref)
            .with_context(|| format!("face '{text}' is not in the scene"))?;
        let map_from_world = self.world_from_map.inverse();
        Face::try_new(
            text,
            map_from_world * face.center_m,
            map_from_world.rotation * face.normal,
            map_from_world.rotation * face.u_axis,
            face.half_u_m,
            face.half_v_m,
        )
        .with_context(|| format!("face '{text}'"))
    }
}
