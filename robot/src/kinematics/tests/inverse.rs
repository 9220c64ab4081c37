//! Inverse kinematics: branches, limits, reach and degenerate input.

use super::*;
use crate::kinematics::ElbowBranch;

/// Which side of the line from the shoulder axis to the wrist axis the elbow axis lies on,
/// m^2: minus the y component of `line x to_elbow`, so positive when the elbow is turned
/// from the line in the negative sense about +y (above a forward reach, behind an upward
/// one).
fn elbow_side(model: &ArmModel, joints: ArmJoints) -> f64 {
    let poses = model.link_poses(joints);
    let point = |index: usize| poses[index].1.translation.vector;
    let (shoulder, elbow, wrist) = (point(0), point(1), point(2));
    let (line, to_elbow) = (wrist - shoulder, elbow - shoulder);
    -line.cross(&to_elbow).y
}

#[test]
fn both_branches_reach_the_target_and_up_keeps_the_elbow_above_the_line() {
    let model = crawler();
    let target = PlanarPose::new(0.34, 0.28, 0.0);
    let up = model
        .solve_with(target, ElbowBranch::Up)
        .unwrap_or_else(|err| panic!("{err}"));
    let down = model
        .solve_with(target, ElbowBranch::Down)
        .unwrap_or_else(|err| panic!("{err}"));
    for (branch, joints) in [("up", up), ("down", down)] {
        assert_planar_near(model.laser_planar(joints), target, 1e-9, 1e-9, branch);
    }
    assert!(
        up.elbow_rad > 0.0 && down.elbow_rad < 0.0,
        "up {up:?}, down {down:?}"
    );
    let (up_side, down_side) = (elbow_side(&model, up), elbow_side(&model, down));
    assert!(
        up_side > 0.0 && down_side < 0.0,
        "elbow side: up {up_side}, down {down_side}"
    );
    // Reaching forward, "up" puts the elbow higher.
    let elbow_z_m = |joints| model.link_poses(joints)[1].1.translation.z;
    assert!(
        elbow_z_m(up) > elbow_z_m(down),
        "elbow z up {}, down {}",
        elbow_z_m(up),
        elbow_z_m(down)
    );
    assert_eq!(model.solve(target), Ok(up), "the default branch is Up");
}

#[test]
fn the_other_branch_is_used_when_the_preferred_one_breaks_a_limit() {
    let model = crawler();
    // Wrist 250 mm in front of the shoulder, sensor pitched 60 deg nose up: elbow-up needs
    // the wrist at about -189 deg, elbow-down at about -111 deg.
    let target = PlanarPose::new(0.14 + 0.25, 0.18, -60f64.to_radians());
    let joints = solved(&model, target);
    assert!(
        joints.elbow_rad < 0.0,
        "expected the elbow-down branch, got {:?} deg",
        joints.to_degrees()
    );
    assert_within_limits(&model, joints, "fallback branch");
    assert_planar_near(
        model.laser_planar(joints),
        target,
        1e-9,
        1e-9,
        "fallback branch",
    );
}

#[test]
fn solving_on_one_branch_never_falls_back_on_the_other() {
    let model = crawler();
    // The target above, whose elbow-up solution breaks the wrist's limit.
    let target = PlanarPose::new(0.14 + 0.25, 0.18, -60f64.to_radians());
    let err = model
        .solve_on(target, ElbowBranch::Up)
        .expect_err("elbow-up breaks a limit");
    assert!(
        matches!(&err, IkError::JointLimit { joint, .. } if joint == "wrist_pitch"),
        "{err}"
    );
    let down = model
        .solve_on(target, ElbowBranch::Down)
        .unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(down, solved(&model, target));
    // Where both reach, each branch gives its own solution.
    let both = PlanarPose::new(0.34, 0.28, 0.0);
    for branch in [ElbowBranch::Up, ElbowBranch::Down] {
        assert_eq!(
            model.solve_on(both, branch),
            model.solve_with(both, branch),
            "{branch:?}"
        );
    }
}

