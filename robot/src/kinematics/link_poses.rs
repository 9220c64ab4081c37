//! Every link of the robot in base_link at given arm joint angles: the links fixed to the
//! body from the URDF, the arm's links by forward kinematics. What a viewer draws when the
//! robot's true pose is unknown (on the real robot, from its measured joint angles).

use nalgebra::Isometry3;

use super::{ArmJoints, ArmModel};
use crate::description::{JointType, RobotDescription, pose_to_isometry};

/// The frame a link hangs from, by fixed joints only.
#[derive(Debug, Clone)]
enum Anchor {
    /// base_link itself.
    Base,
    /// A link of the arm's chain, by name.
    ArmLink(String),
}

/// The robot's links as rigid offsets from base_link or from an arm link.
#[derive(Debug, Clone)]
pub struct RobotLinkPoses {
    arm: ArmModel,
    links: Vec<(String, Anchor, Isometry3<f64>)>,
}

impl RobotLinkPoses {
    /// The links of `description` whose pose follows from base_link and the arm's joints
    /// (`arm`); a link below any other moving joint is left out.
    pub fn new(description: &RobotDescription, arm: &ArmModel) -> Self {
        let arm_links: Vec<String> = arm
            .link_poses(ArmJoints::default())
            .into_iter()
            .map(|(name, _)| name)
            .collect();
        let mut links = Vec::new();
        for link in description.links() {
            let mut offset = Isometry3::identity();
            let mut current = link.name.as_str();
            let anchor = loop {
                if current == "base_link" {
                    break Some(Anchor::Base);
                }
                if arm_links.iter().any(|name| name == current) {
                    break Some(Anchor::ArmLink(current.to_owned()));
                }
                match description.parent_joint(current) {
                    Some(joint) if joint.joint_type == JointType::Fixed => {
                        offset = pose_to_isometry(&joint.origin) * offset;
                        current = &joint.parent.link;
                    }
                    _ => break None,
                }
            };
            if let Some(anchor) = anchor {
                links.push((link.name.clone(), anchor, offset));
            }
        }
        Self {
            arm: arm.clone(),
            links,
        }
    }

    /// `true` when `link` moves with the arm (an arm link or one fixed to one).
    pub fn moves_with_arm(&self, link: &str) -> bool {
        self.links
            .iter()
            .any(|(name, anchor, _)| name == link && matches!(anchor, Anchor::ArmLink(_)))
    }

    /// `base_from_<link>` of every link, in the description's order, at `joints`.
    pub fn base_from_links(&self, joints: ArmJoints) -> Vec<(&str, Isometry3<f64>)> {
        let arm = self.arm.link_poses(joints);
        self.links
            .iter()
            .filter_map(|(name, anchor, offset)| {
                let base_from_anchor = match anchor {
                    Anchor::Base => Isometry3::identity(),
                    Anchor::ArmLink(link) => arm.iter().find(|(n, _)| n == link)?.1,
                };
                Some((name.as_str(), base_from_anchor * offset))
            })
            .collect()
    }
}
