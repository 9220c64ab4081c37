//! Which of the two inverse-kinematics solutions to prefer.

/// The two ways a planar two-link arm can put its wrist at one point, mirror images about
/// the line from the shoulder to the wrist.
///
/// The branch is geometric, independent of the joint axes' signs: it is the sign of the
/// forearm's angle relative to the upper arm, measured about base_link's +y.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ElbowBranch {
    /// The forearm bends forward (nose-down sense) relative to the upper arm, so the elbow
    /// sits behind the shoulder-to-wrist line when the wrist is above the shoulder, and
    /// above it when the wrist is in front. The default: the elbow stays over the body
    /// and clear of the ground while the sensor reaches forward or up.
    #[default]
    Up,
    /// The mirror image: the forearm bends backward relative to the upper arm.
    Down,
}

impl ElbowBranch {
    /// The other branch.
    pub const fn other(self) -> Self {
        match self {
            Self::Up => Self::Down,
            Self::Down => Self::Up,
        }
    }
}
