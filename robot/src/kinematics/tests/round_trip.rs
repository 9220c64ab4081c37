//! FK of IK returns the target, over a grid of the arm's workspace.

use super::*;

/// Outcome of solving and re-evaluating every target of a workspace grid.
#[derive(Debug)]
struct GridReport {
    total: usize,
    solved: usize,
    out_of_reach: usize,
    joint_limit: usize,
    max_position_error_m: f64,
    max_pitch_error_rad: f64,
}

/// Solves `model` for every target of a grid around its shoulder (x within +-0.3 m,
/// z from the body's upper surface to 0.35 m above it, pitch -60..90 deg), checks every
/// solution against the joint limits and its FK against the target, and counts outcomes.
fn round_trip_grid(model: &ArmModel) -> GridReport {
    let shoulder_x_m = model.shoulder_in_base().x;
    let top_z_m = model.body_top_height_m();
    let mut report = GridReport {
        total: 0,
        solved: 0,
        out_of_reach: 0,
        joint_limit: 0,
        max_position_error_m: 0.0,
        max_pitch_error_rad: 0.0,
    };
    for ix in 0..=30 {
        for iz in 0..=14 {
            for ip in 0..=10 {
                let target = PlanarPose::new(
                    shoulder_x_m - 0.3 + 0.02 * f64::from(ix),
                    top_z_m + 0.025 * f64::from(iz),
                    (-60.0 + 15.0 * f64::from(ip)).to_radians(),
                );
                report.total += 1;
                match model.solve(target) {
                    Ok(joints) => {
                        report.solved += 1;
                        assert_within_limits(model, joints, &format!("solution for {target:?}"));
                        let (position_m, pitch_rad) =
                            planar_error(model.laser_planar(joints), target);
                        report.max_position_error_m = report.max_position_error_m.max(position_m);
                        report.max_pitch_error_rad = report.max_pitch_error_rad.max(pitch_rad);
                    }
                    Err(IkError::OutOfReach { .. }) => report.out_of_reach += 1,
                    Err(IkError::JointLimit { .. }) => report.joint_limit += 1,
                    Err(err) => panic!("unexpected error for {target:?}: {err}"),
                }
            }
        }
    }
    println!("{report:?}");
    report
}

/// Asserts the round-trip bounds and at least `min_fraction` of the grid solved.
#[track_caller]
fn assert_round_trip(report: &GridReport, min_fraction: f64) {
    let fraction = report.solved as f64 / report.total as f64;
    assert!(
        fraction >= min_fraction,
        "only {} of {} grid targets ({:.1} %) solvable, expected at least {:.0} %: {report:?}",
        report.solved,
        report.total,
        fraction * 100.0,
        min_fraction * 100.0
    );
    assert!(
        report.max_position_error_m <= ROUND_TRIP_TOLERANCE_M,
        "FK(IK) position error up to {:.6} mm: {report:?}",
        report.max_position_error_m * 1e3
    );
    assert!(
        report.max_pitch_error_rad <= ROUND_TRIP_TOLERANCE_RAD,
        "FK(IK) pitch error up to {:.6} deg: {report:?}",
        report.max_pitch_error_rad.to_degrees()
    );
}

#[test]
fn fk_of_ik_returns_the_target_over_the_workspace() {
    let report = round_trip_grid(&crawler());
    assert_round_trip(&report, 0.60);
}

#[test]
fn fk_of_ik_round_trips_with_a_reversed_elbow_axis() {
    let text = edited(
        "<axis xyz=\"0 1 0\"/>\n    <limit lower=\"-2.9671\"",
        "<axis xyz=\"0 -1 0\"/>\n    <limit lower=\"-2.9671\"",
    );
    assert_round_trip(&round_trip_grid(&model_of(&text)), 0.60);
}

#[test]
fn fk_of_ik_round_trips_with_a_pitched_shoulder_and_an_offset_sensor_mount() {
    // The shoulder frame pitched by 0.2 rad, and the laser on a fixed bracket 30 mm
    // forward and 20 mm up from the wrist axis, pitched by -0.3 rad.
    let text = edited(
        "<origin xyz=\"0.14 0 0.18\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0.14 0 0.18\" rpy=\"0 0.2 0\"/>",
    )
    .replace(
        "<parent link=\"forearm\"/>\n    <child link=\"laser\"/>",
        "<parent link=\"forearm\"/>\n    <child link=\"wrist_yoke\"/>",
    )
    .replace(
        "<link name=\"laser\">",
        "<link name=\"wrist_yoke\"/>\n  <joint name=\"laser_mount\" type=\"fixed\">\n    \
         <parent link=\"wrist_yoke\"/>\n    <child link=\"laser\"/>\n    \
         <origin xyz=\"0.03 0 0.02\" rpy=\"0 -0.3 0\"/>\n  </joint>\n  <link name=\"laser\">",
    );
    let model = model_of(&text);
    let names: Vec<String> = model
        .link_poses(ArmJoints::default())
        .into_iter()
        .map(|(name, _)| name)
        .collect();
    assert_eq!(names, ["upper_arm", "forearm", "wrist_yoke", "laser"]);
    assert_round_trip(&round_trip_grid(&model), 0.55);
}
