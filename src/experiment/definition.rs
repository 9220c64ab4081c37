//! An experiment: a scenario read from its file (or text), with the seed and noise it is
//! to run with and any fields changed.

use std::path::{Path, PathBuf};

use crawler_robot::kinematics::ArmCalibration;
use crawler_sim::NoiseMode;
use crawler_sim::profile::ProfileName;
use crawler_sim::scenario::Scenario;

use super::set_field;
use crate::error::{Error, Result};
use crate::session::Loaded;

/// A scenario ready to run: its robot loaded, its seed and noise chosen.
///
/// ```no_run
/// use crawler_twin::{Experiment, NoiseMode};
///
/// // Seed 3 on the exact twin, the range noise halved, and the same without noise.
/// let valley = Experiment::load("scenarios/valley.toml")?
///     .with_profile(crawler_twin::ProfileName::Ideal)?
///     .with_seed(3);
/// let quieter = valley.clone().with_field("sensors.lrf.noise_scale", 0.5)?;
/// let exact = valley.with_noise(NoiseMode::None);
/// for experiment in [quieter, exact] {
///     let outcome = experiment.run_twin()?;
///     let report = outcome.report.as_sensing().expect("a sensing run");
///     assert!(report.summary.max_error_ratio_pct.unwrap_or(0.0) < 1.0);
/// }
/// # Ok::<(), crawler_twin::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Experiment {
    loaded: Loaded,
    /// The scenario's text as a TOML table, for field changes.
    table: toml::Table,
    /// The scenario file as the user named it (the report's `scenario_file`).
    scenario_file: String,
    seed: u64,
    noise: NoiseMode,
}

impl Experiment {
    /// Reads the scenario at `path` and the robot it names; seed 0, the default noise.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|err| {
            crawler_sim::scenario::ScenarioError::Io {
                path: path.to_owned(),
                err,
            }
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parses scenario `text` as if read from `source` (its relative paths resolve against
    /// `source`'s folder).
    pub fn from_toml_str(text: &str, source: impl AsRef<Path>) -> Result<Self> {
        let source = source.as_ref();
        let scenario = Scenario::from_toml_str(text, source)?;
        // The scenario parsed, so its text is TOML.
        let table = text
            .parse::<toml::Table>()
            .map_err(|err| Error::format(source.display(), format!("not a TOML table: {err}")))?;
        Ok(Self {
            loaded: Loaded::new(scenario)?,
            table,
            scenario_file: source.display().to_string(),
            seed: 0,
            noise: NoiseMode::Default,
        })
    }

    /// The same experiment with noise streams seeded by `seed`.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The same experiment with `noise` (`NoiseMode::None` for exact readings).
    pub fn with_noise(mut self, noise: NoiseMode) -> Self {
        self.noise = noise;
        self
    }

    /// The same experiment with the error profile `profile` (`Real`: the paper's robot;
    /// `Ideal`: the exact twin); the scenario's switches of single sources stay.
    pub fn with_profile(self, profile: ProfileName) -> Result<Self> {
        self.with_field("profile.name", profile.key())
    }

    /// The same experiment with the scenario field at the dotted `path` set to `value`
    /// (`"sensors.lrf.noise_scale"`, `"sensing.sweep.0.x_m"`); the scenario is
    /// checked again as if read from its file, so a bad value is an error naming it.
    pub fn with_field(mut self, path: &str, value: impl Into<toml::Value>) -> Result<Self> {
        let value = value.into();
        set_field(&mut self.table, path, value.clone())?;
        let text = toml::to_string(&self.table)
            .map_err(|err| Error::setting(path, format!("cannot be written as TOML: {err}")))?;
        // A value the scenario refuses: the error names the setting, where the parser's
        // own (a line of the scenario as rewritten) may not.
        let scenario =
            Scenario::from_toml_str(&text, &self.loaded.scenario.source).map_err(|err| {
                if err.to_string().contains(path) {
                    Error::from(err)
                } else {
                    Error::setting(path, format!("set to {value}: {err}"))
                }
            })?;
        let calibration = self.loaded.calibration;
        self.loaded = Loaded::new(scenario)?;
        if let Some(calibration) = calibration {
            self.loaded = self.loaded.with_calibration(calibration)?;
        }
        Ok(self)
    }

    /// The same experiment with this robot's kinematic calibration (`twin calibrate`'s
    /// file) loaded: eq. (1) and the tilt estimate use it.
    pub fn with_calibration(mut self, calibration: ArmCalibration) -> Result<Self> {
        self.loaded = self.loaded.with_calibration(calibration)?;
        Ok(self)
    }

    /// The scenario, as it will run.
    pub fn scenario(&self) -> &Scenario {
        &self.loaded.scenario
    }

    /// The scenario with its robot description and arm.
    pub fn loaded(&self) -> &Loaded {
        &self.loaded
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The noise.
    pub fn noise(&self) -> NoiseMode {
        self.noise
    }

    /// The scenario file as named when loaded.
    pub fn scenario_file(&self) -> &str {
        &self.scenario_file
    }

    /// The output folder a run writes by default: `out/<scenario name>/`.
    pub fn default_out_dir(&self) -> PathBuf {
        Path::new("out").join(&self.loaded.scenario.name)
    }
}
