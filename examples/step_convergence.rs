//! How the physics time step changes what the twin predicts: the corridor's heading drift,
//! a robot standing on a 10 deg slope, spinning in place, and the valley's reference
//! points, each at every step given, set against the finest.
//!
//! Run it with `cargo run --release --example step_convergence` (steps 8, 4, 2, 1 and
//! 0.125 ms; about three minutes on one core), or name the steps in ms and any fields to
//! set in every run, as `twin run --set` takes them:
//! `cargo run --release --example step_convergence -- 8 1 0.25 physics.track_friction=0.8`.

use std::path::Path;
use std::time::Duration;

use crawler_robot::description::{RobotDescription, pose_to_isometry};
use crawler_robot::devices::{Clock, TrackDrive, TrackSpeeds};
use crawler_robot::mapper::MappingMethod;
use crawler_sim::{SimBackend, SimWorld};
use crawler_twin::experiment::parse_setting;
use crawler_twin::{Experiment, NoiseMode, ProfileName};
use nalgebra::Vector3;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;
/// Sets the step and the settings in an experiment.
type Set<'a> = dyn Fn(Experiment) -> Result<Experiment> + 'a;

/// What one step gives.
struct AtStep {
    step_ms: f64,
    corridor_ate_mm: f64,
    corridor_heading_deg: f64,
    creep_mm: f64,
    spin_ratio: f64,
    valley_points_m: Vec<[f64; 3]>,
}

fn main() -> Result<()> {
    let (settings, steps): (Vec<String>, Vec<String>) =
        std::env::args().skip(1).partition(|arg| arg.contains('='));
    let mut steps_ms: Vec<f64> = steps
        .iter()
        .map(|arg| arg.parse())
        .collect::<std::result::Result<_, _>>()?;
    if steps_ms.is_empty() {
        steps_ms = vec![8.0, 4.0, 2.0, 1.0, 0.125];
    }
    let mut rows = Vec::new();
    for &step_ms in &steps_ms {
        let step_s = step_ms * 1e-3;
        let set = |experiment: Experiment| -> Result<Experiment> {
            let mut experiment = experiment.with_field("physics.time_step_s", step_s)?;
            for setting in &settings {
                let (field, value) = parse_setting(setting)?;
                experiment = experiment.with_field(&field, value)?;
            }
            Ok(experiment)
        };
        let (corridor_ate_mm, corridor_heading_deg) = corridor(&set)?;
        rows.push(AtStep {
            step_ms,
            corridor_ate_mm,
            corridor_heading_deg,
            creep_mm: slope_creep_mm(&set)?,
            spin_ratio: spin_ratio(&set)?,
            valley_points_m: valley_points(&set)?,
        });
        eprintln!("{step_ms} ms done");
    }
    let finest = rows
        .iter()
        .min_by(|a, b| a.step_ms.total_cmp(&b.step_ms))
        .ok_or("no steps")?;
    println!(
        "| step | corridor odometry ATE | corridor heading | creep on 10 deg, 60 s | spin / no-slip | valley points vs {} ms |",
        finest.step_ms
    );
    println!("|---|---|---|---|---|---|");
    for row in &rows {
        let off = |now: f64, reference: f64| 100.0 * (now - reference) / reference;
        let points_mm = row
            .valley_points_m
            .iter()
            .zip(&finest.valley_points_m)
            .map(|(a, b)| (Vector3::from(*a) - Vector3::from(*b)).norm() * 1e3)
            .fold(0.0, f64::max);
        println!(
            "| {} ms | {:.1} mm ({:+.1} %) | {:.2} deg ({:+.1} %) | {:.4} mm | {:.4} | {:.2} mm |",
            row.step_ms,
            row.corridor_ate_mm,
            off(row.corridor_ate_mm, finest.corridor_ate_mm),
            row.corridor_heading_deg,
            off(row.corridor_heading_deg, finest.corridor_heading_deg),
            row.creep_mm,
            row.spin_ratio,
            points_mm,
        );
    }
    Ok(())
}

