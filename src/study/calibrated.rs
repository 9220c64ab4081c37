//! A study's robots calibrated first, as a user calibrates a robot before it maps: each
//! seed's robot runs the sensing experiment of a known scene, its kinematic calibration is
//! fitted from that run (as `twin calibrate` fits it), and the study's experiment runs with
//! it.

use crate::error::{Error, Result};
use crate::experiment::{Experiment, fit_run_calibration};

/// `experiment` for `seed`: with `calibrate_on`, calibrated on that sensing experiment run
/// by the same robot (the experiment's error profile and noise, the same seed).
pub(super) fn seeded(
    experiment: &Experiment,
    seed: u64,
    calibrate_on: Option<&Experiment>,
) -> Result<Experiment> {
    let seeded = experiment.clone().with_seed(seed);
    let Some(sensing) = calibrate_on else {
        return Ok(seeded);
    };
    let profile = toml::Value::try_from(&experiment.scenario().profile).map_err(|err| {
        Error::setting(
            "--calibrate-on",
            format!("the error profile cannot be carried over: {err}"),
        )
    })?;
    let sensing = sensing
        .clone()
        .with_field("profile", profile)?
        .with_seed(seed)
        .with_noise(experiment.noise());
    let run = sensing.run_twin()?;
    let fit = fit_run_calibration(
        sensing.scenario(),
        &sensing.loaded().description,
        &run.lines,
    )?;
    seeded.with_calibration(fit.calibration)
}
