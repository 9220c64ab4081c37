//! A rig's scans at a stand: each planned pose checked clear of the scene, scanned by the
//! emulated URG-04LX holding still, and recorded as a run's scan lines with their truth.

use crawler_robot::devices::ScanGeometry;
use crawler_robot::sensing::scan_points;
use crawler_sim::LrfEmulator;
use crawler_sim::NoiseMode;
use crawler_sim::scenario::Scenario;
use nalgebra::{Isometry3, Point3};

use super::rig::{PlannedScan, SCAN_PERIOD_S};
use super::stand::Stand;
use crate::error::Result;
use crate::evaluation::{FaceGrid, PointHash, points_on_faces};
use crate::formats::report::PlannedViews;
use crate::formats::{ScanLine, StoredPose, StoredTruth};
use crate::truth::MapTruth;

/// What a rig took at a stand.
#[derive(Debug, Clone)]
pub struct TakenScans {
    /// The scans, as a run's lines (with truth).
    pub lines: Vec<ScanLine>,
    /// Planned scans not taken: out of the arm's reach, or a link would have been inside
    /// the scene.
    pub blocked: usize,
    /// Robot time of moving and scanning, stop-scan-go, s.
    pub time_s: f64,
    /// The planner's views (scan `i` is view `i`) and why it stopped, as a planned run's
    /// report gives them; `None` for a rig that follows a plan.
    pub planned_views: Option<PlannedViews>,
}

/// Takes `plan` at `stand`: the sensor casts against the scene and the robot's body, with
/// the scenario's reading model and noise (`noise`, seeded by `seed`).
pub fn take_scans(
    scenario: &Scenario,
    stand: &Stand,
    plan: &[PlannedScan],
    seed: u64,
    noise: NoiseMode,
) -> TakenScans {
    let mut emulator = LrfEmulator::new(&stand.scene_with_body, &scenario.sensors.lrf, seed, noise);
    let geometry = emulator.geometry();
    let mut lines = Vec::with_capacity(plan.len());
    let mut blocked = 0;
    let mut time_s = 0.0;
    for planned in plan {
        time_s += planned.move_s;
        if !stand.clear_of_scene(&planned.links) {
            blocked += 1;
            continue;
        }
        let world_from_laser = stand.world_from_base * planned.base_from_laser;
        let ranges_mm = emulator.scan_still_at(&world_from_laser);
        lines.push(still_line(
            lines.len(),
            planned,
            ranges_mm,
            time_s,
            stand,
            &geometry,
        ));
        time_s += SCAN_PERIOD_S;
    }
    TakenScans {
        lines,
        blocked,
        time_s,
        planned_views: None,
    }
}

/// The scan `planned` took holding still at `time_s` (s of the rig's time), `ranges_mm`,
/// as the `index`-th of a run's scan lines, with its truth at `stand`.
pub fn still_line(
    index: usize,
    planned: &PlannedScan,
    ranges_mm: Vec<u16>,
    time_s: f64,
    stand: &Stand,
    geometry: &ScanGeometry,
) -> ScanLine {
    let tilt = stand.tilt();
    let world_from_laser = stand.world_from_base * planned.base_from_laser;
    ScanLine {
        index: u32::try_from(index).unwrap_or(u32::MAX),
        sweep: planned.sweep,
        target: planned.target,
        // `time_s` is the sweep's start (step 0); the line's time is its first beam.
        first_beam_ns: ((time_s + geometry.time_of_step(geometry.first_step).as_secs_f64()) * 1e9)
            .round() as u64,
        device_stamp_ms: None,
        first_step: geometry.first_step,
        last_step: geometry.last_step,
        ranges_mm,
        joints_rad: planned.joints.to_array(),
        tilt,
        base_from_laser: StoredPose::from_isometry(&planned.base_from_laser),
        map_from_base: StoredPose::from_isometry(&tilt.map_from_base()),
        range_offset_m: 0.0,
        // scan_still_at: the rig stands still during the sweep.
        motion: Default::default(),
        truth: Some(StoredTruth {
            world_from_base: StoredPose::from_isometry(&stand.world_from_base),
            world_from_laser: StoredPose::from_isometry(&world_from_laser),
        }),
    }
}

/// The region's coverage as `lines` (at `world_from_base`) grow, on `grids`: after each
/// scan, its end (its stamp and a scan period, s of the rig's time) and the fraction of
/// the exposed area whose grid points a measured point has come within reach of.
pub fn coverage_by_time(
    grids: &[FaceGrid],
    lines: &[ScanLine],
    world_from_base: &Isometry3<f64>,
) -> Result<Vec<[f64; 2]>> {
    let total_m2: f64 = grids.iter().map(FaceGrid::area_m2).sum();
    let mut covered: Vec<Vec<bool>> = grids.iter().map(|g| vec![false; g.points.len()]).collect();
    let mut covered_m2 = 0.0;
    let mut curve = Vec::with_capacity(lines.len());
    for line in lines {
        let points = world_points(std::slice::from_ref(line), world_from_base)?;
        let on_faces = points_on_faces(grids, &points);
        for ((grid, seen), on_face) in grids.iter().zip(&mut covered).zip(&on_faces) {
            if on_face.is_empty() {
                continue;
            }
            let hash = PointHash::new(on_face);
            for (point, seen) in grid.points.iter().zip(seen.iter_mut()) {
                if !*seen && hash.any_near(&point.point_m) {
                    *seen = true;
                    covered_m2 += point.area_m2;
                }
            }
        }
        let end_s = line.step0_stamp().as_secs_f64() + SCAN_PERIOD_S;
        let fraction = if total_m2 > 0.0 {
            covered_m2 / total_m2
        } else {
            0.0
        };
        curve.push([end_s, fraction]);
    }
    Ok(curve)
}

/// Every valid beam of `lines` by eq. (1), in the world: the map frame is base_link at
/// `world_from_base`, levelled.
pub fn world_points(
    lines: &[ScanLine],
    world_from_base: &Isometry3<f64>,
) -> Result<Vec<Point3<f64>>> {
    let world_from_map = MapTruth::from_start(world_from_base).world_from_map;
    let mut points = Vec::new();
    for line in lines {
        let scan = line.to_recorded()?;
        let (in_map, _) = scan_points(&scan, &scan.map_from_base);
        points.extend(in_map.iter().map(|p| world_from_map * p.position_m));
    }
    Ok(points)
}
