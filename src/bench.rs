//! `twin bench`: what the twin costs, as medians over several runs (these machines are
//! shared and noisy, so a single timing means little).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crawler_robot::devices::TrackSpeeds;
use crawler_sim::{NoiseMode, SimBackend, SimWorld};

use crate::loaded::Loaded;
use crate::run::{RunOptions, run_quiet};

/// What to measure.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum Bench {
    /// One physics step of the robot driving on the scenario's ground, and the real-time
    /// factor of stepping alone.
    Physics {
        /// The scenario file.
        #[arg(default_value = "scenarios/flat.toml")]
        scenario: PathBuf,
        /// Simulated seconds per run.
        #[arg(long, default_value_t = 5.0)]
        sim_s: f64,
        /// Number of runs.
        #[arg(long, default_value_t = 7)]
        runs: usize,
    },
    /// One emulated URG-04LX scan (682 beams of ray casting and the reading model) in the
    /// scenario's scene, from the middle target of its last sweep.
    Scan {
        /// The scenario file.
        #[arg(default_value = "scenarios/stairs.toml")]
        scenario: PathBuf,
        /// Number of timed batches.
        #[arg(long, default_value_t = 200)]
        runs: usize,
        /// Scans per batch.
        #[arg(long, default_value_t = 20)]
        batch: u32,
    },
    /// One ICP registration of a 683-point level scan pair: two scans of the corridor
    /// scenario taken 0.4 m apart at the same height, registered from an odometry-like
    /// guess with the mapper's default ICP settings (or with point-to-point).
    Icp {
        /// Register point-to-point (closed-form steps) instead of the default
        /// point-to-plane.
        #[arg(long)]
        point_to_point: bool,
        /// Number of timed batches.
        #[arg(long, default_value_t = 50)]
        runs: usize,
        /// Registrations per batch.
        #[arg(long, default_value_t = 10)]
        batch: u32,
    },
    /// Whole experiments (`twin run`, outputs written under out/bench/): wall time and
    /// real-time factor.
    Run {
        /// The scenario files.
        #[arg(default_values = ["scenarios/stairs.toml", "scenarios/valley.toml", "scenarios/cave.toml"])]
        scenarios: Vec<PathBuf>,
        /// Number of runs of each.
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Also write each run's rerun recording (out/bench/<name>/run.rrd), to measure
        /// what recording costs.
        #[arg(long)]
        record: bool,
    },
}

/// Runs the benchmark and prints its medians.
pub fn run(bench: &Bench) -> anyhow::Result<()> {
    match bench {
        Bench::Physics {
            scenario,
            sim_s,
            runs,
        } => physics(scenario, *sim_s, *runs),
        Bench::Scan {
            scenario,
            runs,
            batch,
        } => scan(scenario, *runs, *batch),
        Bench::Icp {
            point_to_point,
            runs,
            batch,
        } => icp(*point_to_point, *runs, *batch),
        Bench::Run {
            scenarios,
            runs,
            record,
        } => experiments(scenarios, *runs, *record),
    }
}

fn physics(path: &Path, sim_s: f64, runs: usize) -> anyhow::Result<()> {
    anyhow::ensure!(runs > 0, "--runs must be at least 1");
    anyhow::ensure!(
        sim_s.is_finite() && sim_s > 0.0 && sim_s <= 3600.0,
        "--sim-s {sim_s} must be in (0, 3600] s"
    );
    let loaded = Loaded::read(path)?;
    let mut step_us = Vec::with_capacity(runs);
    let mut rtf = Vec::with_capacity(runs);
    for _ in 0..runs {
        let mut world = SimWorld::new(&loaded.scenario, &loaded.description)?;
        world.set_track_speeds(TrackSpeeds {
            left_mps: 0.15,
            right_mps: 0.2,
        });
        let steps =
            (Duration::from_secs_f64(sim_s).as_nanos() / world.time_step().as_nanos()).max(1);
        let start = Instant::now();
        for _ in 0..steps {
            world.step()?;
        }
        let wall = start.elapsed();
        step_us.push(wall.as_secs_f64() * 1e6 / steps as f64);
        rtf.push(world.time().as_secs_f64() / wall.as_secs_f64());
    }
    let step = Stats::of(&mut step_us);
    outln!(
        "physics step (robot driving on '{}', {runs} runs of {sim_s} s): median {:.1} us (min {:.1}, \
         max {:.1}); real-time factor median {:.1}x",
        loaded.scenario.name,
        step.median,
        step.min,
        step.max,
        Stats::of(&mut rtf).median
    );
    Ok(())
}

