//! `twin`: the crawler digital twin's command-line program.

mod bench;
mod check;
mod loaded;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The digital twin of a tracked rescue robot with an arm-mounted Hokuyo URG-04LX.
#[derive(Debug, Parser)]
#[command(name = "twin", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Load a scenario and the robot it names, build the world, step it briefly, and print
    /// a summary (bodies, joints, masses, sensor height range) or what is wrong.
    Check {
        /// The scenario file, e.g. scenarios/flat.toml.
        scenario: PathBuf,
        /// Simulated time to step after building, s.
        #[arg(long, default_value_t = 0.5)]
        settle_s: f64,
    },
    /// Measure the physics: the cost of one step of the robot on the scenario's ground,
    /// and the real-time factor, as medians over several runs.
    Bench {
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Check { scenario, settle_s } => check::run(&scenario, settle_s),
        Command::Bench {
            scenario,
            sim_s,
            runs,
        } => bench::run(&scenario, sim_s, runs),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
