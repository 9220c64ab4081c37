//! A full-size pair: two 683-beam scans of a closed corridor, every beam returning (the
//! size the benchmark registers), recovered with the default configuration.

use super::scenes::closed_corridor_scan;
use super::{assert_pose_near, planar_pose};
use crate::mapping::{IcpConfig, register_icp};

#[test]
fn a_683_point_scan_pair_registers_to_within_1_mm_and_0_05_deg() {
    let world_from_first = planar_pose(-0.5, 0.05, 2.0);
    let world_from_second = world_from_first * planar_pose(0.12, -0.05, 4.0).inverse();
    let target_m = closed_corridor_scan(&world_from_first);
    let source_m = closed_corridor_scan(&world_from_second);
    assert_eq!((source_m.len(), target_m.len()), (683, 683));
    let first_from_second = world_from_first.inverse() * world_from_second;
    let result = register_icp(
        &source_m,
        &target_m,
        &nalgebra::Isometry3::identity(),
        &IcpConfig::default(),
    )
    .unwrap_or_else(|err| panic!("registration failed: {err}"));
    println!(
        "{} iterations, RMS {:.3} mm, converged {}",
        result.iterations,
        result.rms_m * 1e3,
        result.converged
    );
    assert_pose_near(
        &result.target_from_source,
        &first_from_second,
        1e-3,
        0.05,
        "683-point pair",
    );
}
