//! Holding still on a slope, and the determinism contract: the same scenario stepped twice
//! gives bit-identical states.

mod common;

use common::{assert_within, backend, inline_scenario, scenario, wait_s};
use crawler_robot::devices::{ArmServos, TrackDrive, TrackSpeeds};
use crawler_robot::kinematics::ArmJoints;

/// A 10 deg ramp (3 m x 2 m x 0.2 m box, pitched nose-up about y) with the robot standing
/// on it, facing uphill, 2 mm above its surface.
fn slope_scenario(slope_deg: f64) -> String {
    let slope = slope_deg.to_radians();
    let center = nalgebra::Vector3::new(0.0, 0.0, 0.6);
    // rpy pitch about +y tilts +x downward; a nose-up ramp has negative pitch.
    let rotation = nalgebra::UnitQuaternion::from_euler_angles(0.0, -slope, 0.0);
    let surface = center + rotation * nalgebra::Vector3::new(0.0, 0.0, 0.1 + 0.002);
    format!(
        r#"
name = "slope"
[robot]
urdf = "../urdf/crawler.urdf"
position_m = [{}, {}, {}]
rpy_deg = [0.0, {}, 0.0]
[[scene.box]]
name = "ramp"
size_m = [3.0, 2.0, 0.2]
center_m = [{}, {}, {}]
rpy_deg = [0.0, {}, 0.0]
"#,
        surface.x, surface.y, surface.z, -slope_deg, center.x, center.y, center.z, -slope_deg
    )
}

#[test]
fn standing_on_a_10_deg_slope_with_tracks_stopped_the_robot_stays_within_5_mm_over_5_s() {
    let mut robot = backend(&inline_scenario(&slope_scenario(10.0)));
    robot.set_track_speeds(TrackSpeeds::STOP).expect("stop");
    wait_s(&mut robot, 1.0); // land and settle
    let start = robot.world().world_from_base();
    let (_, pitch, _) = start.rotation.euler_angles();
    assert_within(
        "body pitch on the ramp, deg",
        pitch.to_degrees(),
        -10.5,
        -9.5,
    );
    wait_s(&mut robot, 5.0);
    let end = robot.world().world_from_base();
    let moved_m = (end.translation.vector - start.translation.vector).norm();
    assert_within("creep over 5 s on a 10 deg slope, m", moved_m, 0.0, 0.005);
}

/// Drives an arc while moving the arm, and returns every body's state bits after each
/// tenth of a second.
fn run_once() -> Vec<Vec<u32>> {
    let mut robot = backend(&scenario("flat"));
    robot
        .set_track_speeds(TrackSpeeds {
            left_mps: 0.12,
            right_mps: 0.2,
        })
        .expect("command");
    robot
        .set_joint_targets(ArmJoints::from_degrees([45.0, 30.0, -75.0]))
        .expect("targets");
    let mut states = Vec::new();
    for _ in 0..20 {
        wait_s(&mut robot, 0.1);
        states.push(robot.world().state_bits());
    }
    states
}

#[test]
fn the_same_scenario_stepped_twice_gives_bit_identical_states() {
    let first = run_once();
    let second = run_once();
    assert!(!first.is_empty() && !first[0].is_empty());
    let differing = first.iter().zip(&second).filter(|(a, b)| a != b).count();
    assert_eq!(
        differing,
        0,
        "{differing} of {} snapshots differ",
        first.len()
    );
    assert_ne!(
        first[0], first[19],
        "the robot moved, so the check compares a real motion"
    );
}
