//! Simulation settings.

use crawler_robot::ConfigError;
use serde::Deserialize;

/// How the twin is simulated. Every field is optional; the default is on each field.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsConfig {
    /// Physics time step, s. Default 0.008 (125 Hz; the solver takes four substeps of
    /// 2 ms in each): the standing experiments' reference points land within 0.11 mm of
    /// distance and 0.18 mm of position of those at 0.25 ms steps, the corridor's odometry
    /// ATE 16 % short of its converged value (the tracks' skid-steer slip; README, "Speed"),
    /// and a 100 ms LRF sweep spans 12.5 steps (each beam is cast from the pose
    /// interpolated to its own time).
    pub time_step_s: f64,
    /// Gravity along world z, m/s^2. Default -9.81.
    pub gravity_z_mps2: f64,
    /// Friction coefficient of the rubber track blocks. Default 0.9.
    pub track_friction: f64,
    /// Friction coefficient of the chassis and arm. Default 0.5.
    pub body_friction: f64,
    /// Highest belt speed the track motors reach, m/s. Default 0.5.
    pub track_max_speed_mps: f64,
    /// Belt acceleration of the track motors' speed controllers, m/s^2. Default 2.0.
    pub track_acceleration_mps2: f64,
    /// Each belt's (left, right) true ground speed over what its encoder reports, minus 1:
    /// the effective rolling radius of a rubber-block track differs from the nominal one
    /// (block compression, sinkage, wear), so odometry drifts even driving straight, as on
    /// the real robot. Default [0, 0]; a few 1e-3 is typical.
    pub track_ground_speed_error: [f64; 2],
    /// Servo position gain, as the fraction of the joint's effort limit applied per radian
    /// of error, 1/rad. Default 60: full torque at about 1 degree of error, as a digital RC
    /// servo's narrow proportional band gives (the arm's gravity load then bends it by
    /// well under a degree).
    pub servo_stiffness_per_rad: f64,
    /// Servo damping, as a fraction of the position gain, s. Default 0.02.
    pub servo_damping_s: f64,
    /// Time constant of a servo's approach to its command below its rated speed, s: it
    /// moves at its error over this time, up to the rated speed. Default 0: it runs at the
    /// rated speed until it arrives. An analog RC servo corrects its error in proportion
    /// to it once per 20 ms control frame, about 0.02 s; a host without angle feedback
    /// predicts its arm with `mapping.drive.servo_response_s`, which should match.
    pub servo_response_s: f64,
    /// Body tilt (angle between base_link z and world up) past which the robot is taken to
    /// have tipped over and the run stops with an error, deg. Default 60.
    pub tip_limit_deg: f64,
    /// Speed of any robot body past which the simulation is taken to have become unstable,
    /// m/s. Default 20.
    pub max_body_speed_mps: f64,
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            time_step_s: 0.008,
            gravity_z_mps2: -9.81,
            track_friction: 0.9,
            body_friction: 0.5,
            track_max_speed_mps: 0.5,
            track_acceleration_mps2: 2.0,
            track_ground_speed_error: [0.0, 0.0],
            servo_stiffness_per_rad: 60.0,
            servo_damping_s: 0.02,
            servo_response_s: crawler_robot::kinematics::ServoResponse::default().time_constant_s,
            tip_limit_deg: 60.0,
            max_body_speed_mps: 20.0,
        }
    }
}

impl PhysicsConfig {
    /// `Ok`, or the error naming the dotted field (`physics.time_step_s`).
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        let positive = [
            ("physics.time_step_s", self.time_step_s, 1e-5, 0.02),
            ("physics.track_friction", self.track_friction, 0.0, 10.0),
            ("physics.body_friction", self.body_friction, 0.0, 10.0),
            (
                "physics.track_max_speed_mps",
                self.track_max_speed_mps,
                0.0,
                10.0,
            ),
            (
                "physics.track_acceleration_mps2",
                self.track_acceleration_mps2,
                0.0,
                100.0,
            ),
            (
                "physics.servo_stiffness_per_rad",
                self.servo_stiffness_per_rad,
                0.0,
                1e4,
            ),
            ("physics.servo_damping_s", self.servo_damping_s, 0.0, 10.0),
            ("physics.tip_limit_deg", self.tip_limit_deg, 0.0, 180.0),
            (
                "physics.max_body_speed_mps",
                self.max_body_speed_mps,
                0.0,
                1e3,
            ),
        ];
        for (field, value, low, high) in positive {
            if !(value > low && value <= high) {
                return Err(ConfigError::new(
                    field,
                    value,
                    format!("a value in the allowed range ({low}, {high}]"),
                ));
            }
        }
        if !(self.servo_response_s >= 0.0 && self.servo_response_s <= 1.0) {
            return Err(ConfigError::new(
                "physics.servo_response_s",
                self.servo_response_s,
                "a value in the allowed range [0, 1]",
            ));
        }
        if !self
            .track_ground_speed_error
            .iter()
            .all(|e| e.is_finite() && e.abs() < 0.2)
        {
            return Err(ConfigError::new(
                "physics.track_ground_speed_error",
                format!("{:?}", self.track_ground_speed_error),
                "two finite errors of magnitude below 0.2",
            ));
        }
        if !self.gravity_z_mps2.is_finite() {
            return Err(ConfigError::new(
                "physics.gravity_z_mps2",
                self.gravity_z_mps2,
                "a finite acceleration, m/s^2",
            ));
        }
        Ok(())
    }
}
