//! The checks a parsed URDF must pass before anything interprets it.

use std::collections::{HashMap, HashSet};

use urdf_rs::{Geometry, JointType, Robot};

use super::DescriptionError;

/// Checks `robot` (parsed from `text`) and returns the name of its root link.
pub(super) fn validate(
    robot: &Robot,
    text: &str,
    source_name: &str,
) -> Result<String, DescriptionError> {
    let locate = |element: &str, name: &str| locate(text, source_name, element, name);
    let mut link_names = HashSet::new();
    for link in &robot.links {
        if !link_names.insert(link.name.as_str()) {
            return Err(DescriptionError::NotATree {
                source_name: source_name.to_owned(),
                detail: format!("link '{}' is defined twice", link.name),
            });
        }
        check_link(link).map_err(|detail| DescriptionError::InvalidLink {
            location: locate("link", &link.name),
            link: link.name.clone(),
            detail,
        })?;
    }

    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for joint in &robot.joints {
        let location = || locate("joint", &joint.name);
        for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
            if !link_names.contains(link.as_str()) {
                return Err(DescriptionError::MissingLink {
                    location: location(),
                    joint: joint.name.clone(),
                    role,
                    link: link.clone(),
                });
            }
        }
        match joint.joint_type {
            JointType::Fixed => {}
            JointType::Revolute => check_revolute(joint, location)?,
            ref other => {
                return Err(DescriptionError::UnsupportedJoint {
                    location: location(),
                    joint: joint.name.clone(),
                    joint_type: joint_type_name(other).to_owned(),
                });
            }
        }
        if let Some(previous) = parent_of.insert(&joint.child.link, &joint.name) {
            return Err(DescriptionError::NotATree {
                source_name: source_name.to_owned(),
                detail: format!(
                    "link '{}' is the child of both joint '{previous}' and joint '{}'",
                    joint.child.link, joint.name
                ),
            });
        }
    }

    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|link| link.name.as_str())
        .filter(|name| !parent_of.contains_key(name))
        .collect();
    let [root] = roots.as_slice() else {
        return Err(DescriptionError::NotATree {
            source_name: source_name.to_owned(),
            detail: format!(
                "expected exactly one root link (a link that is no joint's child), found {}: {roots:?}",
                roots.len()
            ),
        });
    };
    // With one root and one parent per link, a cycle would leave its links unreachable.
    let mut reached = HashSet::from([*root]);
    let mut frontier = vec![*root];
    while let Some(link) = frontier.pop() {
        for joint in robot
            .joints
            .iter()
            .filter(|joint| joint.parent.link == link)
        {
            if reached.insert(&joint.child.link) {
                frontier.push(&joint.child.link);
            }
        }
    }
    if reached.len() != link_names.len() {
        let mut unreachable: Vec<&&str> = link_names.difference(&reached).collect();
        unreachable.sort();
        return Err(DescriptionError::NotATree {
            source_name: source_name.to_owned(),
            detail: format!("links {unreachable:?} are not below the root '{root}' (a cycle?)"),
        });
    }
    Ok((*root).to_owned())
}

fn check_revolute(
    joint: &urdf_rs::Joint,
    location: impl Fn() -> String,
) -> Result<(), DescriptionError> {
    let limit = &joint.limit;
    let missing = |detail: String| DescriptionError::MissingLimit {
        location: location(),
        joint: joint.name.clone(),
        detail,
    };
    if limit.lower == 0.0 && limit.upper == 0.0 && limit.effort == 0.0 && limit.velocity == 0.0 {
        return Err(missing("it has no <limit> element".to_owned()));
    }
    if !(limit.lower.is_finite() && limit.upper.is_finite() && limit.lower < limit.upper) {
        return Err(missing(format!(
            "got lower = {} rad, upper = {} rad",
            limit.lower, limit.upper
        )));
    }
    if !(limit.effort.is_finite() && limit.effort > 0.0) {
        return Err(missing(format!("got effort = {} N m", limit.effort)));
    }
    if !(limit.velocity.is_finite() && limit.velocity > 0.0) {
        return Err(missing(format!("got velocity = {} rad/s", limit.velocity)));
    }
    let [x, y, z] = joint.axis.xyz.0;
    let norm = (x * x + y * y + z * z).sqrt();
    if !(norm.is_finite() && norm > 1e-9) {
        return Err(DescriptionError::InvalidJoint {
            location: location(),
            joint: joint.name.clone(),
            detail: format!("axis ({x} {y} {z}) has no direction"),
        });
    }
    Ok(())
}

fn check_link(link: &urdf_rs::Link) -> Result<(), String> {
    let inertial = &link.inertial;
    let mass_kg = inertial.mass.value;
    if !(mass_kg.is_finite() && mass_kg >= 0.0) {
        return Err(format!(
            "mass {mass_kg} kg is not a finite non-negative number"
        ));
    }
    let i = &inertial.inertia;
    let inertia = nalgebra::Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    if inertia.iter().any(|v| !v.is_finite()) {
        return Err("inertia has a non-finite entry".to_owned());
    }
    if mass_kg > 0.0 {
        let eigen = inertia.symmetric_eigenvalues();
        let min = eigen.min();
        let sum = eigen.sum();
        // Principal moments must be positive and satisfy the triangle inequality.
        if min <= 0.0 || eigen.iter().any(|&moment| moment > sum - moment + 1e-12) {
            return Err(format!(
                "inertia with principal moments {:?} kg m^2 is not physical (all must be \
                 positive, each at most the sum of the other two)",
                eigen.as_slice()
            ));
        }
    }
    for collision in &link.collision {
        if let Geometry::Mesh { filename, .. } = &collision.geometry {
            return Err(format!(
                "collision mesh '{filename}' is not supported; use box, cylinder, capsule or sphere"
            ));
        }
    }
    Ok(())
}

fn joint_type_name(joint_type: &JointType) -> &'static str {
    match joint_type {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

/// `file:line` of the `<element name="name"` tag in `text`, or the file alone.
pub(super) fn locate(text: &str, source_name: &str, element: &str, name: &str) -> String {
    let found = text.lines().position(|line| {
        let line = line.trim_start();
        line.starts_with(&format!("<{element}"))
            && (line.contains(&format!("name=\"{name}\""))
                || line.contains(&format!("name='{name}'")))
    });
    match found {
        Some(index) => format!("{source_name}:{}", index + 1),
        None => source_name.to_owned(),
    }
}