/// The corridor on the exact twin: its odometry ATE, mm, and the true heading it ends
/// at (the drive is straight; the skid-steer's slip turns it), deg.
fn corridor(set: &Set) -> Result<(f64, f64)> {
    let outcome =
        set(Experiment::load("scenarios/corridor.toml")?.with_profile(ProfileName::Ideal)?)?
            .run_twin()?;
    let mapping = outcome.report.as_mapping().ok_or("not a mapping run")?;
    let odometry = mapping
        .mapping
        .get(&MappingMethod::Odometry)
        .and_then(|metrics| metrics.truth.as_ref())
        .ok_or("no odometry figures")?;
    let yaw = |line: &crawler_twin::formats::ScanLine| -> Result<f64> {
        let truth = line.truth.as_ref().ok_or("a scan without truth")?;
        Ok(truth
            .world_from_base
            .to_isometry()
            .rotation
            .euler_angles()
            .2)
    };
    let first = outcome.lines.first().ok_or("no scans")?;
    let last = outcome.lines.last().ok_or("no scans")?;
    Ok((odometry.ate_rms_mm, (yaw(last)? - yaw(first)?).to_degrees()))
}

/// The valley on the exact twin without range noise: each reference point as measured, in
/// the world, m.
fn valley_points(set: &Set) -> Result<Vec<[f64; 3]>> {
    let valley = Experiment::load("scenarios/valley.toml")?.with_profile(ProfileName::Ideal)?;
    let outcome = set(valley.with_noise(NoiseMode::None))?.run_twin()?;
    let sensing = outcome.report.as_sensing().ok_or("not a sensing run")?;
    Ok(sensing
        .reference_points
        .iter()
        .map(|point| point.measured_in_world_m)
        .collect())
}

/// How far the robot of `scenarios/slope_10deg.toml` (on a 10 deg ramp, facing uphill),
/// tracks stopped, creeps over a minute once it has settled, mm.
fn slope_creep_mm(set: &Set) -> Result<f64> {
    let mut robot = twin(set(Experiment::load("scenarios/slope_10deg.toml")?)?)?;
    robot.set_track_speeds(TrackSpeeds::STOP)?;
    robot.wait(Duration::from_secs(1))?;
    let start = robot.world().world_from_base().translation.vector;
    robot.wait(Duration::from_secs(60))?;
    let end = robot.world().world_from_base().translation.vector;
    Ok((end - start).norm() * 1e3)
}

/// The yaw rate spinning in place on `scenarios/flat.toml` (belts at 0.2 m/s), over the rate the
/// belts would turn the robot without slip.
fn spin_ratio(set: &Set) -> Result<f64> {
    let mut robot = twin(set(Experiment::load("scenarios/flat.toml")?)?)?;
    let belt_mps = 0.2;
    robot.set_track_speeds(TrackSpeeds::spin(belt_mps))?;
    robot.wait(Duration::from_secs(1))?;
    let tick = Duration::from_millis(20);
    let ticks = 200;
    let mut yaw_rad = 0.0;
    let mut previous = robot.world().world_from_base().rotation;
    for _ in 0..ticks {
        robot.wait(tick)?;
        let now = robot.world().world_from_base().rotation;
        yaw_rad += (previous.inverse() * now).euler_angles().2;
        previous = now;
    }
    let description = RobotDescription::read_file(Path::new("urdf/crawler.urdf"))?;
    let y = |joint: &str| -> Result<f64> {
        let joint = description.joint(joint).ok_or("no track mount joint")?;
        Ok(pose_to_isometry(&joint.origin).translation.y)
    };
    let separation_m = (y("left_track_mount")? - y("right_track_mount")?).abs();
    let no_slip_radps = 2.0 * belt_mps / separation_m;
    Ok(yaw_rad / (ticks as f64 * tick.as_secs_f64()) / no_slip_radps)
}

/// The twin of an experiment's scenario behind the device traits.
fn twin(experiment: Experiment) -> Result<SimBackend> {
    let scenario = experiment.scenario();
    let description = RobotDescription::read_file(scenario.urdf_path())?;
    let world = SimWorld::new(scenario, &description)?;
    Ok(SimBackend::new(world, scenario, 0, NoiseMode::None)?)
}
