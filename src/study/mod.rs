//! Seed studies: one experiment run over many seeds (each seed a different robot of its
//! profile and different noise), summarised: a sensing experiment by its reference points'
//! error ratios beside the paper's, a mapping run by each method's trajectory and map
//! errors. What the twin predicts of the real robot, as a distribution rather than one
//! draw.

mod calibrated;
mod mapping;
mod sensing;

pub use mapping::{MappingStudy, MethodStudy, mapping_study};
pub use sensing::{PointStudy, ReadingStudy, SeedStudy, seed_study};

use crate::error::{Error, Result};
use crate::evaluation::percentile;
use crate::experiment::Experiment;
use crate::progress::{Progress, Task};

/// Mean and 5th..95th percentile of a quantity over the seeds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl Spread {
    /// The spread of `values`; `None` for none.
    pub fn of(values: &[f64]) -> Option<Self> {
        (!values.is_empty()).then(|| Self {
            mean: values.iter().sum::<f64>() / values.len() as f64,
            p5: percentile(values, 0.05),
            p95: percentile(values, 0.95),
        })
    }

    /// `mean (p5..p95)` with `decimals` decimals.
    pub fn cell(&self, decimals: usize) -> String {
        format!(
            "{:5.d$} ({:4.d$}..{:4.d$})",
            self.mean,
            self.p5,
            self.p95,
            d = decimals
        )
    }
}

/// The study of a sensing or a mapping experiment.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Study {
    /// A sensing experiment's.
    Sensing(Box<SeedStudy>),
    /// A mapping run's.
    Mapping(MappingStudy),
}

impl Study {
    /// The study as a printed table.
    pub fn table(&self) -> String {
        match self {
            Self::Sensing(study) => study.table(),
            Self::Mapping(study) => study.table(),
        }
    }
}

/// The seeds `first..first + count`; an error if they run past the last seed.
fn seed_range(first: u64, count: u64) -> Result<std::ops::Range<u64>> {
    let end = first.checked_add(count).ok_or_else(|| {
        Error::setting(
            "--seed",
            format!(
                "{first} + {count} seeds runs past the last seed {}",
                u64::MAX
            ),
        )
    })?;
    Ok(first..end)
}

/// The progress of a study of `experiment` over `seeds` seeds, a unit a seed.
fn seeds_task<'a>(progress: &'a dyn Progress, experiment: &Experiment, seeds: u64) -> Task<'a> {
    let what = format!("study {}", experiment.scenario().name);
    Task::start(progress, &what, Some(seeds), "seeds")
}

/// ", each robot calibrated on FILE first" for a calibrated study's title.
fn calibrated_title(calibrated_on: Option<&str>) -> String {
    calibrated_on.map_or_else(String::new, |file| {
        format!(", each robot calibrated on {file} first")
    })
}

/// " from seed N" for a study that does not start at seed 0, for its table's title.
fn seeds_from(first: u64) -> String {
    if first == 0 {
        String::new()
    } else {
        format!(" from seed {first}")
    }
}

/// Runs `experiment` on the twin with `seeds` seeds from its own (`0..seeds` for seed 0)
/// and summarises it, as its scenario is a sensing or a mapping experiment. With
/// `calibrate_on` (a sensing experiment of a known scene), each seed's robot is calibrated
/// on it first. `progress` is told of each seed as it is done.
pub fn study(
    experiment: &Experiment,
    seeds: u64,
    calibrate_on: Option<&Experiment>,
    progress: &dyn Progress,
) -> Result<Study> {
    if seeds == 0 {
        return Err(Error::setting("--seeds", "at least one seed"));
    }
    if let Some(sensing) = calibrate_on
        && sensing.scenario().mapping.is_some()
    {
        return Err(Error::setting(
            "--calibrate-on",
            format!(
                "{} is a mapping run; a calibration needs a sensing run of a known scene",
                sensing.scenario_file()
            ),
        ));
    }
    if experiment.scenario().mapping.is_some() {
        mapping_study(experiment, seeds, calibrate_on, progress).map(Study::Mapping)
    } else {
        seed_study(experiment, seeds, calibrate_on, progress).map(|s| Study::Sensing(Box::new(s)))
    }
}
