//! Why two scans give no interpolated model.

/// An interpolation between two scans that is not defined.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InterpolationError {
    /// A height is NaN or infinite.
    #[error("the {which} height {height_m} m is not finite")]
    NonFiniteHeight {
        /// Which height: "current", "lower" (h1) or "upper" (h2).
        which: &'static str,
        /// Its value, m.
        height_m: f64,
    },
    /// The two scans' heights do not bracket anything: eq. (3) needs h2 > h1.
    #[error("upper height h2 = {upper_m} m must exceed lower height h1 = {lower_m} m")]
    EmptyBracket {
        /// h1, m.
        lower_m: f64,
        /// h2, m.
        upper_m: f64,
    },
    /// The current height lies outside [h1, h2]: the paper interpolates, it does not
    /// extrapolate.
    #[error("current height {height_m} m is outside [{lower_m}, {upper_m}] m")]
    OutsideBracket {
        /// h_i, m.
        height_m: f64,
        /// h1, m.
        lower_m: f64,
        /// h2, m.
        upper_m: f64,
    },
    /// A scan's robot or sensor pose is not finite.
    #[error("the {which} scan's {what} {pose} is not finite")]
    NonFinitePose {
        /// Which scan: "lower" or "upper".
        which: &'static str,
        /// Which pose: "world_from_base" or "base_from_laser".
        what: &'static str,
        /// The pose, formatted.
        pose: String,
    },
    /// A scan point is not finite.
    #[error("point {index} of the {which} scan ({x}, {y}, {z}) m is not finite")]
    NonFinitePoint {
        /// Which scan: "lower" or "upper".
        which: &'static str,
        /// Index of the first offending point.
        index: usize,
        /// Its x (laser frame), m.
        x: f64,
        /// Its y (laser frame), m.
        y: f64,
        /// Its z (laser frame), m.
        z: f64,
    },
}
