//! `twin bench`: the cost of a physics step and the real-time factor, as medians.

use std::path::Path;
use std::time::{Duration, Instant};

use crawler_robot::devices::TrackSpeeds;
use crawler_sim::SimWorld;

use crate::loaded::Loaded;

/// Runs the scenario's world `runs` times for `sim_s` with the robot driving a slow arc,
/// and prints the median step cost and real-time factor.
pub fn run(path: &Path, sim_s: f64, runs: usize) -> anyhow::Result<()> {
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
    println!(
        "physics step (robot driving on '{}', {} runs of {sim_s} s): median {:.1} us \
         (min {:.1}, max {:.1}); real-time factor median {:.1}x",
        loaded.scenario.name,
        runs,
        median(&mut step_us),
        step_us.iter().copied().fold(f64::INFINITY, f64::min),
        step_us.iter().copied().fold(0.0, f64::max),
        median(&mut rtf)
    );
    Ok(())
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    if values.len().is_multiple_of(2) {
        0.5 * (values[mid - 1] + values[mid])
    } else {
        values[mid]
    }
}