fn scan(path: &Path, runs: usize, batch: u32) -> anyhow::Result<()> {
    anyhow::ensure!(
        runs > 0 && batch > 0,
        "--runs and --batch must be at least 1"
    );
    let loaded = Loaded::read(path)?;
    let world = SimWorld::new(&loaded.scenario, &loaded.description)?;
    let robot = SimBackend::new(world, &loaded.scenario, 0, NoiseMode::Default)?;
    let pose = bench_laser_pose(&loaded, robot.world())?;
    let readings = robot.lrf().cast_scan_at(&pose);
    let hits = readings.iter().filter(|&&r| r >= 20).count();
    let mut per_scan_us: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                std::hint::black_box(robot.lrf().cast_scan_at(std::hint::black_box(&pose)));
            }
            start.elapsed().as_secs_f64() * 1e6 / f64::from(batch)
        })
        .collect();
    let stats = Stats::of(&mut per_scan_us);
    outln!(
        "one {}-beam scan ({hits} hits) in '{}' ({} boxes): median {:.1} us ({:.0} ns a beam), \
         min {:.1}, max {:.1} over {runs} x {batch} scans",
        readings.len(),
        loaded.scenario.name,
        loaded.scenario.scene.boxes.len(),
        stats.median,
        stats.median * 1e3 / readings.len().max(1) as f64,
        stats.min,
        stats.max
    );
    Ok(())
}

/// The laser pose at the middle target of the plan's last sweep (for the stairs: looking
/// down over the steps), with the robot at its start pose; the start pose itself if the
/// scenario has no plan.
fn bench_laser_pose(loaded: &Loaded, world: &SimWorld) -> anyhow::Result<nalgebra::Isometry3<f64>> {
    let world_from_base = world.world_from_base();
    let Some((index, sweep)) = loaded
        .scenario
        .sensing
        .sweeps
        .iter()
        .enumerate()
        .next_back()
    else {
        return world
            .world_from_link("laser")
            .ok_or_else(|| anyhow::anyhow!("the robot has no laser link"));
    };
    let (roll_rad, pitch_rad, _) = world_from_base.rotation.euler_angles();
    let tilt = crawler_robot::sensing::TiltEstimate {
        roll_rad,
        pitch_rad,
    };
    let controller = crawler_robot::sensing::SensingController::new(
        &loaded.arm,
        nalgebra::UnitQuaternion::identity(),
    );
    let targets = controller.sweep_targets(index, sweep, &tilt)?;
    let (_, joints) = targets[targets.len() / 2];
    Ok(world_from_base * loaded.arm.base_from_laser(joints))
}

