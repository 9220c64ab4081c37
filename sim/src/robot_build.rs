//! The robot's rigid bodies, colliders and multibody joints, built from its description.
//!
//! Links joined by fixed joints share one rigid body (their colliders and inertials are
//! merged); each revolute joint starts a new body, joined to its parent by a multibody
//! joint whose implicit spring and damper (at the stall torque, its capped motor) are the
//! servo's position loop.

use std::collections::VecDeque;

use crawler_robot::description::{Geometry, JointType, RobotDescription, pose_to_isometry};
use crawler_robot::kinematics::ArmJoints;
use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};
use rapier3d::parry::mass_properties::MassProperties;
use rapier3d::prelude::*;

use crate::convert;
use crate::error::{Result, SimError};
use crate::scenario::PhysicsConfig;
use crate::servo::{Servo, ServoLimits};
use crate::tracks::TrackSide;

/// Collision group of every robot collider; robot colliders never touch each other.
pub const ROBOT_GROUP: Group = Group::GROUP_1;
/// Collision group of the static scene.
pub const SCENE_GROUP: Group = Group::GROUP_2;

/// Where a URDF link sits on a simulated rigid body.
#[derive(Debug, Clone)]
pub struct LinkPlacement {
    /// The URDF link name.
    pub name: String,
    /// The rigid body carrying it.
    pub body: RigidBodyHandle,
    /// The link frame in the body frame.
    pub body_from_link: Isometry3<f64>,
}

/// The robot as built into rapier's sets.
#[derive(Debug)]
pub(crate) struct BuiltRobot {
    /// The body carrying base_link (and the tracks, merged).
    pub base: RigidBodyHandle,
    /// Every URDF link and its body.
    pub links: Vec<LinkPlacement>,
    /// The arm servos in chain order (shoulder, elbow, wrist).
    pub servos: [Servo; 3],
    /// Total robot mass, kg.
    pub mass_kg: f64,
}

/// One rigid body to create: its links and, unless it is the root, the joint to its parent.
struct BodyPlan {
    world_from_body: Isometry3<f64>,
    links: Vec<(String, Isometry3<f64>)>,
    parent: Option<JointPlan>,
}

struct JointPlan {
    name: String,
    parent_body: usize,
    /// The joint frame (URDF joint origin) in the parent body's frame.
    parent_body_from_joint: Isometry3<f64>,
    axis: nalgebra::Unit<Vector3<f64>>,
    initial_rad: f64,
    limits: ServoLimits,
    damping: f64,
}

