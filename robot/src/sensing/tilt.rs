//! Body tilt (roll, pitch) from the accelerometer: at rest the specific force is gravity's
//! reaction, +g along world up, so its direction in the body gives roll and pitch.

use std::time::Duration;

use nalgebra::{UnitQuaternion, Vector3};

use super::SensingError;
use super::plan::TiltConfig;
use crate::devices::{Accelerometer, Clock};

/// Roll and pitch of base_link against gravity (ROS convention: positive pitch is
/// nose-down), rad. Yaw is not observable from an accelerometer.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct TiltEstimate {
    /// Roll about base_link x, rad.
    pub roll_rad: f64,
    /// Pitch about base_link y, rad.
    pub pitch_rad: f64,
}

impl TiltEstimate {
    /// The gravity-aligned map frame's view of base_link: rotation by roll then pitch,
    /// no yaw, no translation.
    pub fn map_from_base(&self) -> nalgebra::Isometry3<f64> {
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::identity(),
            UnitQuaternion::from_euler_angles(self.roll_rad, self.pitch_rad, 0.0),
        )
    }
}

/// Roll and pitch from a specific force measured in base_link, m/s^2; `None` when the
/// force is too small to give a direction (free fall, a dead sensor).
pub fn tilt_from_specific_force(force_base_mps2: &Vector3<f64>) -> Option<TiltEstimate> {
    let norm = force_base_mps2.norm();
    if !(norm.is_finite() && norm > 1.0) {
        return None;
    }
    let f = force_base_mps2;
    Some(TiltEstimate {
        roll_rad: f.y.atan2(f.z),
        pitch_rad: (-f.x).atan2(f.y.hypot(f.z)),
    })
}

/// Averages `config.samples` accelerometer readings taken `config.interval` apart (a
/// moving-average low-pass: the robot stands still while it senses) and returns the tilt.
/// `base_from_imu` is the accelerometer's mounting rotation.
pub fn estimate_tilt(
    robot: &mut (impl Accelerometer + Clock),
    base_from_imu: &UnitQuaternion<f64>,
    config: &TiltConfig,
) -> Result<TiltEstimate, SensingError> {
    let samples = config.samples.max(1);
    let mut sum = Vector3::zeros();
    for index in 0..samples {
        if index > 0 {
            robot.wait(Duration::from_secs_f64(config.interval_s))?;
        }
        let sample = robot.read_acceleration()?;
        sum += sample.specific_force_mps2;
    }
    let mean_imu = sum / samples as f64;
    let mean_base = base_from_imu * mean_imu;
    tilt_from_specific_force(&mean_base).ok_or(SensingError::NoGravity {
        specific_force_mps2: mean_base.norm(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilt_inverts_gravity_seen_by_a_rotated_body() {
        for (roll_deg, pitch_deg) in [(0.0, 0.0), (0.0, 10.0), (-7.0, -12.0), (20.0, 35.0)] {
            let world_from_base = UnitQuaternion::from_euler_angles(
                f64::to_radians(roll_deg),
                f64::to_radians(pitch_deg),
                0.4,
            );
            let force_base = world_from_base.inverse() * Vector3::new(0.0, 0.0, 9.81);
            let tilt = tilt_from_specific_force(&force_base).expect("gravity");
            let roll_error = (tilt.roll_rad.to_degrees() - roll_deg).abs();
            let pitch_error = (tilt.pitch_rad.to_degrees() - pitch_deg).abs();
            assert!(
                roll_error < 1e-9 && pitch_error < 1e-9,
                "{tilt:?} vs ({roll_deg}, {pitch_deg})"
            );
        }
        assert_eq!(tilt_from_specific_force(&Vector3::new(0.0, 0.0, 0.1)), None);
        assert_eq!(
            tilt_from_specific_force(&Vector3::new(f64::NAN, 0.0, 9.8)),
            None
        );
    }
}