fn icp(point_to_point: bool, runs: usize, batch: u32) -> anyhow::Result<()> {
    use crawler_robot::mapping::register_icp;
    anyhow::ensure!(
        runs > 0 && batch > 0,
        "--runs and --batch must be at least 1"
    );
    let loaded = Loaded::read(Path::new("scenarios/corridor.toml"))?;
    let world = SimWorld::new(&loaded.scenario, &loaded.description)?;
    let robot = SimBackend::new(world, &loaded.scenario, 0, NoiseMode::Default)?;
    let world_from_laser = robot
        .world()
        .world_from_link("laser")
        .ok_or_else(|| anyhow::anyhow!("the robot has no laser link"))?;
    let moved = nalgebra::Isometry3::translation(0.4, 0.0, 0.0) * world_from_laser;
    let points = |pose: &nalgebra::Isometry3<f64>| -> Vec<nalgebra::Point3<f64>> {
        let geometry = crawler_robot::devices::ScanGeometry::URG_04LX;
        robot
            .lrf()
            .cast_scan_at(pose)
            .iter()
            .zip(geometry.first_step..)
            .filter(|(r, _)| **r >= geometry.min_range_mm)
            .map(|(r, step)| {
                let angle = geometry.angle_rad(step);
                let range_m = f64::from(*r) / 1000.0;
                pose * nalgebra::Point3::new(range_m * angle.cos(), range_m * angle.sin(), 0.0)
            })
            .collect()
    };
    let target = points(&world_from_laser);
    let source = points(&moved);
    // The odometry guess: 20 mm and 0.5 deg off.
    let guess = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(0.02, -0.01, 0.0),
        nalgebra::Vector3::z() * 0.5f64.to_radians(),
    );
    let mut config = crawler_robot::mapper::MapperConfig::default().icp;
    if point_to_point {
        config.metric = crawler_robot::mapping::Metric::PointToPoint;
    }
    let result = register_icp(&source, &target, &guess, &config)?;
    let mut per_registration_us: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                let _ = std::hint::black_box(register_icp(&source, &target, &guess, &config));
            }
            start.elapsed().as_secs_f64() * 1e6 / f64::from(batch)
        })
        .collect();
    let stats = Stats::of(&mut per_registration_us);
    outln!(
        "one {} ICP registration ({} source, {} target points, {} iterations, converged {}, \
         RMS {:.1} mm): median {:.0} us (min {:.0}, max {:.0}) over {runs} x {batch}",
        if point_to_point {
            "point-to-point"
        } else {
            "point-to-plane"
        },
        source.len(),
        target.len(),
        result.iterations,
        result.converged,
        result.rms_m * 1e3,
        stats.median,
        stats.min,
        stats.max
    );
    Ok(())
}

fn experiments(paths: &[PathBuf], runs: usize, record: bool) -> anyhow::Result<()> {
    anyhow::ensure!(runs > 0, "--runs must be at least 1");
    for path in paths {
        let loaded = Loaded::read(path)?;
        let out = Path::new("out").join("bench").join(&loaded.scenario.name);
        let options = RunOptions {
            record: crate::recording::RecordOptions {
                rrd: record.then(|| out.join("run.rrd")),
                spawn: false,
            },
            out: Some(out),
            seed: 0,
            noise: NoiseMode::Default,
            hardware: None,
            truth: None,
        };
        let mut wall_s = Vec::with_capacity(runs);
        let mut rtf = Vec::with_capacity(runs);
        for _ in 0..runs {
            let start = Instant::now();
            let sim_s = run_quiet(path, &options)?;
            let elapsed = start.elapsed().as_secs_f64();
            wall_s.push(elapsed);
            rtf.push(sim_s / elapsed);
        }
        let wall = Stats::of(&mut wall_s);
        outln!(
            "twin run {}: median wall time {:.3} s (min {:.3}, max {:.3}), real-time factor median \
             {:.1}x, over {runs} runs",
            path.display(),
            wall.median,
            wall.min,
            wall.max,
            Stats::of(&mut rtf).median
        );
    }
    Ok(())
}

/// Median, min and max of a sample.
struct Stats {
    median: f64,
    min: f64,
    max: f64,
}

impl Stats {
    fn of(values: &mut [f64]) -> Self {
        values.sort_by(f64::total_cmp);
        let mid = values.len() / 2;
        let median = if values.len().is_multiple_of(2) {
            0.5 * (values[mid.saturating_sub(1)] + values[mid])
        } else {
            values[mid]
        };
        Self {
            median,
            min: values.first().copied().unwrap_or(f64::NAN),
            max: values.last().copied().unwrap_or(f64::NAN),
        }
    }
}
