//! A campaign file (`CAMPAIGN.toml`): which scenarios, which settings (a grid of every
//! combination, or a seeded random sample), how many replicates of each, and the campaign's
//! seed. Expanded into its runs ([`Manifest`]) the same way on every machine.
//!
//! ```toml
//! name = "speed-and-slip"
//! seed = 7
//! replicates = 4                       # runs per cell, each its own seed
//! scenarios = ["../scenarios/corridor.toml"]   # relative to this file
//! noise = ["default"]                  # optional: "default", "none"
//! [grid]                               # every combination of these
//! "mapping.drive.speed_mps" = [0.2, 0.5]
//! "profile.name" = ["ideal", "real"]
//! # or, instead of [grid]:
//! [sample]                             # `count` cells per scenario, drawn from `seed`
//! count = 20
//! ranges = { "mapping.drive.speed_mps" = [0.1, 0.8] }
//! choices = { "profile.name" = ["ideal", "real"] }
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crawler_twin::{ConfigError, NoiseMode};

use super::manifest::{Manifest, RunEntry, Setting};
use super::seeds::{fnv1a, mix, unit};
use crawler_twin::{Error, Result};

/// Most runs a campaign may expand to.
const MAX_RUNS: usize = 1_000_000;

/// A campaign file, as read.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// The campaign's name.
    pub name: String,
    /// The seed every run's seed is derived from (with the run's id).
    #[serde(default)]
    pub seed: u64,
    /// Runs per cell. Default 1.
    #[serde(default = "one")]
    pub replicates: u32,
    /// The scenario files, relative to the campaign file.
    pub scenarios: Vec<PathBuf>,
    /// The sensor noise of each cell: `default` or `none`. Default `["default"]`.
    #[serde(default = "default_noise")]
    pub noise: Vec<NoiseMode>,
    /// Every combination of these field values (dotted scenario paths).
    #[serde(default)]
    pub grid: BTreeMap<String, Vec<toml::Value>>,
    /// Or a seeded random sample of cells.
    #[serde(default)]
    pub sample: Option<SampleSpec>,
}

/// `[sample]`: `count` cells per scenario, each field drawn from its range or choices.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleSpec {
    /// Cells per scenario.
    pub count: u32,
    /// A number drawn uniformly in `[low, high]` per field.
    #[serde(default)]
    pub ranges: BTreeMap<String, [f64; 2]>,
    /// One of the values, each as likely, per field.
    #[serde(default)]
    pub choices: BTreeMap<String, Vec<toml::Value>>,
}

fn one() -> u32 {
    1
}

fn default_noise() -> Vec<NoiseMode> {
    vec![NoiseMode::Default]
}

