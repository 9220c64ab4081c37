//! Conversions at the boundary between the robot side (nalgebra, f64) and rapier (glam, f32).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Rotation, Vector};

/// A robot-side rigid transform as a rapier pose.
pub fn pose_from_isometry(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.into_inner().coords;
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize(),
    )
}

/// A rapier pose as a robot-side rigid transform.
pub fn isometry_from_pose(pose: &Pose) -> Isometry3<f64> {
    let t = pose.translation;
    let q = pose.rotation;
    Isometry3::from_parts(
        Vector3::new(t.x as f64, t.y as f64, t.z as f64).into(),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
            q.w as f64, q.x as f64, q.y as f64, q.z as f64,
        )),
    )
}

/// A rapier vector as a robot-side vector.
pub fn vector3(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_the_transform() {
        let iso = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.2, -0.4, 1.1));
        let back = isometry_from_pose(&pose_from_isometry(&iso));
        let position_error_m = (back.translation.vector - iso.translation.vector).norm();
        let angle_error_rad = back.rotation.angle_to(&iso.rotation);
        assert!(
            position_error_m < 1e-6,
            "position error {position_error_m} m"
        );
        assert!(angle_error_rad < 1e-6, "angle error {angle_error_rad} rad");
    }
}
