//! `twin run` of a moving-mapping scenario (paper sec. VI): the robot drives and scans as
//! the paper's experiment, then the mapper places the scans three ways (odometry only,
//! ICP against the nearest-height scan, ICP against the interpolated model) and each map
//! and trajectory is measured against the ground truth.

mod metrics;
mod tum;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Context;
use crawler_robot::cloud::write_ply;
use crawler_robot::description::pose_to_isometry;
use crawler_robot::devices::Clock;
use crawler_robot::mapper::{MapResult, MappingMethod, map_scans};
use crawler_robot::sensing::run_moving;
use crawler_robot::time::Timestamp;
use crawler_sim::scenario::{MappingSpec, Scenario};
use crawler_sim::{SceneDistance, SimBackend, SimWorld};
use nalgebra::Isometry3;
use serde::Serialize;

use crate::loaded::Loaded;
use crate::recording::{RecordedRobot, Recording, ScanRecorder, colors};
use crate::run::scan_log::{self, ScanLine, ScanLogWriter, StoredPose};
use crate::run::{MapTruth, RunHeader, RunMeta, RunOptions};
pub use metrics::MethodMetrics;

/// The report of a mapping run.
#[derive(Debug, Clone, Serialize)]
pub struct MappingReport {
    #[serde(flatten)]
    pub header: RunHeader,
    /// The map frame (base_link at the start, levelled) in the world.
    pub map_origin_in_world: StoredPose,
    /// Each method's figures, keyed `odometry`, `icp_nearest`, `icp_interpolated`.
    pub mapping: BTreeMap<&'static str, MethodMetrics>,
    /// The three methods ordered by ATE, best first, as measured.
    pub ate_order: Vec<&'static str>,
}

/// Drives the run of `loaded`'s `[mapping]` and writes its outputs into `out`; returns the
/// report.
pub fn execute(
    loaded: &Loaded,
    spec: &MappingSpec,
    path: &Path,
    out: &Path,
    options: &RunOptions,
    recording: &Recording,
) -> anyhow::Result<MappingReport> {
    let wall = Instant::now();
    let scenario = &loaded.scenario;
    let world = SimWorld::new(scenario, &loaded.description)?;
    let mut robot = SimBackend::new(world, scenario, options.seed, options.noise)?;
    let base_from_imu = crate::run::base_from_imu(loaded)?;
    let mut recorded = RecordedRobot::new(&mut robot, recording, base_from_imu);
    recorded.wait(Duration::from_secs_f64(crate::run::LANDING_S))?;
    let world_from_map =
        MapTruth::from_start(&recorded.inner().world().world_from_base()).world_from_map;

    let scans_path = out.join("scans.jsonl");
    let mut log = ScanLogWriter::create(&scans_path)?;
    let outcome = drive_logged(
        &mut recorded,
        loaded,
        spec,
        recording,
        world_from_map,
        &mut log,
    )?;
    let truth_path: Vec<Isometry3<f64>> = recorded
        .ground_truth()
        .iter()
        .map(|(_, pose)| *pose)
        .collect();
    recording.log_trajectory("ground_truth", &truth_path, colors::TRUTH);
    let moving = log.finish(outcome, robot.now())?;
    let lines = scan_log::rewrite_with_truth(&scans_path, &moving.scans, robot.scan_truths())?;
    let meta = RunMeta {
        scenario_file: path.display().to_string(),
        seed: options.seed,
        noise: crate::run::noise_name(options.noise),
        sim_time_s: robot.now().as_secs_f64(),
    };
    report_run(
        scenario,
        spec,
        &lines,
        &world_from_map,
        &meta,
        out,
        recording,
        wall,
    )
}

/// Drives the run of `loaded`'s `[mapping]` through the real drivers (`devices`), and
/// measures it against the truth log of the `twin serve` behind them; writes the outputs
/// into `out`.
pub fn execute_hw(
    loaded: &Loaded,
    spec: &MappingSpec,
    path: &Path,
    out: &Path,
    options: &RunOptions,
    recording: &Recording,
    devices: &Path,
) -> anyhow::Result<MappingReport> {
    let wall = Instant::now();
    let scenario = &loaded.scenario;
    let truth_path = options.truth.as_deref().with_context(|| {
        format!(
            "{}: the mapping report measures trajectories and maps against the ground truth; \
             on the virtual hardware give --truth with the file of `twin serve --truth-log`",
            path.display()
        )
    })?;
    let mut robot = crate::hw_backend::StampedHardware::connect(devices)?;
    let scans_path = out.join("scans.jsonl");
    let mut log = ScanLogWriter::create(&scans_path)?;
    // The recording places the scans at the nominal start until the truth is read.
    let nominal = crate::run::analysis_nominal_start(scenario);
    let world_from_nominal = MapTruth::from_start(&nominal).world_from_map;
    let outcome = drive_logged(
        &mut robot,
        loaded,
        spec,
        recording,
        world_from_nominal,
        &mut log,
    )?;
    let moving = log.finish(outcome, robot.now())?;
    let truth = crate::run::TruthLog::read(truth_path)?;
    let lines = crate::hw_backend::lines_with_truth(&moving.scans, &robot.device_ms, Some(&truth))?;
    scan_log::write_lines(&scans_path, &lines)?;
    let world_from_map = MapTruth::from_start(&truth.start).world_from_map;
    let meta = RunMeta {
        scenario_file: path.display().to_string(),
        seed: options.seed,
        noise: "device, truth from the server",
        sim_time_s: robot.now().as_secs_f64(),
    };
    report_run(
        scenario,
        spec,
        &lines,
        &world_from_map,
        &meta,
        out,
        recording,
        wall,
    )
}

