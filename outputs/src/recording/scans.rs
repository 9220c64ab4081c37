//! Each scan as the controller recorded it, at its time: its points by eq. (1), coloured by
//! height, its error-code beams apart, and the cloud accumulated so far (each scan's points
//! stored once, as their own entity, so that a recording grows with its scans and not with
//! their square).

use super::rr::datatypes::Rgba32;
use crawler_robot::devices::RangeReading;
use crawler_robot::sensing::{RecordedScan, scan_points};
use crawler_sim::scenario::Scenario;
use nalgebra::{Isometry3, Point3};

use super::rr;
use super::scene::WORLD;
use super::urdf_visuals::link_entity;
use super::{Recording, colors};

/// The current scan's points.
pub const SCAN_ENTITY: &str = "world/scan";
/// The current scan's error-code beams.
pub const SCAN_ERRORS_ENTITY: &str = "world/scan/error_beams";
/// Every scan's points so far: scan `i`'s under `world/cloud/<i>` (five digits), logged at
/// its time, so that the cloud at any time is every scan logged by then.
pub const CLOUD_ENTITY: &str = "world/cloud";

/// The entity under `parent` that holds scan `index`'s part of a growing cloud.
pub fn scan_part(parent: &str, index: u32) -> String {
    format!("{parent}/{index:05}")
}

/// Where an error-code beam is drawn: this far out along the beam from the sensor, m.
const ERROR_BEAM_MARK_M: f64 = 0.12;

/// Logs the scans of a run one by one, and the cloud they add up to.
#[derive(Debug)]
pub struct ScanRecorder {
    world_from_map: Isometry3<f64>,
    height_range_m: (f64, f64),
}

impl ScanRecorder {
    /// A recorder placing map-frame scans in the world by `world_from_map` (the twin's truth
    /// of where the robot's map frame lies), colouring heights over `scenario`'s scene.
    pub fn new(recording: &Recording, scenario: &Scenario, world_from_map: Isometry3<f64>) -> Self {
        recording.log_static(link_entity("laser"), &rr::TransformAxes3D::new(0.08));
        Self {
            world_from_map,
            height_range_m: height_range_m(scenario),
        }
    }

    /// Logs `scan` into `recording` at its time and scan index.
    pub fn record(&self, recording: &Recording, scan: &RecordedScan) {
        if !recording.is_enabled() {
            return;
        }
        let world_from_base = self.world_from_map * scan.map_from_base;
        let (points, _) = scan_points(scan, &world_from_base);
        let (low, high) = self.height_range_m;
        let positions: Vec<[f32; 3]> = points.iter().map(|p| to_f32(&p.position_m)).collect();
        let colours: Vec<Rgba32> = points
            .iter()
            .map(|p| colors::ramp(p.position_m.z, low, high))
            .collect();
        let world_from_laser = world_from_base * scan.base_from_laser;
        let (mut marks, mut mark_colours, mut codes) = (Vec::new(), Vec::new(), Vec::new());
        for (_, angle_rad, reading) in scan.scan.beams() {
            if let RangeReading::Error { code } = reading {
                let in_laser = Point3::new(
                    ERROR_BEAM_MARK_M * angle_rad.cos(),
                    ERROR_BEAM_MARK_M * angle_rad.sin(),
                    0.0,
                );
                marks.push(to_f32(&(world_from_laser * in_laser)));
                mark_colours.push(colors::error_code(code));
                codes.push(rr::components::ClassId::from(code));
            }
        }
        recording.at_scan(scan.stamp(), scan.index);
        recording.log(
            SCAN_ENTITY,
            &rr::Points3D::new(positions.iter().copied())
                .with_colors(colours.iter().copied())
                .with_radii([rr::Radius::new_ui_points(2.5)]),
        );
        recording.log(
            scan_part(CLOUD_ENTITY, scan.index),
            &rr::Points3D::new(positions)
                .with_colors(colours)
                .with_radii([rr::Radius::new_ui_points(1.5)]),
        );
        recording.log(
            SCAN_ERRORS_ENTITY,
            &rr::Points3D::new(marks)
                .with_colors(mark_colours)
                .with_class_ids(codes)
                .with_radii([rr::Radius::new_ui_points(2.0)]),
        );
        recording.log(
            format!("{WORLD}/scan_origin"),
            &rr::Points3D::new([to_f32(&Point3::from(world_from_laser.translation.vector))])
                .with_colors([colors::ROBOT])
                .with_labels([format!("scan {}", scan.index)]),
        );
    }
}

/// The heights points are coloured over: the scene's lowest and highest box faces, mesh
/// vertices and height-map samples (and the ground), m.
fn height_range_m(scenario: &Scenario) -> (f64, f64) {
    let scene = &scenario.scene;
    let boxes = scene.boxes.iter().map(|b| {
        let [roll, pitch, yaw] = b.rpy_deg.map(f64::to_radians);
        let rotation = nalgebra::Rotation3::from_euler_angles(roll, pitch, yaw);
        // The box's vertical half extent: its axes' z components times its half sizes.
        let half_z: f64 = (0..3)
            .map(|i| rotation[(2, i)].abs() * b.size_m[i] / 2.0)
            .sum();
        (b.center_m[2] - half_z, b.center_m[2] + half_z)
    });
    let meshes = scene.meshes.iter().map(|m| m.z_range_m());
    let heightmaps = scene.heightmaps.iter().map(|h| h.z_range_m());
    boxes
        .chain(meshes)
        .chain(heightmaps)
        .fold((0.0_f64, 0.3_f64), |(low, high), (z_low, z_high)| {
            (low.min(z_low), high.max(z_high))
        })
}

pub fn to_f32(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}
