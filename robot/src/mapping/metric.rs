//! What the ICP minimises: point-to-point or point-to-plane distances.

use serde::{Deserialize, Serialize};

/// What the ICP minimises over the correspondences.
///
/// Why point-to-plane is the default (measured on the synthetic corridor of the tests, a
/// 683-beam scan pair 0.13 m and 4 deg apart): point-to-point stalls 5-12 cm short along the
/// corridor whatever the outlier rejection, because a point sliding along a wall keeps
/// finding a near partner and only the few points on faces across the corridor pull along
/// it; point-to-plane reaches 0.2 mm in 5 iterations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Metric {
    /// Squared distances between the paired points (Besl and McKay), each step in closed
    /// form (Kabsch / Umeyama for [`Dof::Full6`](super::Dof::Full6), the 2-d closed form
    /// for [`Dof::Planar`](super::Dof::Planar)). Good in closed 3-d structure; slides slowly
    /// or stalls along walls.
    PointToPoint,
    /// Squared distances of the source points from the tangent planes (for
    /// [`Dof::Planar`](super::Dof::Planar): lines in the x-y plane) of their target points
    /// (Chen and Medioni), each step by Gauss-Newton. The normals come from each target
    /// point's `neighbours` nearest target points, once per registration. A direction no
    /// normal constrains is reported (see
    /// [`IcpConfig::min_constraint_ratio`](super::IcpConfig::min_constraint_ratio)). The
    /// default, with 8 neighbours. For [`Dof::Full6`](super::Dof::Full6) the target must be
    /// 3-d: a single level scan has no plane normals.
    PointToPlane {
        /// Neighbours per normal, the point itself included; at least 3.
        neighbours: usize,
    },
}

impl Default for Metric {
    fn default() -> Self {
        Self::PointToPlane { neighbours: 8 }
    }
}
