//! The closed-form point-to-point steps on exact correspondences: Kabsch with the
//! reflection fix, and the 2-d closed form.

use nalgebra::{Isometry3, Point3};

use super::{assert_pose_near, planar_pose, pose};
use crate::mapping::Dof;
use crate::mapping::align_points::align_points;
use crate::mapping::correspondences::Correspondence;

/// Exact pairs `(p, target_from_source * p)`.
fn pairs(source_m: &[Point3<f64>], target_from_source: &Isometry3<f64>) -> Vec<Correspondence> {
    source_m
        .iter()
        .enumerate()
        .map(|(target_index, p)| Correspondence {
            source_in_target_m: *p,
            target_m: target_from_source * p,
            target_index,
            distance_sq_m2: 0.0,
        })
        .collect()
}

#[test]
fn kabsch_recovers_a_motion_from_exact_pairs() {
    let source_m = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.2),
        Point3::new(0.0, 2.0, -0.3),
        Point3::new(0.5, 0.5, 1.5),
        Point3::new(-1.0, 0.3, 0.7),
    ];
    let motion = pose(0.4, -0.2, 0.1, 20.0, -35.0, 100.0);
    let step =
        align_points(&pairs(&source_m, &motion), Dof::Full6).unwrap_or_else(|| panic!("no step"));
    assert_pose_near(&step, &motion, 1e-12, 1e-9, "kabsch");
}

#[test]
fn kabsch_returns_a_rotation_not_a_reflection_for_coplanar_points() {
    // Coplanar points admit a reflection with the same fit: the fix must choose the
    // rotation.
    let source_m: Vec<_> = (0..12)
        .map(|i| {
            let a = i as f64 * 0.5;
            Point3::new(a.cos() * (1.0 + 0.1 * a), a.sin() * 2.0, 0.0)
        })
        .collect();
    let motion = pose(0.1, 0.2, -0.3, 50.0, 10.0, -30.0);
    let step =
        align_points(&pairs(&source_m, &motion), Dof::Full6).unwrap_or_else(|| panic!("no step"));
    let determinant = step.rotation.to_rotation_matrix().matrix().determinant();
    assert!(
        (determinant - 1.0).abs() < 1e-12,
        "determinant {determinant}"
    );
    assert_pose_near(&step, &motion, 1e-12, 1e-9, "coplanar kabsch");
}

#[test]
fn the_planar_closed_form_recovers_x_y_and_yaw() {
    let source_m: Vec<_> = (0..20)
        .map(|i| Point3::new(i as f64 * 0.3, (i as f64 * 0.7).sin(), 0.4))
        .collect();
    for yaw_deg in [-170.0, -30.0, 0.0, 4.0, 90.0, 179.0] {
        let motion = planar_pose(0.7, -1.1, yaw_deg);
        let step = align_points(&pairs(&source_m, &motion), Dof::Planar)
            .unwrap_or_else(|| panic!("no step"));
        assert_pose_near(
            &step,
            &motion,
            1e-12,
            1e-9,
            &format!("planar {yaw_deg} deg"),
        );
    }
}

#[test]
fn no_pairs_give_no_step() {
    assert_eq!(align_points(&[], Dof::Full6), None);
    assert_eq!(align_points(&[], Dof::Planar), None);
}
