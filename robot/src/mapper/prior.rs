//! The mapper's prior on each scan's pose: how far the odometry (and the tilt estimate)
//! may have drifted since the previous scan, added to how sure the previous placement was.
//! The registration combines it with what the scene fixes, by their information.

use nalgebra::{Isometry3, Matrix3, Matrix6, Vector3};
use serde::{Deserialize, Serialize};

use crate::ConfigError;
use crate::mapping::Dof;

/// How much the odometry and the tilt estimate may err between two scans, as standard
/// deviations per metre travelled. A track driving straight on firm ground slips well
/// under 1 % of its travel (longitudinal slip at low drawbar pull, Wong, Theory of Ground
/// Vehicles), so the position along and across the travel is the odometry's strength; its
/// heading is its weakness (the two tracks slip differently, and a skid-steered robot's
/// effective tread is only known roughly), so the heading prior is loose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OdometryNoise {
    /// Along the direction of travel, m per m. Default 0.005.
    pub along_per_m: f64,
    /// Across it, m per m. Default 0.005.
    pub across_per_m: f64,
    /// Heading, deg per m. Default 2.
    pub yaw_deg_per_m: f64,
    /// Least heading uncertainty between two scans, deg (turning on the spot travels no
    /// distance). Default 0.2.
    pub yaw_floor_deg: f64,
    /// Least position uncertainty between two scans, along and across, m: a robot that
    /// stood still between them is known to the resolution of its track encoders, not
    /// exactly. Default 0.0005, one count at the base MCU's 2000 counts per metre
    /// (docs/mcu-protocol.md). Without it two scans at one place gave a singular prior,
    /// and the registration went without one.
    pub position_floor_m: f64,
    /// [`Dof::Full6`] only: roll and pitch of the tilt estimate, deg. Default 1.
    pub tilt_deg: f64,
    /// [`Dof::Full6`] only: height, m. Default 0.02.
    pub height_m: f64,
}

impl Default for OdometryNoise {
    fn default() -> Self {
        Self {
            along_per_m: 0.005,
            across_per_m: 0.005,
            yaw_deg_per_m: 2.0,
            yaw_floor_deg: 0.2,
            position_floor_m: 0.0005,
            tilt_deg: 1.0,
            height_m: 0.02,
        }
    }
}

impl OdometryNoise {
    /// An error naming the first field that is not finite and > 0.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_all_positive(&[
            ("along_per_m", self.along_per_m),
            ("across_per_m", self.across_per_m),
            ("yaw_deg_per_m", self.yaw_deg_per_m),
            ("yaw_floor_deg", self.yaw_floor_deg),
            ("position_floor_m", self.position_floor_m),
            ("tilt_deg", self.tilt_deg),
            ("height_m", self.height_m),
        ])
    }

    /// The covariance the odometry adds between `from` and `to` (base_link in the map,
    /// odometry poses), about the sensor, map axes, `[x, y, z, rotation vector]`: along and
    /// across the heading at `to`.
    pub fn covariance_between(
        &self,
        from: &Isometry3<f64>,
        to: &Isometry3<f64>,
        dof: Dof,
    ) -> Matrix6<f64> {
        let travel_m = (to.translation.vector - from.translation.vector)
            .xy()
            .norm();
        let heading = to.rotation * Vector3::x();
        let along = Vector3::new(heading.x, heading.y, 0.0)
            .try_normalize(1e-12)
            .unwrap_or_else(Vector3::x);
        let across = Vector3::new(-along.y, along.x, 0.0);
        let (sa, sc) = (
            (self.along_per_m * travel_m).max(self.position_floor_m),
            (self.across_per_m * travel_m).max(self.position_floor_m),
        );
        let translation: Matrix3<f64> =
            along * along.transpose() * sa * sa + across * across.transpose() * sc * sc;
        let yaw_rad = (self.yaw_deg_per_m * travel_m)
            .max(self.yaw_floor_deg)
            .to_radians();
        let mut covariance = Matrix6::zeros();
        covariance
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&translation);
        covariance[(5, 5)] = yaw_rad * yaw_rad;
        if dof == Dof::Full6 {
            covariance[(2, 2)] = self.height_m.powi(2);
            let tilt_rad = self.tilt_deg.to_radians();
            covariance[(3, 3)] = tilt_rad * tilt_rad;
            covariance[(4, 4)] = tilt_rad * tilt_rad;
        }
        covariance
    }
}

/// The direction `pose`'s x axis points in the map's x-y plane (unit; x for a pose facing
/// straight up or down).
pub(super) fn planar_heading(pose: &Isometry3<f64>) -> Vector3<f64> {
    let heading = pose.rotation * Vector3::x();
    Vector3::new(heading.x, heading.y, 0.0)
        .try_normalize(1e-12)
        .unwrap_or_else(Vector3::x)
}
