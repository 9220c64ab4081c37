//! Forward kinematics against poses worked out by hand from the URDF.

use super::*;

#[test]
fn at_zero_the_arm_stands_straight_up_with_the_sensor_340_mm_above_the_top() {
    let model = crawler();
    let poses = model.link_poses(ArmJoints::default());
    let names: Vec<&str> = poses.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(names, ["upper_arm", "forearm", "laser"]);
    for ((name, base_from_link), expected_z_m) in poses.iter().zip([0.18, 0.34, 0.50]) {
        let origin = base_from_link.translation.vector;
        assert!(
            (origin - nalgebra::Vector3::new(0.14, 0.0, expected_z_m)).norm() < 1e-12,
            "{name} origin at {origin:?}, expected (0.14, 0, {expected_z_m})"
        );
    }
    let laser = model.laser_planar(ArmJoints::default());
    assert_planar_near(
        laser,
        PlanarPose::new(0.14, 0.50, 0.0),
        1e-12,
        1e-12,
        "laser at zero",
    );
    let height_m = laser.z_m - model.body_top_height_m();
    assert!(
        (height_m - 0.34).abs() < 1e-12,
        "height above the top {height_m} m"
    );
}

#[test]
fn a_positive_shoulder_angle_leans_the_arm_forward() {
    let laser = crawler().laser_planar(ArmJoints::from_degrees([90.0, 0.0, 0.0]));
    assert_planar_near(
        laser,
        PlanarPose::new(0.14 + 0.32, 0.18, 90f64.to_radians()),
        1e-12,
        1e-12,
        "arm horizontal forward",
    );
}

#[test]
fn a_positive_wrist_angle_pitches_the_sensor_nose_down() {
    let model = crawler();
    let joints = ArmJoints::from_degrees([0.0, 0.0, 30.0]);
    let nose_in_base = model.base_from_laser(joints).rotation * nalgebra::Vector3::x();
    assert!(
        nose_in_base.z < -0.49 && nose_in_base.x > 0.86,
        "laser x axis in base_link {nose_in_base:?}, expected (cos 30, 0, -sin 30)"
    );
    let pitch_deg = model.laser_planar(joints).pitch_rad.to_degrees();
    assert!(
        (pitch_deg - 30.0).abs() < 1e-9,
        "laser pitch {pitch_deg} deg"
    );
}

#[test]
fn the_elbow_axis_sign_is_taken_from_the_urdf() {
    let text = edited(
        "<axis xyz=\"0 1 0\"/>\n    <limit lower=\"-2.9671\"",
        "<axis xyz=\"0 -1 0\"/>\n    <limit lower=\"-2.9671\"",
    );
    // With the axis reversed a positive elbow angle leans the forearm backward.
    let laser = model_of(&text).laser_planar(ArmJoints::from_degrees([0.0, 90.0, 0.0]));
    assert_planar_near(
        laser,
        PlanarPose::new(0.14 - 0.16, 0.34, -90f64.to_radians()),
        1e-12,
        1e-12,
        "forearm back with a -y elbow axis",
    );
}
