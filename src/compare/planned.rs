//! The planned arm as a rig: the view planner's loop at a stand, each view it chooses
//! scanned by the same URG-04LX emulation the other rigs use, holding still, and timed as
//! they are (stop-scan-go: the arm's move at its servos' rated speed, and a scan period).

use std::time::Duration;

use crawler_robot::kinematics::ArmJoints;
use crawler_robot::planner::{
    PlannerConfig, PlannerSetup, Region, ViewBudget, ViewCost, ViewSearch, beams_of,
};
use crawler_robot::sensing::ScanTarget;
use crawler_sim::{LrfEmulator, NoiseMode};
use nalgebra::Point3;

use super::rig::{PlannedScan, SCAN_PERIOD_S};
use super::scans::{TakenScans, still_line};
use super::stand::Stand;
use crate::error::{Error, Result};
use crate::formats::report::PlannedViews;
use crate::session::Loaded;
use crate::truth::MapTruth;

/// The planner's views at `stand` as `config` says, of the region the comparison judges
/// (`judged`, world: every rig is judged on it), the arm starting parked as the scenario
/// places it, the sensor's noise seeded by `seed`. Its budget is the rig's time of its
/// scans; a view whose arm would be inside the scene (which the planner, knowing only its
/// scans, did not foresee) is counted as blocked and scans nothing.
pub fn take_planned(
    loaded: &Loaded,
    stand: &Stand,
    config: &PlannerConfig,
    judged: &crawler_sim::scenario::Region,
    seed: u64,
    noise: NoiseMode,
) -> Result<TakenScans> {
    let scenario = &loaded.scenario;
    let interest = judged_in_map(judged, stand);
    let PlannerSetup {
        targets,
        mut map,
        body,
    } = config
        .setup(&loaded.description, &loaded.arm, &interest)
        .map_err(|err| Error::format(scenario.source.display(), format!("[planner]: {err}")))?;
    let tilt = stand.tilt();
    let search = ViewSearch {
        interest: &interest,
        arm: &loaded.arm,
        body: &body,
        map_from_base: tilt.map_from_base(),
        targets: &targets,
        sweeps: config.sweeps,
        facing: &config.facing,
    };
    let budget = ViewBudget {
        budget: Duration::from_secs_f64(config.budget_s),
        min_gain_per_s: config.min_gain_per_s,
        cost: ViewCost {
            settle_s: 0.0,
            scan_s: SCAN_PERIOD_S,
            approach_overshoot_rad: None,
        },
        step_stride: config.step_stride,
    };
    let mut emulator = LrfEmulator::new(&stand.scene_with_body, &scenario.sensors.lrf, seed, noise);
    let geometry = emulator.geometry();
    let limits = loaded.arm.joint_limits();
    let parked = ArmJoints::from_degrees(scenario.robot.arm_deg);
    let mut last = parked;
    let mut lines = Vec::new();
    let mut blocked = 0;
    let mut time_s = 0.0;
    let (views, ended) = map.take_views(
        &search,
        parked,
        &budget,
        |view| -> Result<_> {
            let move_s = last.move_time_s(view.joints, &limits);
            last = view.joints;
            time_s += move_s;
            let planned = PlannedScan {
                sweep: 0,
                target: ScanTarget::View {
                    x_m: view.target.x_m,
                    z_m: view.target.z_m,
                    pitch_rad: view.target.pitch_rad,
                },
                joints: view.joints,
                base_from_laser: loaded.arm.base_from_laser(view.joints),
                links: loaded.arm.link_poses(view.joints),
                move_s,
            };
            let map_from_laser = search.map_from_base * planned.base_from_laser;
            if !stand.clear_of_scene(&planned.links) {
                blocked += 1;
                return Ok((map_from_laser, Vec::new(), Duration::from_secs_f64(move_s)));
            }
            let ranges_mm =
                emulator.scan_still_at(&(stand.world_from_base * planned.base_from_laser));
            let line = still_line(lines.len(), &planned, ranges_mm, time_s, stand, &geometry);
            let beams = beams_of(&line.to_recorded()?);
            lines.push(line);
            time_s += SCAN_PERIOD_S;
            Ok((
                map_from_laser,
                beams,
                Duration::from_secs_f64(move_s + SCAN_PERIOD_S),
            ))
        },
        |_, _| {},
    )?;
    Ok(TakenScans {
        lines,
        blocked,
        time_s,
        planned_views: Some(PlannedViews::new(interest, &views, &ended)),
    })
}

/// The box in the map frame (base_link at `stand`, levelled) that holds the world box
/// `judged`.
fn judged_in_map(judged: &crawler_sim::scenario::Region, stand: &Stand) -> Region {
    let map_from_world = MapTruth::from_start(&stand.world_from_base)
        .world_from_map
        .inverse();
    let mut min_m = [f64::INFINITY; 3];
    let mut max_m = [f64::NEG_INFINITY; 3];
    for corner in 0..8 {
        let world = Point3::from(std::array::from_fn(|axis| {
            if corner & (1 << axis) == 0 {
                judged.min[axis]
            } else {
                judged.max[axis]
            }
        }));
        let in_map = map_from_world * world;
        for axis in 0..3 {
            min_m[axis] = min_m[axis].min(in_map[axis]);
            max_m[axis] = max_m[axis].max(in_map[axis]);
        }
    }
    Region { min_m, max_m }
}
