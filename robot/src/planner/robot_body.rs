//! The robot's own body as the planner keeps the arm clear of it and of what the scans have
//! measured: every link's collision shapes from the description, each as the box that
//! bounds it, and the arm's path to a view checked against both.

use nalgebra::{Isometry3, Point3, Vector3};

use super::coverage_map::{CoverageMap, VoxelState};
use crate::description::{RobotDescription, bounding_box_size_m, pose_to_isometry};
use crate::kinematics::{ArmJoints, ArmModel, RobotLinkPoses};

/// Most degrees any joint turns between two checked poses of a move.
const PATH_STEP_DEG: f64 = 2.0;

/// One collision shape of a link, as its bounding box.
#[derive(Debug, Clone)]
struct LinkBox {
    link: String,
    link_from_box: Isometry3<f64>,
    half_m: Vector3<f64>,
    /// It moves with the arm.
    on_arm: bool,
    /// It hangs from the body (the arm's first link): never checked against the body,
    /// which carries its joint.
    on_body_joint: bool,
}

/// What an arm pose would touch.
#[derive(Debug, Clone, PartialEq)]
pub enum ArmContact {
    /// An arm link would enter a link of the body.
    Body {
        /// The arm's link.
        link: String,
        /// The body's link.
        body_link: String,
    },
    /// An arm link would come nearer than the clearance to a measured surface.
    Measured {
        /// The arm's link.
        link: String,
        /// The measured voxel's point, map frame, m.
        point_m: Point3<f64>,
    },
    /// An arm link, with its clearance, would reach below what any beam has seen of the
    /// space under it (something there may stand up to it).
    Unseen {
        /// The arm's link.
        link: String,
        /// The point, map frame, m.
        point_m: Point3<f64>,
    },
}

impl std::fmt::Display for ArmContact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Body { link, body_link } => write!(f, "link '{link}' would enter '{body_link}'"),
            Self::Measured { link, point_m } => write!(
                f,
                "link '{link}' would pass a measured surface at ({:.3}, {:.3}, {:.3}) m",
                point_m.x, point_m.y, point_m.z
            ),
            Self::Unseen { link, point_m } => write!(
                f,
                "link '{link}' would reach unseen space at ({:.3}, {:.3}, {:.3}) m",
                point_m.x, point_m.y, point_m.z
            ),
        }
    }
}

/// The robot's links as boxes, and how near the arm may come to what it measured.
#[derive(Debug, Clone)]
pub struct RobotBody {
    poses: RobotLinkPoses,
    boxes: Vec<LinkBox>,
    clearance_m: f64,
}

impl RobotBody {
    /// The links of `description` with the arm of `arm`, each collision shape as its
    /// bounding box (a mesh, which the robot side does not load, is left out); the arm keeps
    /// `clearance_m` from every measured surface.
    pub fn new(description: &RobotDescription, arm: &ArmModel, clearance_m: f64) -> Self {
        let poses = RobotLinkPoses::new(description, arm);
        let mut boxes = Vec::new();
        for link in description.links() {
            let on_arm = poses.moves_with_arm(&link.name);
            let on_body_joint = on_arm
                && description
                    .parent_joint(&link.name)
                    .is_some_and(|joint| !poses.moves_with_arm(&joint.parent.link));
            for collision in &link.collision {
                let Some(size_m) = bounding_box_size_m(&collision.geometry) else {
                    continue;
                };
                let half_m = Vector3::from(size_m) / 2.0;
                boxes.push(LinkBox {
                    link: link.name.clone(),
                    link_from_box: pose_to_isometry(&collision.origin),
                    half_m,
                    on_arm,
                    on_body_joint,
                });
            }
        }
        Self {
            poses,
            boxes,
            clearance_m: clearance_m.max(0.0),
        }
    }

    /// How near the arm may come to a measured surface, m.
    pub fn clearance_m(&self) -> f64 {
        self.clearance_m
    }

