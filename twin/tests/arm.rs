//! The servo arm: reaching commanded joint targets, the paper's 340 mm sensor height, and
//! the robot's stability with the sensor out front.

mod common;

use common::{arm_model, assert_within, backend, inline_scenario, scenario, wait_s};
use crawler_robot::devices::{ArmServos, Clock};
use crawler_robot::kinematics::ArmJoints;

/// Time from the command until the joints stay within `tolerance_rad` of the target, s,
/// watched over `window_s`; `None` if they never settle.
fn settle_time_s(
    robot: &mut crawler_sim::SimBackend,
    target: ArmJoints,
    tolerance_rad: f64,
    window_s: f64,
) -> (Option<f64>, f64) {
    robot
        .set_joint_targets(target)
        .expect("targets within limits");
    let start = robot.now();
    let mut settled_at = None;
    let mut error_rad = f64::INFINITY;
    let step_s = 0.01;
    for _ in 0..(window_s / step_s).round() as usize {
        wait_s(robot, step_s);
        error_rad = robot.joint_angles().expect("angles").max_abs_diff(target);
        if error_rad < tolerance_rad {
            settled_at.get_or_insert((robot.now() - start).as_secs_f64());
        } else {
            settled_at = None;
        }
    }
    (settled_at, error_rad)
}

/// Servo moves: each joint travels at most 5.2 rad/s (0.2 s per 60 deg), so the largest
/// move here (120 deg) takes 0.4 s at full speed; the position loop then settles within
/// 1 deg in a few tenths of a second. Stated settle time: 1.0 s for any move below 180 deg.
#[test]
fn joint_targets_are_reached_within_1_deg_and_settle_within_1_s() {
    let mut robot = backend(&scenario("flat"));
    wait_s(&mut robot, 0.5);
    let targets = [
        [0.0, 0.0, 0.0],
        [60.0, -30.0, -30.0],
        [-45.0, 90.0, -45.0],
        [90.0, 0.0, -90.0],
        [30.0, 60.0, 45.0],
    ];
    for target_deg in targets {
        let target = ArmJoints::from_degrees(target_deg);
        let (settled_s, final_error_rad) =
            settle_time_s(&mut robot, target, 1f64.to_radians(), 2.0);
        let final_error_deg = final_error_rad.to_degrees();
        println!(
            "target {target_deg:?} deg: settled after {settled_s:?} s, final error {final_error_deg:.4} deg"
        );
        assert_within("final joint error, deg", final_error_deg, 0.0, 1.0);
        let settled_s = settled_s.unwrap_or(f64::INFINITY);
        assert_within("settle time to 1 deg, s", settled_s, 0.0, 1.0);
    }
}

#[test]
fn the_sensor_reaches_340_mm_above_the_upper_surface_while_flat() {
    let flat = scenario("flat");
    let arm = arm_model(&flat);
    let mut robot = backend(&flat);
    let shoulder_x_m = arm.shoulder_in_base().x;
    let joints = arm
        .solve_flat_at_height(0.34, shoulder_x_m, 0.0)
        .expect("340 mm is reachable");
    robot.set_joint_targets(joints).expect("targets");
    wait_s(&mut robot, 1.5);
    let world = robot.world();
    let laser = world.world_from_link("laser").expect("laser link");
    let top = world.world_from_link("body_top").expect("body_top link");
    let height_m = (top.inverse() * laser).translation.z;
    assert_within(
        "flat sensor height above the upper surface, m",
        height_m,
        0.338,
        0.342,
    );
    let (roll, pitch, _) = laser.rotation.euler_angles();
    assert_within("sensor roll, deg", roll.to_degrees().abs(), 0.0, 0.5);
    assert_within("sensor pitch, deg", pitch.to_degrees().abs(), 0.0, 0.5);
}

/// The twin counts the arm's touches of the scene from its physics: none while the arm
/// reaches out level above flat ground, one when it is then pitched down into the ground
/// in front (the laser's case meets it) and held there.
#[test]
fn the_twin_counts_each_touch_of_the_arm_and_the_scene() {
    let mut robot = backend(&scenario("flat"));
    wait_s(&mut robot, 0.5);
    robot
        .set_joint_targets(ArmJoints::from_degrees([90.0, 0.0, -90.0]))
        .expect("targets");
    wait_s(&mut robot, 1.5);
    assert_eq!(robot.world().arm_contacts(), &[]);
    // Shoulder and elbow down past level: the forearm's end below the ground at 0.46 m.
    robot
        .set_joint_targets(ArmJoints::from_degrees([120.0, 30.0, -90.0]))
        .expect("targets");
    wait_s(&mut robot, 2.0);
    let contacts = robot.world().arm_contacts();
    println!("{contacts:?}");
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    assert_eq!(contacts[0].scene, "ground");
}

#[test]
fn holding_the_sensor_at_full_forward_reach_does_not_tip_the_robot() {
    let mut robot = backend(&scenario("flat"));
    wait_s(&mut robot, 0.5);
    let start = robot.world().world_from_base();
    // Shoulder and elbow straight and horizontal forward, sensor flat: the arm's largest
    // overturning moment about the front of the tracks.
    robot
        .set_joint_targets(ArmJoints::from_degrees([90.0, 0.0, -90.0]))
        .expect("targets");
    let mut max_tilt_deg: f64 = 0.0;
    for _ in 0..300 {
        wait_s(&mut robot, 0.01);
        max_tilt_deg = max_tilt_deg.max(robot.world().body_tilt_rad().to_degrees());
    }
    let laser = robot.world().world_from_link("laser").expect("laser");
    let reach_m = (start.inverse() * laser).translation.x;
    assert_within(
        "sensor x in base_link at full reach, m",
        reach_m,
        0.45,
        0.47,
    );
    assert_within(
        "largest body tilt while reaching, deg",
        max_tilt_deg,
        0.0,
        1.0,
    );
    let sink_m = (robot.world().world_from_base().translation.z - start.translation.z).abs();
    assert_within("base height change, m", sink_m, 0.0, 0.002);
}

#[test]
fn a_robot_that_tips_over_is_reported_and_the_run_stops() {
    // A 400 mm platform whose front edge is 60 mm behind base_link's origin: the robot's
    // centre of mass is out over the edge and it falls forward off it.
    let mut robot = backend(&inline_scenario(
        r#"
name = "ledge"
[robot]
urdf = "../urdf/crawler.urdf"
position_m = [0.0, 0.0, 0.4]
[[scene.box]]
name = "platform"
size_m = [1.0, 1.0, 0.4]
center_m = [-0.56, 0.0, 0.2]
"#,
    ));
    let mut outcome = Ok(());
    for _ in 0..300 {
        outcome = robot.wait(std::time::Duration::from_millis(10));
        if outcome.is_err() {
            break;
        }
    }
    let err = outcome.expect_err("the robot should have tipped over within 3 s");
    let message = common::error_chain(&err);
    println!("{message}");
    assert!(message.contains("tipped over"), "{message}");
    assert!(
        matches!(
            std::error::Error::source(&err).and_then(|s| s.downcast_ref::<crawler_sim::SimError>()),
            Some(crawler_sim::SimError::TippedOver { .. })
        ),
        "the device error carries the simulator's TippedOver: {err:?}"
    );
    let again = robot.wait(std::time::Duration::from_millis(10));
    assert!(again.is_err(), "a tipped-over run must not carry on");
}