impl CampaignSpec {
    /// Reads the campaign file at `path`; an error names the file and what is wrong.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(Error::io("reading", path))?;
        let spec: Self = toml::from_str(&text).map_err(|err| Error::format(path.display(), err))?;
        spec.validate()
            .map_err(|err| Error::format(path.display(), err))?;
        Ok(spec)
    }

    /// `Ok`, or the error naming the field as the campaign file writes it
    /// (`grid."profile.name"`).
    fn validate(&self) -> std::result::Result<(), ConfigError> {
        if self.name.trim().is_empty() {
            return Err(ConfigError::new(
                "name",
                format!("'{}'", self.name),
                "a name that is not empty",
            ));
        }
        if self.scenarios.is_empty() {
            return Err(ConfigError::new(
                "scenarios",
                "[]",
                "at least one scenario file",
            ));
        }
        if self.replicates == 0 {
            return Err(ConfigError::new("replicates", 0, "at least 1"));
        }
        if self.noise.is_empty() {
            return Err(ConfigError::new(
                "noise",
                "[]",
                "at least one of \"default\", \"none\"",
            ));
        }
        if let Some((field, _)) = self.grid.iter().find(|(_, values)| values.is_empty()) {
            return Err(ConfigError::new(
                format!("grid.\"{field}\""),
                "[]",
                "at least one value",
            ));
        }
        if let Some(sample) = &self.sample {
            if !self.grid.is_empty() {
                return Err(ConfigError::without_value(
                    "sample",
                    "no [sample] beside a [grid]: a campaign has a [grid] or a [sample], not both",
                ));
            }
            if sample.count == 0 {
                return Err(ConfigError::new("sample.count", 0, "at least 1"));
            }
            for (field, [low, high]) in &sample.ranges {
                if !(low.is_finite() && high.is_finite() && low <= high) {
                    return Err(ConfigError::new(
                        format!("sample.ranges.\"{field}\""),
                        format!("[{low}, {high}]"),
                        "a finite range, low <= high",
                    ));
                }
            }
            if let Some((field, _)) = sample.choices.iter().find(|(_, values)| values.is_empty()) {
                return Err(ConfigError::new(
                    format!("sample.choices.\"{field}\""),
                    "[]",
                    "at least one value",
                ));
            }
        }
        Ok(())
    }

    /// The campaign's runs, in a fixed order: scenarios as listed, their cells (the grid in
    /// the order of its fields' names and values, or the sample in draw order), noise, then
    /// replicates. Scenario paths are resolved against `campaign_dir`.
    pub fn expand(&self, campaign_dir: &Path) -> Result<Manifest> {
        let mut runs = Vec::new();
        for scenario in &self.scenarios {
            let scenario_path = campaign_dir.join(scenario);
            let label = scenario.display().to_string();
            for settings in self.cells(&label) {
                for noise in &self.noise {
                    let cell = cell_key(&label, &settings, *noise);
                    for replicate in 0..self.replicates {
                        let id = format!("{:012x}-r{replicate}", fnv1a(cell.as_bytes()) >> 16);
                        runs.push(RunEntry {
                            seed: mix(self.seed ^ fnv1a(id.as_bytes())),
                            id,
                            cell: cell.clone(),
                            scenario: scenario_path.clone(),
                            settings: settings.clone(),
                            noise: *noise,
                            replicate,
                        });
                        if runs.len() > MAX_RUNS {
                            return Err(Error::setting(
                                &self.name,
                                format!("more than {MAX_RUNS} runs"),
                            ));
                        }
                    }
                }
            }
        }
        let mut ids: Vec<&str> = runs.iter().map(|r| r.id.as_str()).collect();
        ids.sort_unstable();
        if let Some(pair) = ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(Error::setting(
                &self.name,
                format!("two runs share the id {} (the same cell twice)", pair[0]),
            ));
        }
        Ok(Manifest {
            campaign: self.name.clone(),
            seed: self.seed,
            runs,
        })
    }

    /// The settings of each cell of `scenario`.
    fn cells(&self, scenario: &str) -> Vec<Vec<Setting>> {
        if let Some(sample) = &self.sample {
            return (0..sample.count)
                .map(|cell| {
                    let key = |field: &str| {
                        mix(self.seed ^ fnv1a(format!("{scenario}|{cell}|{field}").as_bytes()))
                    };
                    let mut settings: Vec<Setting> = sample
                        .ranges
                        .iter()
                        .map(|(field, [low, high])| Setting {
                            field: field.clone(),
                            value: toml::Value::Float(low + (high - low) * unit(key(field))),
                        })
                        .collect();
                    settings.extend(sample.choices.iter().map(|(field, values)| {
                        let i = (unit(key(field)) * values.len() as f64) as usize;
                        Setting {
                            field: field.clone(),
                            value: values[i.min(values.len() - 1)].clone(),
                        }
                    }));
                    settings.sort_by(|a, b| a.field.cmp(&b.field));
                    settings
                })
                .collect();
        }
        let mut cells: Vec<Vec<Setting>> = vec![Vec::new()];
        for (field, values) in &self.grid {
            cells = cells
                .into_iter()
                .flat_map(|cell| {
                    values.iter().map(move |value| {
                        let mut cell = cell.clone();
                        cell.push(Setting {
                            field: field.clone(),
                            value: value.clone(),
                        });
                        cell
                    })
                })
                .collect();
        }
        cells
    }
}

