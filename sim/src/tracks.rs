//! The crawler tracks, by the conveyor-belt method (as gz-sim's TrackController, Webots'
//! tracks and PhysX surface velocity do): the track is a rigid shape, and at every contact
//! the solver is asked for a relative tangent velocity equal to the belt's surface speed
//! there. Friction then decides how much of that becomes motion, so turning slips as a
//! skid-steer does, and the encoders (belt travel) drift from the true motion.

use crawler_robot::devices::TrackSpeeds;
use rapier3d::prelude::*;

/// Which crawler.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackSide {
    /// The left crawler (+y).
    Left,
    /// The right crawler (-y).
    Right,
}

impl TrackSide {
    /// The URDF link the simulator drives as this track.
    pub const fn link_name(self) -> &'static str {
        match self {
            Self::Left => "left_track",
            Self::Right => "right_track",
        }
    }

    /// The track a URDF link is, if it is one.
    pub fn of_link(link_name: &str) -> Option<Self> {
        [Self::Left, Self::Right]
            .into_iter()
            .find(|side| side.link_name() == link_name)
    }

    /// The collider user data that marks this track's colliders.
    pub const fn user_data(self) -> u128 {
        match self {
            Self::Left => 1,
            Self::Right => 2,
        }
    }

    fn from_user_data(data: u128) -> Option<Self> {
        match data {
            1 => Some(Self::Left),
            2 => Some(Self::Right),
            _ => None,
        }
    }

    const fn index(self) -> usize {
        match self {
            Self::Left => 0,
            Self::Right => 1,
        }
    }
}

/// The two belt drives: each belt's speed follows its command within the motor's
/// acceleration and speed limits, and its encoder integrates belt travel.
#[derive(Debug, Clone)]
pub struct TrackDriveState {
    commanded_mps: [f64; 2],
    belt_mps: [f64; 2],
    travel_m: [f64; 2],
    max_speed_mps: f64,
    acceleration_mps2: f64,
    ground_speed_factor: [f64; 2],
}

impl TrackDriveState {
    /// Both belts at rest, with the motors' limits and each belt's ground-speed error
    /// (left, right; see [`PhysicsConfig::track_ground_speed_error`](crate::scenario::PhysicsConfig)).
    pub fn new(max_speed_mps: f64, acceleration_mps2: f64, ground_speed_error: [f64; 2]) -> Self {
        Self {
            commanded_mps: [0.0; 2],
            belt_mps: [0.0; 2],
            travel_m: [0.0; 2],
            max_speed_mps,
            acceleration_mps2,
            ground_speed_factor: ground_speed_error.map(|e| 1.0 + e),
        }
    }

    /// Commands both belts; speeds beyond the motors' top speed are clamped.
    pub fn command(&mut self, speeds: TrackSpeeds) {
        let clamp = |v: f64| v.clamp(-self.max_speed_mps, self.max_speed_mps);
        self.commanded_mps = [clamp(speeds.left_mps), clamp(speeds.right_mps)];
    }

    /// The commanded speeds (after clamping), m/s.
    pub fn commanded(&self) -> TrackSpeeds {
        TrackSpeeds {
            left_mps: self.commanded_mps[0],
            right_mps: self.commanded_mps[1],
        }
    }

    /// The belts' current speeds, m/s.
    pub fn belt_speeds(&self) -> TrackSpeeds {
        TrackSpeeds {
            left_mps: self.belt_mps[0],
            right_mps: self.belt_mps[1],
        }
    }

    /// Belt travel since the start (left, right), m.
    pub fn travel_m(&self) -> [f64; 2] {
        self.travel_m
    }

    /// Advances the belts by `dt_s`: speed toward the command, travel by the mean speed.
    pub fn advance(&mut self, dt_s: f64) {
        let max_change = self.acceleration_mps2 * dt_s;
        for side in 0..2 {
            let before = self.belt_mps[side];
            let change = (self.commanded_mps[side] - before).clamp(-max_change, max_change);
            self.belt_mps[side] = before + change;
            self.travel_m[side] += 0.5 * (before + self.belt_mps[side]) * dt_s;
        }
    }

    /// Whether both belts stand still and are commanded to: the robot is not driving.
    pub fn at_rest(&self) -> bool {
        self.belt_mps == [0.0; 2] && self.commanded_mps == [0.0; 2]
    }

    /// The contact hook for the current belt speeds: the speed the belt surface really
    /// has at the ground, which the encoders (sprocket turns times the nominal radius) do
    /// not see.
    pub fn hooks(&self) -> BeltContactHooks {
        BeltContactHooks {
            belt_mps: [0, 1]
                .map(|side| (self.belt_mps[side] * self.ground_speed_factor[side]) as f32),
        }
    }
}

/// Physics hooks that give track contacts the belt's surface velocity.
#[derive(Debug, Clone, Copy)]
pub struct BeltContactHooks {
    belt_mps: [f32; 2],
}

impl PhysicsHooks for BeltContactHooks {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let colliders = context.colliders;
        let track_of = |handle: ColliderHandle| {
            colliders.get(handle).and_then(|collider| {
                TrackSide::from_user_data(collider.user_data).map(|side| (side, collider))
            })
        };
        // The track's outward normal is the manifold normal when the track is collider 1.
        let (side, track, sign) = match (track_of(context.collider1), track_of(context.collider2)) {
            (Some((side, collider)), _) => (side, collider, 1.0),
            (None, Some((side, collider))) => (side, collider, -1.0),
            (None, None) => return,
        };
        let speed_mps = self.belt_mps[side.index()];
        if speed_mps == 0.0 {
            return;
        }
        // The robot's lateral axis: the track body's y (a collider's own frame may be turned,
        // as the end sprockets' cylinders are).
        let Some(lateral) = track
            .parent()
            .and_then(|body| context.bodies.get(body))
            .map(|body| body.position().rotation * Vector::Y)
        else {
            return;
        };
        let Some(manifold) = context.rigid_mut() else {
            return;
        };
        let outward = *manifold.normal * sign;
        // Belt direction on the loop: ŷ × n runs backward along the bottom, forward along
        // the top and down the front for a belt driving the robot forward.
        let along = lateral.cross(outward);
        let along = along - outward * along.dot(outward);
        let length = along.length();
        if length < 1e-6 {
            return;
        }
        // The solver's tangent velocity is the velocity of collider 2 relative to collider
        // 1 that the contact should produce.
        let surface_velocity = along * (speed_mps / length);
        let relative = surface_velocity * sign;
        for contact in manifold.solver_contacts.iter_mut() {
            contact.tangent_velocity = relative;
        }
    }
}
