//! How the robot and the arm moved while a scan swept: the URG-04LX takes its 682 beams
//! one every 97.7 us, so a scan taken driving at 0.2 m/s spans 13 mm of travel. With the
//! motion known, each beam is placed where the sensor was when the mirror passed it.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// The motion during a sweep, as the robot knows it (odometry and arm), constant over the
/// sweep. Zero for a scan taken standing with the arm still.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScanMotion {
    /// base_link's velocity, in base_link, m/s.
    pub base_velocity_mps: [f64; 3],
    /// base_link's yaw rate about its z axis, rad/s.
    pub base_yaw_rate_radps: f64,
    /// The laser origin's velocity relative to base_link (the arm's motion), in
    /// base_link, m/s.
    pub laser_velocity_mps: [f64; 3],
}

impl ScanMotion {
    /// Whether the scan was taken without motion (nothing to deskew).
    pub fn is_still(&self) -> bool {
        *self == Self::default()
    }

    /// base_link at `dt_s` after the scan's reference time, in base_link at that time.
    pub fn base_ref_from_base(&self, dt_s: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(Vector3::from(self.base_velocity_mps) * dt_s),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.base_yaw_rate_radps * dt_s),
        )
    }

    /// The laser in base_link `dt_s` after the reference time, for the laser at
    /// `base_from_laser` then (the arm moves the origin; its rotation is held).
    pub fn base_from_laser_after(
        &self,
        base_from_laser: &Isometry3<f64>,
        dt_s: f64,
    ) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(
                base_from_laser.translation.vector + Vector3::from(self.laser_velocity_mps) * dt_s,
            ),
            base_from_laser.rotation,
        )
    }

    /// The laser at `dt_s` after the scan's reference time in the laser frame at that time:
    /// `laser_ref_from_laser(dt)`, for the laser at `base_from_laser` at the reference time.
    pub fn laser_ref_from_laser(
        &self,
        base_from_laser: &Isometry3<f64>,
        dt_s: f64,
    ) -> Isometry3<f64> {
        base_from_laser.inverse()
            * self.base_ref_from_base(dt_s)
            * self.base_from_laser_after(base_from_laser, dt_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_beam_taken_later_while_driving_forward_lies_further_ahead() {
        let motion = ScanMotion {
            base_velocity_mps: [0.2, 0.0, 0.0],
            base_yaw_rate_radps: 0.0,
            laser_velocity_mps: [0.0, 0.0, 0.1],
        };
        let base_from_laser = Isometry3::translation(0.14, 0.0, 0.3);
        let then = motion.laser_ref_from_laser(&base_from_laser, 0.033);
        let moved = then.translation.vector;
        assert!(
            (moved - Vector3::new(0.0066, 0.0, 0.0033)).norm() < 1e-12,
            "{moved:?}"
        );
        assert_eq!(
            ScanMotion::default().laser_ref_from_laser(&base_from_laser, 0.05),
            Isometry3::identity()
        );
    }
}
