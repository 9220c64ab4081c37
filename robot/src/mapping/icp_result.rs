//! What a registration returns: the pose and the diagnostics that say how far to trust it.

use nalgebra::Isometry3;

/// A registration's answer with its diagnostics. Every number is finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcpResult {
    /// The estimated pose of the source frame in the target frame:
    /// `point_in_target = target_from_source * point_in_source`.
    pub target_from_source: Isometry3<f64>,
    /// Iterations carried out (closed-form steps taken), 1 ..= `max_iterations`.
    pub iterations: usize,
    /// Whether the last step was below both tolerances (with the distance schedule at its
    /// end). `false` means the iterations ran out: the pose is the last estimate.
    pub converged: bool,
    /// Root mean square residual of the final correspondences (those within
    /// `max_correspondence_distance_m` and kept by the outlier rejection, at the returned
    /// pose), m: of the quantity the metric minimises, the point distance for
    /// point-to-point, the distance from the target's tangent plane for point-to-plane
    /// (which, unlike the point distance, does not grow with the spacing of the returns).
    pub rms_m: f64,
    /// Number of those final correspondences.
    pub correspondences: usize,
    /// `correspondences` over the number of source points: the overlap, in [0, 1].
    pub inlier_ratio: f64,
    /// The correspondence distance of the last iteration, m.
    pub max_correspondence_distance_m: f64,
    /// Translation of the last step, m.
    pub last_translation_step_m: f64,
    /// Rotation angle of the last step, rad.
    pub last_rotation_step_rad: f64,
}
