//! The ways of placing a scan the twin compares.

use serde::{Deserialize, Serialize};

/// How a scan's pose is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MappingMethod {
    /// The odometry pose (track encoders and tilt), uncorrected.
    Odometry,
    /// ICP against the earlier scan nearest in height (no interpolation).
    IcpNearest,
    /// ICP against the interpolated model scan between the bracketing earlier scans (the
    /// paper's method).
    IcpInterpolated,
    /// ICP against the last few earlier scans together (a local map), on the same core:
    /// the method beyond the paper, robust to one poor scan in the model.
    IcpLocalMap,
    /// ICP against each of the last few earlier scans, every registration a tie in a
    /// sliding window of poses solved with the odometry between the scans: a registration
    /// the later scans contradict is dropped and the window's poses revised.
    IcpPoseGraph,
}

impl MappingMethod {
    /// All of them, in the order reports list them.
    pub const ALL: [Self; 5] = [
        Self::Odometry,
        Self::IcpNearest,
        Self::IcpInterpolated,
        Self::IcpLocalMap,
        Self::IcpPoseGraph,
    ];

    /// The report key.
    pub fn key(self) -> &'static str {
        match self {
            Self::Odometry => "odometry",
            Self::IcpNearest => "icp_nearest",
            Self::IcpInterpolated => "icp_interpolated",
            Self::IcpLocalMap => "icp_local_map",
            Self::IcpPoseGraph => "icp_pose_graph",
        }
    }
}

impl std::fmt::Display for MappingMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}