/// A cell's canonical name: the scenario, each setting in field order, and the noise.
fn cell_key(scenario: &str, settings: &[Setting], noise: NoiseMode) -> String {
    let mut key = format!("scenario={scenario}");
    for setting in settings {
        key.push_str(&format!(";{}={}", setting.field, setting.value));
    }
    key.push_str(&format!(";noise={noise}"));
    key
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> CampaignSpec {
        let spec: CampaignSpec = toml::from_str(text).expect("a campaign");
        spec.validate().expect("valid");
        spec
    }

    #[test]
    fn a_grid_expands_to_every_combination_with_ids_that_stay_when_runs_are_added() {
        let text = "name = \"g\"\nseed = 3\nreplicates = 2\nscenarios = [\"a.toml\"]\n\
                    [grid]\n\"x\" = [1, 2]\n\"y\" = [\"p\", \"q\", \"r\"]\n";
        let manifest = spec(text).expand(Path::new("/c")).expect("runs");
        assert_eq!(manifest.runs.len(), 2 * 3 * 2);
        assert_eq!(
            manifest.runs[0].cell,
            "scenario=a.toml;x=1;y=\"p\";noise=default"
        );
        assert_eq!(manifest.runs[0].scenario, Path::new("/c/a.toml"));
        // Another scenario and another value: the runs that were there keep id and seed.
        let more = spec(
            &text
                .replace("[\"a.toml\"]", "[\"b.toml\", \"a.toml\"]")
                .replace("[1, 2]", "[1, 2, 3]"),
        )
        .expand(Path::new("/c"))
        .expect("runs");
        for run in &manifest.runs {
            let same = more
                .runs
                .iter()
                .find(|r| r.id == run.id)
                .expect("still there");
            assert_eq!((same.seed, &same.cell), (run.seed, &run.cell));
        }
        // Another campaign seed: other run seeds, the same ids.
        let reseeded = spec(&text.replace("seed = 3", "seed = 4"))
            .expand(Path::new("/c"))
            .expect("runs");
        assert_eq!(reseeded.runs[0].id, manifest.runs[0].id);
        assert_ne!(reseeded.runs[0].seed, manifest.runs[0].seed);
    }

    #[test]
    fn a_sample_is_drawn_from_the_campaigns_seed_within_its_ranges() {
        let text = "name = \"s\"\nseed = 9\nscenarios = [\"a.toml\"]\n[sample]\ncount = 50\n\
                    ranges = { \"mapping.drive.speed_mps\" = [0.1, 0.8] }\n\
                    choices = { \"profile.name\" = [\"ideal\", \"real\"] }\n";
        let one = spec(text).expand(Path::new(".")).expect("runs");
        let again = spec(text).expand(Path::new(".")).expect("runs");
        assert_eq!(one, again, "the same draws every time");
        assert_eq!(one.runs.len(), 50);
        let speeds: Vec<f64> = one
            .runs
            .iter()
            .map(|r| r.settings[0].value.as_float().expect("a speed"))
            .collect();
        assert!(speeds.iter().all(|v| (0.1..=0.8).contains(v)), "{speeds:?}");
        let real = one
            .runs
            .iter()
            .filter(|r| r.settings[1].value.as_str() == Some("real"))
            .count();
        assert!((15..=35).contains(&real), "{real} of 50 real");
    }

    #[test]
    fn a_noise_that_is_neither_says_which_are() {
        let err = toml::from_str::<CampaignSpec>(
            "name = \"x\"\nscenarios = [\"a\"]\nnoise = [\"loud\"]\n",
        )
        .expect_err("loud");
        let message = err.to_string();
        assert!(
            message.contains("loud") && message.contains("none") && message.contains("default"),
            "{message}"
        );
    }

    #[test]
    fn a_bad_range_is_a_config_error_with_its_field_value_and_what_it_must_be() {
        let text = "name = \"x\"\nscenarios = [\"a\"]\n[sample]\ncount = 2\n\
                    ranges = { \"mapping.drive.speed_mps\" = [0.8, 0.1] }\n";
        let spec: CampaignSpec = toml::from_str(text).expect("parses");
        let err = spec.validate().expect_err("low above high");
        assert_eq!(err.field, "sample.ranges.\"mapping.drive.speed_mps\"");
        assert_eq!(err.value, "[0.8, 0.1]");
        assert_eq!(err.expected, "a finite range, low <= high");
    }

    #[test]
    fn a_bad_campaign_says_which_field() {
        for (text, field) in [
            ("name = \"x\"\nscenarios = []\n", "scenarios"),
            (
                "name = \"x\"\nscenarios = [\"a\"]\nreplicates = 0\n",
                "replicates",
            ),
            (
                "name = \"x\"\nscenarios = [\"a\"]\n[grid]\n\"y\" = []\n",
                "grid.\"y\"",
            ),
            (
                "name = \"x\"\nscenarios = [\"a\"]\n[grid]\n\"y\" = [1]\n[sample]\ncount = 1\n",
                "sample",
            ),
        ] {
            let spec: CampaignSpec = toml::from_str(text).expect("parses");
            let err = spec.validate().expect_err(field);
            assert_eq!(err.field, field, "{err}");
        }
    }
}
