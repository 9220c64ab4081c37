//! The robot description: the URDF read once, checked once, and shared by the simulator and
//! the robot-side kinematics.
//!
//! Parsing gives urdf-rs's faithful data model; [`RobotDescription`] adds the checks that
//! code interpreting it relies on (a tree of known links, supported joint types, usable
//! limits, physical inertials), each failure naming the file, line and element.

mod error;
mod validate;

use std::path::Path;

pub use error::DescriptionError;
pub use urdf_rs::{Geometry, Joint, JointType, Link, Pose};

/// A validated URDF robot.
#[derive(Debug, Clone)]
pub struct RobotDescription {
    source_name: String,
    text: String,
    robot: urdf_rs::Robot,
    root_link: String,
}

impl RobotDescription {
    /// Reads and validates the URDF at `path`.
    pub fn read_file(path: impl AsRef<Path>) -> Result<Self, DescriptionError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|err| DescriptionError::Io {
            path: path.display().to_string(),
            err,
        })?;
        Self::from_str(&text, &path.display().to_string())
    }

    /// Parses and validates URDF text; `source_name` (a path, or a label for inline text)
    /// is what error messages name.
    pub fn from_str(text: &str, source_name: &str) -> Result<Self, DescriptionError> {
        let robot = urdf_rs::read_from_string(text).map_err(|err| DescriptionError::Parse {
            source_name: source_name.to_owned(),
            message: err.to_string(),
        })?;
        let root_link = validate::validate(&robot, text, source_name)?;
        Ok(Self {
            source_name: source_name.to_owned(),
            text: text.to_owned(),
            robot,
            root_link,
        })
    }

    /// Changes the origin of joint `name` by `change` (a robot built off its description:
    /// the twin's kinematic errors); `false` if there is no such joint. The change keeps the
    /// tree, so the description stays valid.
    pub fn adjust_joint_origin(&mut self, name: &str, change: impl FnOnce(&mut Pose)) -> bool {
        match self
            .robot
            .joints
            .iter_mut()
            .find(|joint| joint.name == name)
        {
            Some(joint) => {
                change(&mut joint.origin);
                true
            }
            None => false,
        }
    }

    /// Where the description came from, as error messages name it.
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// `file:line` of the `<element name="name"` tag (`element` is `link` or `joint`), or
    /// the file alone when the tag cannot be found: where an error about it should point.
    pub fn location_of(&self, element: &str, name: &str) -> String {
        validate::locate(&self.text, &self.source_name, element, name)
    }

    /// The URDF text as read (before any [`Self::adjust_joint_origin`]): what a ROS
    /// `/robot_description` carries.
    pub fn urdf_text(&self) -> &str {
        &self.text
    }

    /// The robot's name attribute.
    pub fn name(&self) -> &str {
        &self.robot.name
    }

    /// The one link that is no joint's child.
    pub fn root_link(&self) -> &str {
        &self.root_link
    }

    /// Every link, in file order.
    pub fn links(&self) -> &[Link] {
        &self.robot.links
    }

    /// Every joint, in file order.
    pub fn joints(&self) -> &[Joint] {
        &self.robot.joints
    }

    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.robot.links.iter().find(|link| link.name == name)
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.robot.joints.iter().find(|joint| joint.name == name)
    }

    /// The joint whose child is `link`, `None` for the root.
    pub fn parent_joint(&self, link: &str) -> Option<&Joint> {
        self.robot
            .joints
            .iter()
            .find(|joint| joint.child.link == link)
    }

    /// The joints whose parent is `link`, in file order.
    pub fn child_joints<'a>(&'a self, link: &'a str) -> impl Iterator<Item = &'a Joint> + 'a {
        self.robot
            .joints
            .iter()
            .filter(move |joint| joint.parent.link == link)
    }

    /// The joints from `from` down to `to`, in order; `None` if `to` is not below `from`.
    pub fn chain(&self, from: &str, to: &str) -> Option<Vec<&Joint>> {
        let mut chain = Vec::new();
        let mut link = to;
        while link != from {
            let joint = self.parent_joint(link)?;
            chain.push(joint);
            link = &joint.parent.link;
        }
        chain.reverse();
        Some(chain)
    }
}

impl RobotDescription {
    /// `from_from_to`: the frame of link `to` in link `from`, when only fixed joints lie
    /// between them (a sensor mount, the body's upper surface); `None` otherwise.
    pub fn fixed_transform(&self, from: &str, to: &str) -> Option<nalgebra::Isometry3<f64>> {
        let chain = self.chain(from, to)?;
        chain
            .iter()
            .try_fold(nalgebra::Isometry3::identity(), |acc, joint| {
                (joint.joint_type == JointType::Fixed)
                    .then(|| acc * pose_to_isometry(&joint.origin))
            })
    }
}

/// The full size (x, y, z in the shape's frame) of the box bounding a collision shape, m:
/// a cylinder's or capsule's along its z axis, a sphere's cube; `None` for a mesh, which
/// is not loaded here.
pub fn bounding_box_size_m(geometry: &Geometry) -> Option<[f64; 3]> {
    match geometry {
        Geometry::Box { size } => Some(size.0),
        Geometry::Cylinder { radius, length } => Some([2.0 * radius, 2.0 * radius, *length]),
        Geometry::Capsule { radius, length } => {
            Some([2.0 * radius, 2.0 * radius, length + 2.0 * radius])
        }
        Geometry::Sphere { radius } => Some([2.0 * radius; 3]),
        Geometry::Mesh { .. } => None,
    }
}

/// The rigid transform of a URDF `<origin>`: translation, then fixed-axis roll, pitch, yaw.
pub fn pose_to_isometry(pose: &Pose) -> nalgebra::Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [roll, pitch, yaw] = pose.rpy.0;
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(x, y, z),
        nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

#[cfg(test)]
mod tests;