#[test]
fn an_unreachable_target_is_out_of_reach_with_its_distance() {
    let err = unsolvable(&crawler(), PlanarPose::new(0.14 + 0.40, 0.18, 0.0));
    let IkError::OutOfReach {
        wrist_distance_m,
        min_reach_m,
        max_reach_m,
        ..
    } = err
    else {
        panic!("expected OutOfReach, got {err}");
    };
    assert!(
        (wrist_distance_m - 0.40).abs() < 1e-12,
        "wrist distance {wrist_distance_m} m"
    );
    assert!(
        (max_reach_m - 0.32).abs() < 1e-12,
        "max reach {max_reach_m} m"
    );
    assert!(min_reach_m.abs() < 1e-12, "min reach {min_reach_m} m");
}

/// Asserts that the pose FK gives at `degrees` cannot be solved, for `joint`.
#[track_caller]
fn assert_needs_beyond_limit(degrees: [f64; 3], joint: &str, angle_deg: f64) {
    let model = crawler();
    let target = model.laser_planar(ArmJoints::from_degrees(degrees));
    let err = unsolvable(&model, target);
    let message = err.to_string();
    let IkError::JointLimit {
        joint: named,
        angle_deg: needed_deg,
        lower_deg,
        upper_deg,
        ..
    } = err
    else {
        panic!("expected JointLimit for {joint}, got {message}");
    };
    assert_eq!(named, joint, "{message}");
    assert!(
        (needed_deg.abs() - angle_deg).abs() < 1e-6,
        "needs {needed_deg} deg: {message}"
    );
    assert!(
        lower_deg < -100.0 && upper_deg > 100.0,
        "limits in degrees: {message}"
    );
    assert!(
        message.contains(joint) && message.contains("deg"),
        "{message}"
    );
}

#[test]
fn a_sensor_pitched_past_the_wrist_limit_names_the_wrist() {
    // Straight up, the only solution; the wrist is limited to +-135 deg.
    assert_needs_beyond_limit([0.0, 0.0, 170.0], "wrist_pitch", 170.0);
}

#[test]
fn a_wrist_close_to_the_shoulder_names_the_elbow() {
    // Either branch folds the elbow 175 deg; it is limited to +-170 deg.
    assert_needs_beyond_limit([-80.0, 175.0, -95.0], "elbow_pitch", 175.0);
}

#[test]
fn a_low_reach_behind_names_the_shoulder() {
    // At full stretch both branches lean the shoulder back 150 deg; it stops at 135 deg.
    assert_needs_beyond_limit([-150.0, 0.0, 0.0], "shoulder_pitch", 150.0);
}

#[test]
fn degenerate_and_non_finite_targets_give_errors_not_nan() {
    let model = crawler();
    let shoulder = model.shoulder_in_base();
    // The wrist on the shoulder axis: reachable only with the elbow folded 180 deg.
    let err = unsolvable(&model, PlanarPose::new(shoulder.x, shoulder.z, 0.0));
    assert!(
        matches!(&err, IkError::JointLimit { joint, angle_deg, .. }
            if joint == "elbow_pitch" && angle_deg.is_finite()),
        "{err}"
    );
    for target in [
        PlanarPose::new(f64::NAN, 0.3, 0.0),
        PlanarPose::new(0.2, f64::INFINITY, 0.0),
        PlanarPose::new(0.2, 0.3, f64::NAN),
    ] {
        let err = unsolvable(&model, target);
        assert!(matches!(err, IkError::NonFiniteTarget { .. }), "{err}");
    }
}

#[test]
fn solutions_are_normalised_into_the_half_open_circle() {
    use std::f64::consts::PI;
    let normalize = crate::kinematics::inverse::normalize_angle_rad;
    for (angle_rad, expected_rad) in [
        (PI, PI),
        (-PI, PI),
        (3.0 * PI, PI),
        (-0.5, -0.5),
        (7.0, 7.0 - 2.0 * PI),
    ] {
        let got_rad = normalize(angle_rad);
        assert!(
            (got_rad - expected_rad).abs() < 1e-12,
            "normalize({angle_rad}) = {got_rad}, expected {expected_rad}"
        );
    }
    // A sensor pitched a full turn further is the same target.
    let model = crawler();
    let target = PlanarPose::new(0.3, 0.35, 0.4);
    let turned = PlanarPose {
        pitch_rad: 0.4 + 2.0 * PI,
        ..target
    };
    assert!(solved(&model, turned).max_abs_diff(solved(&model, target)) < 1e-12);
}