/// Builds the robot of `description` at `world_from_base`, with the arm at `arm`.
pub(crate) fn build_robot(
    description: &RobotDescription,
    world_from_base: Isometry3<f64>,
    arm: ArmJoints,
    physics: &PhysicsConfig,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
    multibody_joints: &mut MultibodyJointSet,
) -> Result<BuiltRobot> {
    let model_error = |detail: String| SimError::Model {
        source_name: description.source_name().to_owned(),
        detail,
    };
    let plans = plan_bodies(description, world_from_base, arm)?;

    let mut handles = Vec::with_capacity(plans.len());
    let mut placements = Vec::new();
    let mut mass_kg = 0.0;
    for plan in &plans {
        let mut mass = MassProperties::default();
        for (link_name, body_from_link) in &plan.links {
            let link = description
                .link(link_name)
                .ok_or_else(|| model_error(format!("link '{link_name}' vanished")))?;
            mass += link_mass_properties(link, body_from_link);
        }
        mass_kg += mass.mass() as f64;
        let body = RigidBodyBuilder::dynamic()
            .pose(convert::pose_from_isometry(&plan.world_from_body))
            .additional_mass_properties(mass)
            .can_sleep(false)
            .build();
        let handle = bodies.insert(body);
        for (link_name, body_from_link) in &plan.links {
            let link = description
                .link(link_name)
                .ok_or_else(|| model_error(format!("link '{link_name}' vanished")))?;
            let track = TrackSide::of_link(link_name);
            for collider in link_colliders(link, body_from_link, track, physics)? {
                colliders.insert_with_parent(collider, handle, bodies);
            }
            placements.push(LinkPlacement {
                name: link_name.clone(),
                body: handle,
                body_from_link: *body_from_link,
            });
        }
        handles.push(handle);
    }
    for side in [TrackSide::Left, TrackSide::Right] {
        if description.link(side.link_name()).is_none() {
            return Err(model_error(format!(
                "the simulator drives the link '{}' as a track, and the description has none",
                side.link_name()
            )));
        }
    }

    let mut servos = Vec::with_capacity(3);
    for (plan, &child) in plans.iter().zip(&handles) {
        let Some(joint) = &plan.parent else { continue };
        let align = rotation_x_to(&joint.axis);
        let frame1 =
            joint.parent_body_from_joint * Isometry3::from_parts(Default::default(), align);
        let frame2 = Isometry3::from_parts(Default::default(), align);
        let servo_gains = Servo::gains(&joint.limits, physics);
        let data = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(convert::pose_from_isometry(&frame1))
            .local_frame2(convert::pose_from_isometry(&frame2))
            .limits(
                JointAxis::AngX,
                [joint.limits.lower_rad as f32, joint.limits.upper_rad as f32],
            )
            .motor_model(JointAxis::AngX, MotorModel::ForceBased)
            .motor_max_force(JointAxis::AngX, joint.limits.effort_nm as f32)
            .build();
        let handle = multibody_joints
            .insert(handles[joint.parent_body], child, data, true)
            .ok_or_else(|| model_error(format!("joint '{}' closes a loop", joint.name)))?;
        let (multibody, link_id) = multibody_joints
            .get_mut(handle)
            .ok_or_else(|| model_error(format!("joint '{}' was not kept", joint.name)))?;
        if let Some(link) = multibody.link_mut(link_id) {
            link.joint.apply_displacement(&[joint.initial_rad as f32]);
        }
        servos.push(
            Servo::new(
                joint.name.clone(),
                handle,
                joint.limits,
                joint.initial_rad,
                joint.damping,
            )
            .with_gains(servo_gains),
        );
    }
    for servo in &servos {
        if let Some((multibody, link_id)) = multibody_joints.get_mut(servo.handle()) {
            servo.apply_joint_damping(multibody, link_id);
            multibody.forward_kinematics(bodies, true);
            multibody.update_rigid_bodies(bodies, false);
        }
    }

    let mut by_name = Vec::with_capacity(3);
    for name in ArmJoints::NAMES {
        let index = servos
            .iter()
            .position(|servo| servo.joint_name() == name)
            .ok_or_else(|| {
                model_error(format!(
                    "the arm needs a revolute joint '{name}', and there is none"
                ))
            })?;
        by_name.push(servos.swap_remove(index));
    }
    let servos: [Servo; 3] = by_name
        .try_into()
        .map_err(|_| model_error("the arm needs exactly three revolute joints".to_owned()))?;
    Ok(BuiltRobot {
        base: handles[0],
        links: placements,
        servos,
        mass_kg,
    })
}

/// Walks the link tree from the root and assigns each link to a body.
fn plan_bodies(
    description: &RobotDescription,
    world_from_base: Isometry3<f64>,
    arm: ArmJoints,
) -> Result<Vec<BodyPlan>> {
    let mut plans = vec![BodyPlan {
        world_from_body: world_from_base,
        links: Vec::new(),
        parent: None,
    }];
    let mut queue =
        VecDeque::from([(description.root_link().to_owned(), 0, Isometry3::identity())]);
    while let Some((link, body, body_from_link)) = queue.pop_front() {
        plans[body].links.push((link.clone(), body_from_link));
        for joint in description.child_joints(&link) {
            let body_from_joint = body_from_link * pose_to_isometry(&joint.origin);
            match joint.joint_type {
                JointType::Fixed => {
                    queue.push_back((joint.child.link.clone(), body, body_from_joint))
                }
                JointType::Revolute => {
                    let initial_rad = ArmJoints::NAMES
                        .iter()
                        .position(|name| *name == joint.name)
                        .map_or(0.0, |index| arm.to_array()[index]);
                    let [x, y, z] = joint.axis.xyz.0;
                    let axis = nalgebra::Unit::new_normalize(Vector3::new(x, y, z));
                    let joint_rotation = UnitQuaternion::from_axis_angle(&axis, initial_rad);
                    let world_from_child = plans[body].world_from_body
                        * body_from_joint
                        * Isometry3::from_parts(Default::default(), joint_rotation);
                    plans.push(BodyPlan {
                        world_from_body: world_from_child,
                        links: Vec::new(),
                        parent: Some(JointPlan {
                            name: joint.name.clone(),
                            parent_body: body,
                            parent_body_from_joint: body_from_joint,
                            axis,
                            initial_rad,
                            limits: ServoLimits {
                                lower_rad: joint.limit.lower,
                                upper_rad: joint.limit.upper,
                                effort_nm: joint.limit.effort,
                                velocity_radps: joint.limit.velocity,
                            },
                            damping: joint.dynamics.as_ref().map_or(0.0, |d| d.damping),
                        }),
                    });
                    queue.push_back((
                        joint.child.link.clone(),
                        plans.len() - 1,
                        Isometry3::identity(),
                    ));
                }
                // The description validated the joint types.
                _ => {
                    return Err(SimError::Model {
                        source_name: description.source_name().to_owned(),
                        detail: format!(
                            "joint '{}' has a type the simulator cannot build",
                            joint.name
                        ),
                    });
                }
            }
        }
    }
    Ok(plans)
}

