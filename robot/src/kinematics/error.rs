//! Why an arm target cannot be reached.

/// An inverse-kinematics target the arm cannot reach, or reaches only outside its limits.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The wrist would have to be farther from (or closer to) the shoulder than the links
    /// allow.
    #[error(
        "sensor target (x {x_m:.4} m, z {z_m:.4} m, pitch {pitch_deg:.2} deg) in base_link is out of \
         reach: the wrist would be {wrist_distance_m:.4} m from the shoulder, the links reach \
         {min_reach_m:.4}..{max_reach_m:.4} m"
    )]
    OutOfReach {
        /// Target x in base_link, m.
        x_m: f64,
        /// Target z in base_link, m.
        z_m: f64,
        /// Target sensor pitch in base_link, deg.
        pitch_deg: f64,
        /// Shoulder-to-wrist distance the target needs, m.
        wrist_distance_m: f64,
        /// Shortest shoulder-to-wrist distance, m.
        min_reach_m: f64,
        /// Longest shoulder-to-wrist distance, m.
        max_reach_m: f64,
    },
    /// Every solution needs a joint beyond its limit.
    #[error(
        "sensor target (x {x_m:.4} m, z {z_m:.4} m, pitch {pitch_deg:.2} deg) in base_link needs joint \
         '{joint}' at {angle_deg:.2} deg, outside its limits {lower_deg:.2}..{upper_deg:.2} deg"
    )]
    JointLimit {
        /// Target x in base_link, m.
        x_m: f64,
        /// Target z in base_link, m.
        z_m: f64,
        /// Target sensor pitch in base_link, deg.
        pitch_deg: f64,
        /// The joint that would break its limit (of the solution closest to feasible).
        joint: String,
        /// The angle it would need, deg.
        angle_deg: f64,
        /// Its lower limit, deg.
        lower_deg: f64,
        /// Its upper limit, deg.
        upper_deg: f64,
    },
    /// A target component is NaN or infinite.
    #[error(
        "sensor target (x {x_m} m, z {z_m} m, pitch {pitch_deg} deg) in base_link is not a finite \
         pose"
    )]
    NonFiniteTarget {
        /// Target x in base_link, m.
        x_m: f64,
        /// Target z in base_link, m.
        z_m: f64,
        /// Target sensor pitch in base_link, deg.
        pitch_deg: f64,
    },
}
