//! Where a rig stands: the robot placed back from the scenario's start along its heading,
//! settled on the ground by the physics, its distance from the border, and its body as
//! something the sensors cannot see through.

use crawler_robot::description::{RobotDescription, bounding_box_size_m, pose_to_isometry};
use crawler_robot::sensing::TiltEstimate;
use crawler_sim::SimWorld;
use crawler_sim::scenario::{BoxObstacle, FaceRef};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::error::{Error, Result};
use crate::session::{LANDING, Loaded};

/// Smallest cosine between the robot's heading and the border's normal: a border face
/// more nearly parallel to the heading is refused.
const MIN_BORDER_CLOSING: f64 = 0.1;

/// The robot settled at one stand.
#[derive(Debug)]
pub struct Stand {
    /// The settled world, for clearance checks.
    pub world: SimWorld,
    /// base_link in the world, settled.
    pub world_from_base: Isometry3<f64>,
    /// From the robot's front to the border's plane along its heading, m (negative: the
    /// front overhangs the border); `None` without a border.
    pub border_distance_m: Option<f64>,
    /// The scene with the robot's body (base_link and the links fixed to it) added as
    /// boxes: what the sensors cast against.
    pub scene_with_body: crawler_sim::scenario::Scene,
}

impl Stand {
    /// Whether every one of `links` (each a robot link and its pose in base_link) is clear
    /// of the scene here.
    pub fn clear_of_scene(&self, links: &[(String, Isometry3<f64>)]) -> bool {
        links.iter().all(|(link, base_from_link)| {
            self.world
                .link_scene_contact(link, &(self.world_from_base * base_from_link))
                .is_none()
        })
    }

    /// The body tilt, exact (the compare measures the rigs' geometry, not the tilt
    /// estimate).
    pub fn tilt(&self) -> TiltEstimate {
        let (roll_rad, pitch_rad, _) = self.world_from_base.rotation.euler_angles();
        TiltEstimate {
            roll_rad,
            pitch_rad,
        }
    }
}

/// The robot of `loaded` placed `backing_m` behind the scenario's start along its heading
/// and left to land; `border`, if any, is the face whose plane the distance is measured
/// from.
pub fn stand_at(loaded: &Loaded, border: Option<&FaceRef>, backing_m: f64) -> Result<Stand> {
    let mut scenario = loaded.scenario.clone();
    let yaw = scenario.robot.rpy_deg[2].to_radians();
    scenario.robot.position_m[0] -= backing_m * yaw.cos();
    scenario.robot.position_m[1] -= backing_m * yaw.sin();
    let mut world = SimWorld::new(&scenario, &loaded.description)?;
    world.advance(LANDING)?;
    let world_from_base = world.world_from_base();
    let border_distance_m = border
        .map(|border| border_distance_m(loaded, &scenario, &world_from_base, border))
        .transpose()?;
    let mut scene_with_body = scenario.scene.clone();
    scene_with_body
        .boxes
        .extend(body_boxes(&loaded.description, &world_from_base));
    Ok(Stand {
        world,
        world_from_base,
        border_distance_m,
        scene_with_body,
    })
}

/// From the front of the robot at `world_from_base` to `border`'s plane along its
/// heading, m.
fn border_distance_m(
    loaded: &Loaded,
    scenario: &crawler_sim::scenario::Scenario,
    world_from_base: &Isometry3<f64>,
    border: &FaceRef,
) -> Result<f64> {
    let front_m = body_front_m(&loaded.description).ok_or_else(|| {
        Error::format(
            loaded.description.source_name(),
            "no collision geometry fixed to base_link gives the robot's front",
        )
    })?;
    let plane = scenario.scene.face(border).ok_or_else(|| {
        Error::setting(
            "compare.standoff.border",
            format!("'{border}' is not in the scene"),
        )
    })?;
    let front = world_from_base * Point3::new(front_m, 0.0, 0.0);
    // How far the robot must drive ahead for its front to reach the border's plane.
    let heading = world_from_base.rotation * Vector3::x();
    let closing = heading.dot(&plane.normal);
    if closing.abs() < MIN_BORDER_CLOSING {
        return Err(Error::setting(
            "compare.standoff.border",
            format!("'{border}' runs along the robot's heading; the robot never reaches it"),
        ));
    }
    Ok((plane.center_m - front).dot(&plane.normal) / closing)
}

/// Each collision shape of the links fixed to base_link, as a box in base_link: centre
/// pose and full size, m (a cylinder, capsule or sphere by its bounding box).
fn body_shapes(description: &RobotDescription) -> Vec<(Isometry3<f64>, [f64; 3])> {
    let mut shapes = Vec::new();
    for link in description.links() {
        let Some(base_from_link) = description.fixed_transform("base_link", &link.name) else {
            continue;
        };
        for collision in &link.collision {
            let Some(size) = bounding_box_size_m(&collision.geometry) else {
                continue;
            };
            shapes.push((base_from_link * pose_to_isometry(&collision.origin), size));
        }
    }
    shapes
}

/// The robot's front: the largest x in base_link of its body's shapes, m.
pub fn body_front_m(description: &RobotDescription) -> Option<f64> {
    body_shapes(description)
        .into_iter()
        .flat_map(|(pose, size)| {
            (0..8).map(move |k| {
                let corner = Vector3::from_fn(|i, _| {
                    let sign = if k & (1 << i) == 0 { -0.5 } else { 0.5 };
                    sign * size[i]
                });
                (pose * Point3::from(corner)).x
            })
        })
        .reduce(f64::max)
}

/// The body's shapes as scene boxes at `world_from_base`.
fn body_boxes(
    description: &RobotDescription,
    world_from_base: &Isometry3<f64>,
) -> Vec<BoxObstacle> {
    body_shapes(description)
        .into_iter()
        .enumerate()
        .map(|(index, (base_from_shape, size_m))| {
            let pose = world_from_base * base_from_shape;
            let (roll, pitch, yaw) = pose.rotation.euler_angles();
            BoxObstacle {
                name: format!("robot_body_{index}"),
                size_m,
                center_m: pose.translation.vector.into(),
                rpy_deg: [roll, pitch, yaw].map(f64::to_degrees),
                friction: 0.8,
                surface: Default::default(),
                face_surface: Default::default(),
            }
        })
        .collect()
}
