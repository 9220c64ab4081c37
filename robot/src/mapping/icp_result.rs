//! What a registration returns: the pose and the diagnostics that say how far to trust it.

use nalgebra::{Isometry3, Matrix6, Point3};

/// A registration's answer with its diagnostics. Every number is finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcpResult {
    /// The estimated pose of the source frame in the target frame:
    /// `point_in_target = target_from_source * point_in_source`.
    pub target_from_source: Isometry3<f64>,
    /// The sensor at the answer, target frame, m (the context's sensor moved by
    /// `target_from_source`): the point `information` turns about.
    pub sensor_in_target_m: Point3<f64>,
    /// How well the scene alone fixes the answer: the information (inverse covariance,
    /// Gauss-Newton's approximation, the robust weights included) of the final
    /// correspondences about the sensor, target frame's axes, order `[x, y, z (m),
    /// rotation vector (rad)]`, m⁻² and rad⁻². For [`Dof::Planar`](super::Dof) only the x,
    /// y and z-rotation rows and columns are filled. The prior is not in it, so it says
    /// which directions the scene constrained: see [`IcpResult::constrained`].
    pub information: Matrix6<f64>,
    /// Weakest over strongest eigenvalue of those final normal equations (rotation scaled
    /// to metres by the points' RMS distance from the sensor), in [0, 1]: near 0 when a
    /// direction is unconstrained.
    pub constraint_ratio: f64,
    /// Iterations carried out (steps taken), 1 ..= `max_iterations`.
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

impl IcpResult {
    /// The scene's information along unit `direction` (`[x, y, z, rotation]` as in
    /// `information`): the inverse variance of the answer along it, other directions held.
    pub fn information_along(&self, direction: &nalgebra::Vector6<f64>) -> f64 {
        super::pose_block::quadratic_form(&self.information, direction)
    }
}
