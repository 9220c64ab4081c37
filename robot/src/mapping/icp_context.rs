//! What a registration knows besides the two point sets: where the sensor that took the
//! source stood, and how sure the guess is (a prior from odometry and tilt).

use nalgebra::{Matrix6, Point3};

/// The sensor's position and the guess's uncertainty. The default is the sensor at the
/// source frame's origin and no prior (the scene alone decides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcpContext {
    /// The sensor that took the source, source frame, m: the rotations of the steps, of
    /// the prior and of the reported information turn about it, and each point's expected
    /// noise grows with its distance from it ([`RangeNoise`](super::RangeNoise)).
    pub sensor_in_source_m: Point3<f64>,
    /// The guess as a prior: its information (inverse covariance) about the sensor, in the
    /// target frame's axes, order `[x, y, z (m), rotation vector (rad)]` (for
    /// [`Dof::Planar`](super::Dof::Planar) only x, y and the z rotation count). With a
    /// prior the registration minimises the residuals plus the prior's term, so a
    /// direction the scene leaves unconstrained stays at the guess instead of failing the
    /// registration. `None`: no prior.
    pub prior_information: Option<Matrix6<f64>>,
}

impl Default for IcpContext {
    fn default() -> Self {
        Self {
            sensor_in_source_m: Point3::origin(),
            prior_information: None,
        }
    }
}
