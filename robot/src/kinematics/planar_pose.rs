//! A pose in the arm's plane (x-z of base_link).

/// A frame's pose in the x-z plane of base_link: where the arm can put the sensor.
///
/// `pitch_rad` is the frame's rotation about base_link's +y axis (ROS right-hand rule), so
/// positive pitches the frame's x axis (the sensor's nose) down.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanarPose {
    /// Forward position in base_link, m.
    pub x_m: f64,
    /// Upward position in base_link, m.
    pub z_m: f64,
    /// Rotation about base_link's +y, rad; positive is nose down.
    pub pitch_rad: f64,
}

impl PlanarPose {
    /// A pose from its position (m) and pitch (rad) in base_link.
    pub const fn new(x_m: f64, z_m: f64, pitch_rad: f64) -> Self {
        Self {
            x_m,
            z_m,
            pitch_rad,
        }
    }

    /// `true` when every component is a finite number.
    pub fn is_finite(&self) -> bool {
        self.x_m.is_finite() && self.z_m.is_finite() && self.pitch_rad.is_finite()
    }
}