    /// Points (base_link) filling the boxes of the links that do not move with the arm, no
    /// further apart than `spacing_m`: where the robot's own body stops its laser's beams.
    pub fn fixed_points(&self, spacing_m: f64) -> Vec<Point3<f64>> {
        let base_from_links = self.poses.base_from_links(ArmJoints::default());
        let mut points = Vec::new();
        for part in self.boxes.iter().filter(|part| !part.on_arm) {
            let Some((_, base_from_link)) =
                base_from_links.iter().find(|(name, _)| *name == part.link)
            else {
                continue;
            };
            let base_from_box = base_from_link * part.link_from_box;
            points.extend(box_lattice(&part.half_m, spacing_m).map(|point| base_from_box * point));
        }
        points
    }

    /// What the arm at `joints` would touch: a link of the body, or a measured voxel of
    /// `map` within the clearance of an arm link (the robot at `map_from_base`), or it
    /// would reach, with its clearance, lower than any beam has seen in the column under
    /// it; `None` when clear. Voxels inside the body's own boxes (grown by the clearance)
    /// are the robot itself seen by its laser, not obstacles; the space over its body is
    /// its own and counts as seen.
    pub fn contact_at(
        &self,
        joints: ArmJoints,
        map: &CoverageMap,
        map_from_base: &Isometry3<f64>,
    ) -> Option<ArmContact> {
        let base_from_links = self.poses.base_from_links(joints);
        let base_from_box = |part: &LinkBox| {
            base_from_links
                .iter()
                .find(|(name, _)| *name == part.link)
                .map(|(_, base_from_link)| base_from_link * part.link_from_box)
        };
        let body: Vec<(&LinkBox, Isometry3<f64>)> = self
            .boxes
            .iter()
            .filter(|part| !part.on_arm)
            .filter_map(|part| Some((part, base_from_box(part)?)))
            .collect();
        let spacing_m = map.voxel_m();
        for part in self.boxes.iter().filter(|part| part.on_arm) {
            let Some(base_from_part) = base_from_box(part) else {
                continue;
            };
            // The link itself against the body.
            if !part.on_body_joint {
                for point in box_lattice(&part.half_m, spacing_m) {
                    let in_base = base_from_part * point;
                    if let Some((body_part, _)) = body.iter().find(|(body_part, base_from_body)| {
                        inside(base_from_body, &body_part.half_m, &in_base, 0.0)
                    }) {
                        return Some(ArmContact::Body {
                            link: part.link.clone(),
                            body_link: body_part.link.clone(),
                        });
                    }
                }
            }
            // The link grown by the clearance against the measured surfaces.
            let grown = part.half_m.add_scalar(self.clearance_m);
            for point in box_lattice(&grown, spacing_m) {
                let in_base = base_from_part * point;
                let own = body.iter().any(|(body_part, base_from_body)| {
                    inside(
                        base_from_body,
                        &body_part.half_m,
                        &in_base,
                        self.clearance_m,
                    )
                });
                if own {
                    continue;
                }
                let in_map = map_from_base * in_base;
                let unseen = || {
                    map.seen_at_or_below(&in_map) != Some(true)
                        && !body.iter().any(|(body_part, base_from_body)| {
                            over(
                                base_from_body,
                                &body_part.half_m,
                                &in_base,
                                self.clearance_m,
                            )
                        })
                };
                match map.state_at(&in_map) {
                    Some(VoxelState::Measured) => {
                        return Some(ArmContact::Measured {
                            link: part.link.clone(),
                            point_m: in_map,
                        });
                    }
                    Some(VoxelState::Free) => {}
                    Some(VoxelState::Unknown) | None if unseen() => {
                        return Some(ArmContact::Unseen {
                            link: part.link.clone(),
                            point_m: in_map,
                        });
                    }
                    Some(VoxelState::Unknown) | None => {}
                }
            }
        }
        None
    }

