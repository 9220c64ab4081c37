//! The emulated accelerometer's error model as documented scenario data
//! (`[sensors.accelerometer]`). Each default is stated on its field, with where it comes from.

use crawler_robot::ConfigError;
use serde::Deserialize;

/// The accelerometer's error model. Every field is optional.
///
/// The defaults are those of an analog MEMS accelerometer of the ADXL335 class (the kind
/// a hobby-grade body board of the paper's era carries) read through its output filter.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AccelerometerConfig {
    /// Standard deviation of the white noise on each axis of each sample, m/s^2. Default
    /// 0.026: the ADXL335's noise density of 300 ug/sqrt(Hz) over the noise bandwidth of
    /// a 50 Hz single-pole output filter (pi/2 * 50 Hz = 78.5 Hz): 300e-6 * 9.81 *
    /// sqrt(78.5) = 0.026 m/s^2, a tilt noise of 0.15 deg.
    pub noise_sigma_mps2: f64,
    /// Standard deviation of the constant bias of each axis, drawn once per seed, m/s^2.
    /// Default 0.03: what is left after the usual one-time zero-g calibration is mostly
    /// temperature drift (ADXL335: +-1 mg/degC), a few mg (3 mg = 0.03 m/s^2, a tilt error
    /// of 0.17 deg) over the temperature change of a run.
    pub bias_sigma_mps2: f64,
    /// Cutoff of the single-pole output filter the readings pass through, Hz. Default 50:
    /// the ADXL335's bandwidth with a 0.1 uF capacitor on each output (its datasheet's
    /// 1 / (2 pi 32 kOhm C)), the usual choice for tilt sensing. The twin's readings then
    /// follow the body's motion as the part does, and not the solver's step-to-step jitter.
    pub bandwidth_hz: f64,
}

impl Default for AccelerometerConfig {
    fn default() -> Self {
        Self {
            noise_sigma_mps2: 0.026,
            bias_sigma_mps2: 0.03,
            bandwidth_hz: 50.0,
        }
    }
}

impl AccelerometerConfig {
    /// `Ok`, or the error naming the field within this table (`bandwidth_hz`).
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_ranges(&[
            ("noise_sigma_mps2", self.noise_sigma_mps2, 0.0, 10.0),
            ("bias_sigma_mps2", self.bias_sigma_mps2, 0.0, 10.0),
        ])?;
        if !(self.bandwidth_hz > 0.0 && self.bandwidth_hz <= 1e4) {
            return Err(ConfigError::new(
                "bandwidth_hz",
                self.bandwidth_hz,
                "a value in the allowed range (0, 10000]",
            ));
        }
        Ok(())
    }
}