/// Drives `spec`'s moving run on `robot`, each scan logged to `log` and to `recording`
/// (placed by `world_from_map`); the run's outcome, for [`ScanLogWriter::finish`].
fn drive_logged(
    robot: &mut impl crawler_robot::devices::Robot,
    loaded: &Loaded,
    spec: &MappingSpec,
    recording: &Recording,
    world_from_map: Isometry3<f64>,
    log: &mut ScanLogWriter,
) -> anyhow::Result<Result<crawler_robot::sensing::MovingRun, crawler_robot::sensing::SensingError>>
{
    let base_from_imu = crate::run::base_from_imu(loaded)?;
    let track_separation_m = track_separation_m(loaded)?;
    let mut scan_recorder = ScanRecorder::new(recording, &loaded.scenario, world_from_map);
    Ok(run_moving(
        robot,
        &loaded.arm,
        &base_from_imu,
        track_separation_m,
        &spec.drive,
        |scan, _| {
            scan_recorder.record(scan);
            log.record(scan);
        },
    ))
}

/// Analyses a run's `lines`, writes its report into `out` and returns it.
#[allow(clippy::too_many_arguments)]
fn report_run(
    scenario: &Scenario,
    spec: &MappingSpec,
    lines: &[ScanLine],
    world_from_map: &Isometry3<f64>,
    meta: &RunMeta,
    out: &Path,
    recording: &Recording,
    wall: Instant,
) -> anyhow::Result<MappingReport> {
    let mut report = analyse(scenario, spec, lines, world_from_map, meta, out, recording)?;
    report.header.wall_time_s = wall.elapsed().as_secs_f64();
    write_report(&report, out)?;
    Ok(report)
}

/// Maps `lines` three ways and measures each; writes cloud.ply (the paper's method's map)
/// and the TUM trajectories into `out`.
pub fn analyse(
    scenario: &Scenario,
    spec: &MappingSpec,
    lines: &[ScanLine],
    world_from_map: &Isometry3<f64>,
    meta: &RunMeta,
    out: &Path,
    recording: &Recording,
) -> anyhow::Result<MappingReport> {
    let scans = lines
        .iter()
        .map(ScanLine::to_recorded)
        .collect::<anyhow::Result<Vec<_>>>()?;
    let truth = MapTruth {
        world_from_map: *world_from_map,
    };
    let map_from_world = world_from_map.inverse();
    let true_map_from_base: Vec<Isometry3<f64>> = lines
        .iter()
        .map(|line| {
            line.truth
                .map(|t| map_from_world * t.world_from_base.to_isometry())
                .with_context(|| {
                    format!(
                        "scan {} has no ground truth to evaluate against",
                        line.index
                    )
                })
        })
        .collect::<anyhow::Result<_>>()?;
    let stamps: Vec<Timestamp> = scans.iter().map(|s| s.scan.stamp).collect();
    let distance = SceneDistance::from_scene(&scenario.scene);
    let faces = spec
        .evaluation
        .obstacle_faces
        .iter()
        .map(|name| truth.face(scenario, name))
        .collect::<anyhow::Result<Vec<_>>>()?;

    write_trajectory(out, "ground_truth", &stamps, &true_map_from_base)?;
    let mut mapping = BTreeMap::new();
    let mut points = 0;
    for method in MappingMethod::ALL {
        let map: MapResult = map_scans(&scans, method, &spec.mapper);
        let poses: Vec<Isometry3<f64>> = map.scans.iter().map(|s| s.map_from_base).collect();
        write_trajectory(out, method.key(), &stamps, &poses)?;
        if method == MappingMethod::IcpInterpolated {
            let cloud_path = out.join("cloud.ply");
            let file = File::create(&cloud_path)
                .with_context(|| format!("creating {}", cloud_path.display()))?;
            write_ply(&map.cloud, BufWriter::new(file))
                .with_context(|| format!("writing {}", cloud_path.display()))?;
            points = map.cloud.len();
        }
        let measured =
            metrics::measure(&map, &true_map_from_base, world_from_map, &distance, &faces);
        recording.log_method(
            method.key(),
            &map,
            &stamps,
            world_from_map,
            &measured,
            method_colour(method),
        );
        mapping.insert(method.key(), measured);
    }
    let mut ate_order: Vec<&'static str> = mapping.keys().copied().collect();
    ate_order.sort_by(|a, b| mapping[a].ate_rms_mm.total_cmp(&mapping[b].ate_rms_mm));
    Ok(MappingReport {
        header: RunHeader::new(&scenario.name, meta, lines.len(), points),
        map_origin_in_world: StoredPose::from_isometry(world_from_map),
        mapping,
        ate_order,
    })
}

