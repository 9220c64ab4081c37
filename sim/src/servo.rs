//! An RC servo on a multibody joint: it moves toward its commanded angle at no more than
//! its rated speed, pushing with no more than its rated torque.
//!
//! The speed limit is a setpoint that moves toward the command (as a servo's internal
//! controller effectively does) by [`ServoResponse`]: at the rated speed, or with a time
//! constant (`physics.servo_response_s`) at its error over that time below the rated
//! speed. Between it and the joint a PD law (N m/rad, N m s/rad) plays the servo's
//! position loop, capped at the stall torque.
//!
//! Below the stall torque the PD law is the multibody joint's own implicit spring and
//! damper, integrated with the generalised dynamics: `k (s - q) + d (s' - q')` is a spring
//! of stiffness `k` toward `s + (d / k) s'` and a damper `d`, and a static load bends it by
//! exactly `tau / k`. As a motor constraint, solved once per substep ahead of the tracks'
//! contacts, the same law came out up to a third softer at the 2 ms substeps of an 8 ms
//! step. At the stall torque the motor constraint takes over, its impulse capped in every
//! substep.
//!
//! A real servo errs ([`ServoErrors`], from the error profile): it drives to its command
//! plus its neutral's offset; it stops once the command is within half its dead band, so
//! it rests short of the command on the side it came from; and its link hangs in the gear
//! play on the side the gravity load pushes it. Its position loop's finite stiffness lets
//! the load bend it (sag). An error-free servo is the ideal twin's.

use crawler_robot::kinematics::ServoResponse;
use rapier3d::prelude::*;

use crate::profile::ServoErrors;
use crate::scenario::PhysicsConfig;

/// A servo's ratings, from the URDF joint `<limit>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoLimits {
    /// Lowest angle, rad.
    pub lower_rad: f64,
    /// Highest angle, rad.
    pub upper_rad: f64,
    /// Stall torque, N m.
    pub effort_nm: f64,
    /// No-load speed, rad/s.
    pub velocity_radps: f64,
}

impl ServoLimits {
    /// Whether the servo takes `target_rad` as a target: within its lowest and highest
    /// angle, ends included (NaN is not).
    pub fn admits(&self, target_rad: f64) -> bool {
        target_rad >= self.lower_rad && target_rad <= self.upper_rad
    }
}

/// PD gains of the servo's position loop, and how its setpoint approaches the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoGains {
    /// N m per rad of error.
    pub stiffness: f64,
    /// N m per rad/s of velocity error.
    pub damping: f64,
    /// The setpoint's approach to the command (`physics.servo_response_s`).
    pub response: ServoResponse,
}

/// One servo-driven arm joint.
#[derive(Debug, Clone)]
pub struct Servo {
    joint_name: String,
    handle: MultibodyJointHandle,
    limits: ServoLimits,
    gains: ServoGains,
    viscous_damping: f64,
    target_rad: f64,
    setpoint_rad: f64,
    errors: ServoErrors,
    /// Which side of the gear play the load holds the link on: +1, -1, or 0 before the
    /// load has been felt.
    play_side: f64,
    /// The angle handed to the joint motor on the last step, rad.
    motor_rad: f64,
    /// The joint's angle on the last step, rad (for its speed).
    last_angle_rad: f64,
    /// The joint's speed, low-passed over [`LOAD_SIDE_SPEED_TAU_S`], rad/s.
    speed_radps: f64,
}

/// Smallest deflection of a link from its motor angle that says which way the load
/// pushes, as a fraction of the play: a load too light to bend the position loop by that
/// leaves the link where it is in the play (friction holds it), so it does not wander
/// from side to side.
const LOAD_SIDE_FRACTION_OF_PLAY: f64 = 0.1;
/// Fastest a joint may turn for its deflection to be read as its load, rad/s: while it
/// moves (after the play was crossed) the deflection is the position loop's lag.
const LOAD_SIDE_STILL_RADPS: f64 = 0.02;
/// Time constant of the speed compared with [`LOAD_SIDE_STILL_RADPS`], s: the solver's
/// step-to-step jitter of the angle, divided by a short step, reads as speed; averaged
/// over 20 ms the same motion reads alike at any time step.
const LOAD_SIDE_SPEED_TAU_S: f64 = 0.02;
/// A revolute joint's free axis in rapier's spatial layout (linear x, y, z, angular x..).
const ANG_X: usize = 3;

impl Servo {
    /// The gains the scenario's physics settings give a servo of `limits`.
    pub fn gains(limits: &ServoLimits, physics: &PhysicsConfig) -> ServoGains {
        let stiffness = physics.servo_stiffness_per_rad * limits.effort_nm;
        ServoGains {
            stiffness,
            damping: physics.servo_damping_s * stiffness,
            response: ServoResponse::new(physics.servo_response_s),
        }
    }

    pub(crate) fn new(
        joint_name: String,
        handle: MultibodyJointHandle,
        limits: ServoLimits,
        initial_rad: f64,
        viscous_damping: f64,
    ) -> Self {
        Self {
            joint_name,
            handle,
            limits,
            gains: ServoGains {
                stiffness: 0.0,
                damping: 0.0,
                response: ServoResponse::default(),
            },
            viscous_damping,
            target_rad: initial_rad,
            setpoint_rad: initial_rad,
            errors: ServoErrors::default(),
            play_side: 0.0,
            motor_rad: initial_rad,
            last_angle_rad: initial_rad,
            speed_radps: 0.0,
        }
    }

    pub(crate) fn set_errors(&mut self, errors: ServoErrors) {
        self.errors = errors;
    }

