//! A wall in front of the twin's URG-04LX, and the exact ranges its beams should read:
//! the fixture of the range finder's tests.

use crawler_robot::devices::{LaserScan, RangeFinder, ScanGeometry};
use crawler_sim::lrf::LASER_LINK;
use crawler_sim::scenario::{Scenario, Surface};
use crawler_sim::{NoiseMode, SimBackend};
use nalgebra::{Isometry3, Vector3};

use super::{backend_with, description, inline_scenario, wait_s};

/// The device's step geometry.
pub const GEOMETRY: ScanGeometry = ScanGeometry::URG_04LX;

/// The robot at the origin facing +x, sensor flat at its start pose, with `boxes` (TOML
/// `[[scene.box]]` tables) around it.
pub fn scenario_with(boxes: &str) -> Scenario {
    inline_scenario(&format!(
        "name = \"sensors\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n{boxes}"
    ))
}

/// A wall across the x axis, 12 m wide and 1.5 m high, whose near face is the plane
/// `x = face_x_m`; in front of the robot for a positive `face_x_m`, behind it otherwise.
pub fn wall(face_x_m: f64, surface: Surface) -> String {
    let thickness_m = 0.2;
    let center_x_m = face_x_m + thickness_m / 2.0 * face_x_m.signum();
    format!(
        "[[scene.box]]\nname = \"wall\"\nsize_m = [{thickness_m}, 12.0, 1.5]\n\
         center_m = [{center_x_m}, 0.0, 0.75]\nsurface = \"{}\"\n",
        surface.key()
    )
}

/// The laser's ground-truth pose.
pub fn world_from_laser(robot: &SimBackend) -> Isometry3<f64> {
    robot
        .world()
        .world_from_link(LASER_LINK)
        .expect("the crawler has a laser link")
}

/// The unit direction of beam `step` in the world.
pub fn beam_in_world(pose: &Isometry3<f64>, step: u16) -> Vector3<f64> {
    let angle_rad = GEOMETRY.angle_rad(step);
    pose.rotation * Vector3::new(angle_rad.cos(), angle_rad.sin(), 0.0)
}

/// Exact range from `pose` along beam `step` to the plane `x = face_x_m`, mm (infinite
/// when the beam points away from it).
pub fn range_to_plane_x_mm(pose: &Isometry3<f64>, step: u16, face_x_m: f64) -> f64 {
    let direction = beam_in_world(pose, step);
    let range_m = (face_x_m - pose.translation.x) / direction.x;
    if range_m > 0.0 {
        range_m * 1e3
    } else {
        f64::INFINITY
    }
}

/// The step closest to `angle_deg` in the laser frame.
pub fn step_at_deg(angle_deg: f64) -> u16 {
    let steps_per_deg = f64::from(GEOMETRY.steps_per_turn) / 360.0;
    (f64::from(GEOMETRY.front_step) + angle_deg * steps_per_deg).round() as u16
}

pub fn raw_at(scan: &LaserScan, step: u16) -> u16 {
    scan.ranges_mm[usize::from(step - GEOMETRY.first_step)]
}

pub fn scan(robot: &mut SimBackend) -> LaserScan {
    robot.scan().unwrap_or_else(|err| panic!("scan: {err}"))
}

/// A settled robot (1 s after the start) in front of a wall `distance_m` ahead of its
/// laser, and where that wall's face is.
pub fn facing_wall(
    distance_m: f64,
    surface: Surface,
    seed: u64,
    noise: NoiseMode,
) -> (SimBackend, f64) {
    facing_wall_with(distance_m, surface, "", seed, noise)
}

/// The same with `extra` TOML (a `[profile]` table, say) in the scenario.
pub fn facing_wall_with(
    distance_m: f64,
    surface: Surface,
    extra: &str,
    seed: u64,
    noise: NoiseMode,
) -> (SimBackend, f64) {
    // The sensor's start pose is fixed by the URDF and the default arm angles; place the
    // wall from it, then let the robot settle.
    let probe = backend_with(&scenario_with(""), 0, NoiseMode::None);
    let face_x_m = world_from_laser(&probe).translation.x + distance_m;
    let scenario = scenario_with(&format!("{}{extra}", wall(face_x_m, surface)));
    // The robot of the scenario's error profile (none under the default `ideal`).
    let mut robot = SimBackend::from_scenario(&scenario, &description(&scenario), seed, noise)
        .unwrap_or_else(|err| panic!("{err}"));
    wait_s(&mut robot, 1.0);
    (robot, face_x_m)
}