    /// What the arm would touch on its way from `from` to `to`, each joint turning at its
    /// rated speed (so the faster or shorter turns end first, as the servos move), checked
    /// every [`PATH_STEP_DEG`] of the widest turn, both ends included. A move that starts
    /// in contact (the arm parked against its body) may leave it: the poses before the arm
    /// first comes clear are not held against it.
    pub fn contact_on_move(
        &self,
        arm: &ArmModel,
        from: ArmJoints,
        to: ArmJoints,
        map: &CoverageMap,
        map_from_base: &Isometry3<f64>,
    ) -> Option<ArmContact> {
        let limits = arm.joint_limits();
        let (from, to) = (from.to_array(), to.to_array());
        let turn_s: [f64; 3] =
            std::array::from_fn(|i| (to[i] - from[i]).abs() / limits[i].velocity_radps.max(1e-6));
        let widest_deg = (0..3)
            .map(|i| (to[i] - from[i]).abs().to_degrees())
            .fold(0.0, f64::max);
        let steps = (widest_deg / PATH_STEP_DEG).ceil().max(1.0) as usize;
        let total_s = turn_s.iter().copied().fold(0.0, f64::max);
        let mut leaving = true;
        for step in 0..=steps {
            let t_s = total_s * step as f64 / steps as f64;
            let joints: [f64; 3] = std::array::from_fn(|i| {
                let done = if turn_s[i] > 0.0 {
                    (t_s / turn_s[i]).min(1.0)
                } else {
                    1.0
                };
                from[i] + (to[i] - from[i]) * done
            });
            match self.contact_at(ArmJoints::from_array(joints), map, map_from_base) {
                Some(contact) if !leaving || step == steps => return Some(contact),
                Some(_) => {}
                None => leaving = false,
            }
        }
        None
    }
}

/// `true` when `point` (base_link) lies within `margin_m` of the box of half extents
/// `half_m` at `base_from_box`.
fn inside(
    base_from_box: &Isometry3<f64>,
    half_m: &Vector3<f64>,
    point: &Point3<f64>,
    margin_m: f64,
) -> bool {
    let height = -(half_m.z + margin_m)..=half_m.z + margin_m;
    within(base_from_box, half_m, point, margin_m, height)
}

/// `true` when `point` (base_link) lies over the box of half extents `half_m` at
/// `base_from_box`, within `margin_m` of its sides, anywhere above its bottom.
fn over(
    base_from_box: &Isometry3<f64>,
    half_m: &Vector3<f64>,
    point: &Point3<f64>,
    margin_m: f64,
) -> bool {
    within(
        base_from_box,
        half_m,
        point,
        margin_m,
        -half_m.z..=f64::INFINITY,
    )
}

/// `true` when `point` (base_link), in the frame of the box of half extents `half_m` at
/// `base_from_box`, lies within `margin_m` of its sides (x, y) and at a height (z) in
/// `height_m`.
fn within(
    base_from_box: &Isometry3<f64>,
    half_m: &Vector3<f64>,
    point: &Point3<f64>,
    margin_m: f64,
    height_m: std::ops::RangeInclusive<f64>,
) -> bool {
    let local = base_from_box.inverse_transform_point(point);
    (0..2).all(|axis| local[axis].abs() <= half_m[axis] + margin_m) && height_m.contains(&local.z)
}

/// Points filling the box of half extents `half_m` (its own frame) no further apart than
/// `spacing_m` along each axis, its corners and faces included.
fn box_lattice(half_m: &Vector3<f64>, spacing_m: f64) -> impl Iterator<Item = Point3<f64>> {
    let counts: [usize; 3] =
        std::array::from_fn(|axis| (2.0 * half_m[axis] / spacing_m).ceil().max(1.0) as usize + 1);
    let half = *half_m;
    let coordinate = move |axis: usize, index: usize| {
        -half[axis] + 2.0 * half[axis] * index as f64 / (counts[axis] - 1) as f64
    };
    (0..counts[0]).flat_map(move |i| {
        (0..counts[1]).flat_map(move |j| {
            (0..counts[2])
                .map(move |k| Point3::new(coordinate(0, i), coordinate(1, j), coordinate(2, k)))
        })
    })
}