/// The link's URDF inertial, expressed in its body's frame.
fn link_mass_properties(
    link: &crawler_robot::description::Link,
    body_from_link: &Isometry3<f64>,
) -> MassProperties {
    let inertial = &link.inertial;
    if inertial.mass.value <= 0.0 {
        return MassProperties::default();
    }
    let i = &inertial.inertia;
    let inertia = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    )
    .cast::<f32>();
    let local = MassProperties::with_inertia_matrix(
        Vector::ZERO,
        inertial.mass.value as f32,
        Matrix::from_cols_array(&[
            inertia[(0, 0)],
            inertia[(1, 0)],
            inertia[(2, 0)],
            inertia[(0, 1)],
            inertia[(1, 1)],
            inertia[(2, 1)],
            inertia[(0, 2)],
            inertia[(1, 2)],
            inertia[(2, 2)],
        ]),
    );
    let body_from_inertial = body_from_link * pose_to_isometry(&inertial.origin);
    local.transform_by(&convert::pose_from_isometry(&body_from_inertial))
}

/// Colliders for every collision element of `link`; massless (the body carries the URDF
/// inertials), in the robot group, tracks flagged for the belt hook.
fn link_colliders(
    link: &crawler_robot::description::Link,
    body_from_link: &Isometry3<f64>,
    track: Option<TrackSide>,
    physics: &PhysicsConfig,
) -> Result<Vec<Collider>> {
    let mut out = Vec::with_capacity(link.collision.len());
    for collision in &link.collision {
        let body_from_shape = body_from_link * pose_to_isometry(&collision.origin);
        // rapier's cylinder and capsule axis is y (capsule_z exists), URDF's is z.
        let y_to_z = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
        let (builder, body_from_collider) = match &collision.geometry {
            Geometry::Box { size } => {
                let [x, y, z] = size.0.map(|s| (s / 2.0) as f32);
                (ColliderBuilder::cuboid(x, y, z), body_from_shape)
            }
            Geometry::Cylinder { radius, length } => (
                ColliderBuilder::cylinder((length / 2.0) as f32, *radius as f32),
                body_from_shape * y_to_z,
            ),
            Geometry::Capsule { radius, length } => (
                ColliderBuilder::capsule_z((length / 2.0) as f32, *radius as f32),
                body_from_shape,
            ),
            Geometry::Sphere { radius } => (ColliderBuilder::ball(*radius as f32), body_from_shape),
            Geometry::Mesh { filename, .. } => {
                return Err(SimError::Model {
                    source_name: link.name.clone(),
                    detail: format!("mesh collision geometry '{filename}' is not supported"),
                });
            }
        };
        let mut builder = builder
            .position(convert::pose_from_isometry(&body_from_collider))
            .density(0.0)
            .collision_groups(InteractionGroups::new(
                ROBOT_GROUP,
                SCENE_GROUP,
                InteractionTestMode::And,
            ));
        builder = match track {
            Some(side) => builder
                .friction(physics.track_friction as f32)
                .user_data(side.user_data())
                .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS),
            None => builder.friction(physics.body_friction as f32),
        };
        out.push(builder.build());
    }
    Ok(out)
}

/// The rotation taking the x axis onto `axis` (a revolute joint's free axis is its
/// frames' x).
fn rotation_x_to(axis: &nalgebra::Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}