    /// This servo's errors.
    pub fn errors(&self) -> ServoErrors {
        self.errors
    }

    pub(crate) fn with_gains(mut self, gains: ServoGains) -> Self {
        self.gains = gains;
        self
    }

    /// The URDF joint name.
    pub fn joint_name(&self) -> &str {
        &self.joint_name
    }

    /// The servo's ratings.
    pub fn limits(&self) -> ServoLimits {
        self.limits
    }

    /// The commanded angle, rad.
    pub fn target_rad(&self) -> f64 {
        self.target_rad
    }

    /// Commands a new angle, clamped to the joint's limits, rad.
    pub fn set_target(&mut self, target_rad: f64) {
        self.target_rad = target_rad.clamp(self.limits.lower_rad, self.limits.upper_rad);
    }

    /// Moves the setpoint one step toward the target and hands it to the joint motor.
    pub(crate) fn advance(&mut self, dt_s: f64, multibody_joints: &mut MultibodyJointSet) {
        let goal_rad = self.target_rad + self.errors.zero_offset_rad;
        let error = goal_rad - self.setpoint_rad;
        // Within half the dead band of the goal the servo does not move; outside, it moves
        // until it reaches that edge.
        let half_band = 0.5 * self.errors.deadband_rad;
        let travel = if error.abs() <= half_band {
            0.0
        } else {
            error - half_band.copysign(error)
        };
        // The exact step of the approach, so that its path does not depend on the step.
        let step = travel
            - self
                .gains
                .response
                .error_after(travel, dt_s, self.limits.velocity_radps);
        self.setpoint_rad += step;
        let setpoint_velocity = step / dt_s;
        if self.errors.backlash_rad > 0.0 {
            let angle_rad = self.angle_rad(multibody_joints);
            let step_speed_radps = (angle_rad - self.last_angle_rad) / dt_s;
            self.last_angle_rad = angle_rad;
            let gain = 1.0 - (-dt_s / LOAD_SIDE_SPEED_TAU_S).exp();
            self.speed_radps += gain * (step_speed_radps - self.speed_radps);
            let speed_radps = self.speed_radps.abs();
            let deflection = angle_rad - self.motor_rad;
            let threshold_rad = LOAD_SIDE_FRACTION_OF_PLAY * self.errors.backlash_rad;
            if speed_radps < LOAD_SIDE_STILL_RADPS && deflection.abs() > threshold_rad {
                self.play_side = deflection.signum();
            }
        }
        self.motor_rad = self.setpoint_rad + self.play_side * 0.5 * self.errors.backlash_rad;
        let (k, d) = (self.gains.stiffness, self.gains.damping);
        if k <= 0.0 {
            return;
        }
        let Some((multibody, link_id)) = multibody_joints.get_mut(self.handle) else {
            return;
        };
        let Some(dof) = multibody.link(link_id).map(|link| link.assembly_id()) else {
            return;
        };
        let speed_radps = multibody
            .generalized_velocity()
            .get(dof)
            .map_or(0.0, |&v| f64::from(v));
        let Some(link) = multibody.link_mut(link_id) else {
            return;
        };
        let angle_rad = f64::from(link.joint.coords()[ANG_X]);
        let rest_rad = self.motor_rad + setpoint_velocity * d / k;
        let saturated =
            (k * (rest_rad - angle_rad) - d * speed_radps).abs() > self.limits.effort_nm;
        let loop_damping = if saturated {
            // At the stall torque (a move's start, an obstacle, a load it cannot carry):
            // the motor constraint, whose impulse is capped in every substep. Uncapped, the
            // spring's pull at a move's start reached six times the stall torque, and its
            // reaction slid the tracks: up to 10 mm over a 2.5 m drive on true tracks.
            link.joint.set_spring(ANG_X, 0.0, 0.0);
            link.joint.data.set_motor(
                JointAxis::AngX,
                self.motor_rad as f32,
                setpoint_velocity as f32,
                k as f32,
                d as f32,
            );
            0.0
        } else {
            link.joint.set_spring(ANG_X, k as f32, rest_rad as f32);
            link.joint.data.motor_axes.remove(JointAxesMask::ANG_X);
            d
        };
        self.set_dof_damping(multibody, dof, loop_damping);
    }

    /// The joint's measured angle, rad.
    pub(crate) fn angle_rad(&self, multibody_joints: &MultibodyJointSet) -> f64 {
        multibody_joints
            .get(self.handle)
            .and_then(|(multibody, link_id)| multibody.link(link_id))
            .map_or(f64::NAN, |link| f64::from(link.joint.coords()[ANG_X]))
    }

    /// Sets the joint's damping on its degree of freedom as built: the position loop's and
    /// the joint's own viscous damping (URDF `<dynamics damping>`), both implicit.
    pub(crate) fn apply_joint_damping(&self, multibody: &mut Multibody, link_id: usize) {
        if let Some(dof) = multibody.link(link_id).map(|link| link.assembly_id()) {
            self.set_dof_damping(multibody, dof, self.gains.damping);
        }
    }

    /// The damping of degree of freedom `dof`: `loop_damping` (the position loop's, none
    /// while the motor constraint holds the joint) and the joint's viscous damping.
    fn set_dof_damping(&self, multibody: &mut Multibody, dof: usize, loop_damping: f64) {
        if dof < multibody.damping().len() {
            multibody.damping_mut()[dof] = (loop_damping + self.viscous_damping) as f32;
        }
    }

    pub(crate) fn handle(&self) -> MultibodyJointHandle {
        self.handle
    }
}