fn write_trajectory(
    out: &Path,
    name: &str,
    stamps: &[Timestamp],
    poses: &[Isometry3<f64>],
) -> anyhow::Result<()> {
    let path = out.join(format!("trajectory_{name}.tum"));
    let file = File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    let timed: Vec<(Timestamp, Isometry3<f64>)> =
        stamps.iter().copied().zip(poses.iter().copied()).collect();
    tum::write_tum(BufWriter::new(file), &timed)
        .with_context(|| format!("writing {}", path.display()))
}

/// Writes `report.json` into `out`.
pub fn write_report(report: &MappingReport, out: &Path) -> anyhow::Result<()> {
    let path = out.join("report.json");
    let file = File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    serde_json::to_writer_pretty(BufWriter::new(file), report)
        .with_context(|| format!("writing {}", path.display()))
}

/// The comparison table for the terminal.
pub fn table(report: &MappingReport) -> String {
    use std::fmt::Write;
    let mut out = format!(
        "{}: {} scans, {:.1} s simulated (seed {}, noise {})\n\
         method            ATE rms mm  final drift mm  map rms mm  map p95 mm  registered  rejected\n",
        report.header.scenario,
        report.header.scans,
        report.header.sim_time_s,
        report.header.seed,
        report.header.noise
    );
    for method in MappingMethod::ALL {
        if let Some(m) = report.mapping.get(method.key()) {
            let _ = writeln!(
                out,
                "{:<17} {:10.1}  {:14.1}  {:10.1}  {:10.1}  {:10}  {:8}",
                method.key(),
                m.ate_rms_mm,
                m.final_drift_mm,
                m.map_rms_mm,
                m.map_p95_mm,
                m.registered_scans,
                m.rejected_scans
            );
        }
    }
    if let Some(m) = report.mapping.get(MappingMethod::IcpInterpolated.key()) {
        let _ = writeln!(
            out,
            "obstacle faces (icp_interpolated): offset mm / angle deg"
        );
        for face in &m.obstacle_faces {
            match (face.offset_mm, face.angle_deg) {
                (Some(offset), None) => {
                    let _ = writeln!(
                        out,
                        "  {:<12} {:7.1} / -      ({} points, too few lines across it to orient it)",
                        face.face, offset, face.points
                    );
                }
                (Some(offset), Some(angle)) => {
                    let _ = writeln!(
                        out,
                        "  {:<12} {:7.1} / {:5.2}  ({} points)",
                        face.face, offset, angle, face.points
                    );
                }
                _ => {
                    let _ = writeln!(
                        out,
                        "  {:<12} not measured: {}",
                        face.face,
                        face.missing.as_deref().unwrap_or("?")
                    );
                }
            }
        }
    }
    let _ = writeln!(out, "by ATE, best first: {}", report.ate_order.join(", "));
    out
}

/// The colour of a method's map and trajectory in the recording.
fn method_colour(method: MappingMethod) -> rerun::datatypes::Rgba32 {
    match method {
        MappingMethod::Odometry => colors::ODOMETRY,
        MappingMethod::IcpNearest => rerun::datatypes::Rgba32::from_rgb(60, 140, 250),
        MappingMethod::IcpInterpolated => rerun::datatypes::Rgba32::from_rgb(250, 90, 200),
    }
}

/// Distance between the track centre planes, from the URDF's track mounts, m.
fn track_separation_m(loaded: &Loaded) -> anyhow::Result<f64> {
    let y = |joint: &str| {
        loaded
            .description
            .joint(joint)
            .map(|j| pose_to_isometry(&j.origin).translation.y)
            .with_context(|| format!("{}: no joint '{joint}'", loaded.description.source_name()))
    };
    Ok((y("left_track_mount")? - y("right_track_mount")?).abs())
}
