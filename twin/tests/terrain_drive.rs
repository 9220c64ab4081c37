//! Driving on scene meshes and height maps: the tracks slide over the seams between
//! triangles (parry's internal-edge fix) instead of catching on them, so a finely
//! triangulated flat floor drives like the ground plane, and a mound is crossed straight.
//! Without the fix (measured): the mesh floor drove at 0.83 of the ground's speed, and the
//! mound turned the robot 2.0 deg and held it back to x = 0.66 m (0.98 with it).

mod common;

use std::fmt::Write as _;

use common::{assert_within, backend, root, scenario, temp_files, wait_s};
use crawler_robot::devices::{TrackDrive, TrackSpeeds};
use crawler_sim::scenario::Scenario;

const SPEED_MPS: f64 = 0.2;
const SPAN_S: f64 = 4.0;

/// Straight driving at SPEED_MPS: the speed along the start heading after a second to
/// accelerate, the sideways drift and the body's height change over SPAN_S, and the
/// heading change, deg.
fn drive(scenario: &Scenario) -> (f64, f64, f64, f64) {
    let mut robot = backend(scenario);
    robot
        .set_track_speeds(TrackSpeeds::straight(SPEED_MPS))
        .expect("command");
    wait_s(&mut robot, 1.0);
    let start = robot.world().world_from_base();
    wait_s(&mut robot, SPAN_S);
    let end = robot.world().world_from_base();
    let travelled = end.translation.vector - start.translation.vector;
    let heading = start.rotation * nalgebra::Vector3::x();
    let along = travelled.dot(&heading);
    let sideways = (travelled - heading * along).xy().norm();
    let (_, _, yaw0) = start.rotation.euler_angles();
    let (_, _, yaw1) = end.rotation.euler_angles();
    (
        along / SPAN_S,
        sideways,
        travelled.z,
        (yaw1 - yaw0).to_degrees(),
    )
}

/// A scenario in a temporary folder (the robot description by absolute path), with the
/// robot at x = -1 m and `scene` instead of the ground.
fn scene_scenario(scene: &str, files: &[(&str, &str)]) -> (tempfile::TempDir, Scenario) {
    let urdf = root().join("urdf/crawler.urdf");
    let text = format!(
        "name = \"t\"\n[robot]\nurdf = \"{}\"\nposition_m = [-1.0, 0.0, 0.0]\n\
         arm_deg = [-60.0, 120.0, -60.0]\n[scene.ground]\nenabled = false\n{scene}",
        urdf.display()
    );
    let mut all = vec![("scenario.toml", text.as_str())];
    all.extend_from_slice(files);
    let dir = temp_files(&all);
    let scenario = Scenario::read_file(dir.path().join("scenario.toml"))
        .unwrap_or_else(|err| panic!("{}", common::error_chain(&err)));
    (dir, scenario)
}

/// A flat floor at z = 0, 3 m x 1.2 m, in 4 cm squares of two triangles each (4500
/// triangles), wound counter-clockwise seen from above.
fn tessellated_floor_obj() -> String {
    let (nx, ny, cell) = (75, 30, 0.04);
    let mut text = String::from("g floor\n");
    for i in 0..=nx {
        for j in 0..=ny {
            let (x, y) = (-1.5 + i as f64 * cell, -0.6 + j as f64 * cell);
            let _ = writeln!(text, "v {x:.4} {y:.4} 0");
        }
    }
    let index = |i: usize, j: usize| i * (ny + 1) + j + 1;
    for i in 0..nx {
        for j in 0..ny {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            let _ = writeln!(text, "f {a} {b} {c}\nf {a} {c} {d}");
        }
    }
    text
}

/// Driving straight on `floor` (named `what`) goes at the ground plane's `flat_mps`
/// within 3 %, 1 cm sideways, 2 mm up or down and 1 deg of heading.
fn assert_drives_like_the_ground(what: &str, floor: &Scenario, flat_mps: f64) {
    let (mps, sideways_m, rise_m, turn_deg) = drive(floor);
    assert_within(
        &format!("{what}: speed / ground speed"),
        mps / flat_mps,
        0.97,
        1.03,
    );
    assert_within(&format!("{what}: sideways drift, m"), sideways_m, 0.0, 0.01);
    assert_within(&format!("{what}: height change, m"), rise_m, -0.002, 0.002);
    assert_within(&format!("{what}: heading change, deg"), turn_deg, -1.0, 1.0);
}

#[test]
fn a_finely_triangulated_floor_drives_like_the_ground_plane() {
    let (flat_mps, _, _, _) = drive(&scenario("flat"));
    let obj = tessellated_floor_obj();
    let (_dir, on_mesh) = scene_scenario(
        "[[scene.mesh]]\nname = \"floor\"\nfile = \"floor.obj\"\n",
        &[("floor.obj", &obj)],
    );
    assert_drives_like_the_ground("the mesh floor", &on_mesh, flat_mps);
    // The same floor as a 76 x 31 height map of zeros.
    let rows = vec![format!("[{}]", vec!["0.0"; 76].join(", ")); 31].join(", ");
    let (_dir, on_map) = scene_scenario(
        &format!(
            "[[scene.heightmap]]\nname = \"floor\"\nsize_x_m = 3.0\nsize_y_m = 1.2\n\
             center_m = [0.0, 0.0, 0.0]\nheights_m = [{rows}]\n"
        ),
        &[],
    );
    assert_drives_like_the_ground("the height-map floor", &on_map, flat_mps);
}

#[test]
fn the_robot_drives_over_a_height_map_mound() {
    // A mound 4 cm high and 0.6 m long across the whole path, on a 5 cm grid.
    let (nx, ny) = (61, 25);
    let rows: Vec<String> = (0..ny)
        .map(|_| {
            let heights: Vec<String> = (0..nx)
                .map(|j| {
                    let x = -1.5 + 3.0 * j as f64 / (nx - 1) as f64;
                    let h = if x.abs() < 0.3 {
                        0.02 * (1.0 + (std::f64::consts::PI * x / 0.3).cos())
                    } else {
                        0.0
                    };
                    format!("{h:.5}")
                })
                .collect();
            format!("[{}]", heights.join(", "))
        })
        .collect();
    let (_dir, mound) = scene_scenario(
        &format!(
            "[[scene.heightmap]]\nname = \"mound\"\nsize_x_m = 3.0\nsize_y_m = 1.2\n\
             center_m = [0.0, 0.0, 0.0]\nheights_m = [{}]\n",
            rows.join(", ")
        ),
        &[],
    );
    let mut robot = backend(&mound);
    robot
        .set_track_speeds(TrackSpeeds::straight(SPEED_MPS))
        .expect("command");
    // From x = -1 m, 10 s at 0.2 m/s takes the robot over the mound and off its far side.
    wait_s(&mut robot, 10.0);
    let end = robot.world().world_from_base();
    let (_, _, yaw) = end.rotation.euler_angles();
    assert_within(
        "x after 10 s over the mound, m",
        end.translation.x,
        0.6,
        1.1,
    );
    assert_within("heading after the mound, deg", yaw.to_degrees(), -2.0, 2.0);
    assert_within(
        "height after the mound, m",
        end.translation.z,
        -0.005,
        0.005,
    );
}
