//! The degrees of freedom a registration estimates.

use serde::{Deserialize, Serialize};

/// Which parts of the pose the ICP estimates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// All six: translation and rotation.
    Full6,
    /// Only x, y and yaw about the target frame's z axis; the guess's z, roll and pitch are
    /// kept as given. The mapper registers level scans of a robot on
    /// flat ground, where these three are all a scan can observe. The default.
    #[default]
    Planar,
}

impl Dof {
    /// Fewest correspondences a step needs in this mode (3 for [`Dof::Full6`], 2 for
    /// [`Dof::Planar`]).
    pub fn minimal_correspondences(self) -> usize {
        match self {
            Self::Full6 => 3,
            Self::Planar => 2,
        }
    }

    /// The unknowns this mode estimates, as indices into `[x, y, z, rotation vector]`: x, y
    /// and the z rotation for [`Dof::Planar`], all six for [`Dof::Full6`].
    pub fn unknowns(self) -> &'static [usize] {
        match self {
            Self::Full6 => &[0, 1, 2, 3, 4, 5],
            Self::Planar => &[0, 1, 5],
        }
    }

    /// The unknowns this mode keeps at the guess (z, roll and pitch for planar).
    pub fn fixed(self) -> &'static [usize] {
        match self {
            Self::Full6 => &[],
            Self::Planar => &[2, 3, 4],
        }
    }
}
