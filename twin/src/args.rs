//! The arguments several commands share, each defined once and flattened into the
//! commands that take them: the experiment (scenario, seed, noise, profile, `--set`) and
//! the recording (`--rrd`, `--spawn`).

use std::path::PathBuf;

use crawler_outputs::RecordOptions;
use crawler_twin::experiment::{Experiment, parse_setting};
use crawler_twin::{NoiseMode, ProfileName};

/// The experiment a command runs: the scenario, the robot's seed and noise, its error
/// profile and any field set on the command line.
#[derive(Debug, Clone, clap::Args)]
pub struct ExperimentArgs {
    /// The scenario file, e.g. scenarios/valley.toml.
    pub scenario: PathBuf,
    /// Seed of the robot: its sensor noise and, on the real profile, its errors (a study's
    /// first seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Sensor noise: `none` gives exact ranges (still integer mm, still error codes).
    #[arg(long, value_parser = noise_parser(), default_value_t = NoiseMode::Default)]
    pub noise: NoiseMode,
    /// Error profile: `ideal` (the exact twin) or `real` (the paper's robot: servos
    /// without feedback, calibration errors, range bias, mixed pixels, accelerometer
    /// misalignment) [default: the scenario's `[profile]`, else ideal].
    #[arg(long, value_enum)]
    pub profile: Option<Profile>,
    /// Set a scenario field first, as FIELD=VALUE (a dotted path, a TOML value):
    /// `--set profile.incidence_bias=false`. Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub settings: Vec<String>,
}

impl ExperimentArgs {
    /// The experiment these arguments name, loaded and changed as they say.
    pub fn load(&self) -> crawler_twin::Result<Experiment> {
        let mut experiment = Experiment::load(&self.scenario)?
            .with_seed(self.seed)
            .with_noise(self.noise);
        if let Some(profile) = self.profile {
            experiment = experiment.with_profile(profile.name())?;
        }
        for setting in &self.settings {
            let (field, value) = parse_setting(setting)?;
            experiment = experiment.with_field(&field, value)?;
        }
        Ok(experiment)
    }
}

/// Where a command's rerun recording goes.
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// Write a rerun recording to FILE (.rrd), as the command goes.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Start a rerun viewer (`rerun` on PATH, version 0.36.3) and stream to it.
    #[arg(long)]
    pub spawn: bool,
}

impl RecordArgs {
    /// The recording these arguments ask for.
    pub fn options(&self) -> RecordOptions {
        RecordOptions {
            rrd: self.rrd.clone(),
            spawn: self.spawn,
        }
    }
}

/// Error profile on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Profile {
    /// The exact twin.
    Ideal,
    /// The paper's robot.
    Real,
}

impl Profile {
    /// The library's name of this profile.
    pub fn name(self) -> ProfileName {
        match self {
            Self::Ideal => ProfileName::Ideal,
            Self::Real => ProfileName::Real,
        }
    }
}

/// `--noise`: the library's [`NoiseMode`], its values and what each gives listed in the
/// help.
fn noise_parser() -> impl clap::builder::TypedValueParser<Value = NoiseMode> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(
        NoiseMode::ALL.map(|mode| clap::builder::PossibleValue::new(mode.key()).help(mode.help())),
    )
    .try_map(|text| text.parse::<NoiseMode>())
}
