//! The arm reduced to its plane: the offsets the analytic inverse kinematics works with.
//!
//! In base_link's x-z plane a rotation by `theta` about +y maps `(x, z)` to
//! `(cos theta x + sin theta z, -sin theta x + cos theta z)`; angles are measured from +z
//! towards +x, so zero is straight up and positive leans forward.

use nalgebra::Isometry3;

use super::PlanarPose;

/// The planar offsets between the arm's joint axes, derived once from the URDF origins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PlanarChain {
    /// Each joint's frame (before its own rotation) in the previous joint's rotated frame;
    /// the shoulder's is in base_link.
    pub(super) joint_in_parent: [PlanarPose; 3],
    /// +1 where the joint's axis is +y, -1 where it is -y.
    pub(super) axis_sign: [f64; 3],
    /// The laser frame in the wrist's rotated frame (fixed joints after the wrist).
    pub(super) laser_in_wrist: PlanarPose,
}

/// The x-z offset `(x_m, z_m)` rotated by `pitch_rad` about +y.
pub(super) fn rotate_xz(pitch_rad: f64, x_m: f64, z_m: f64) -> (f64, f64) {
    let (sin, cos) = pitch_rad.sin_cos();
    (cos * x_m + sin * z_m, -sin * x_m + cos * z_m)
}

/// `first` followed by `second` (expressed in `first`'s frame).
pub(super) fn compose(first: PlanarPose, second: PlanarPose) -> PlanarPose {
    let (dx_m, dz_m) = rotate_xz(first.pitch_rad, second.x_m, second.z_m);
    PlanarPose::new(
        first.x_m + dx_m,
        first.z_m + dz_m,
        first.pitch_rad + second.pitch_rad,
    )
}

/// The x-z part of a transform that rotates only about y (the caller has checked that).
pub(super) fn planar_of(transform: &Isometry3<f64>) -> PlanarPose {
    let rotation = transform.rotation.to_rotation_matrix();
    let translation = transform.translation.vector;
    PlanarPose::new(
        translation.x,
        translation.z,
        rotation[(0, 2)].atan2(rotation[(0, 0)]),
    )
}
