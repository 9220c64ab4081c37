//! The emulated sensors' models: documented configuration with defaults, one section per
//! sensor (`[sensors.lrf]`, `[sensors.accelerometer]`).

use crawler_robot::ConfigError;
use serde::Deserialize;

use super::{AccelerometerConfig, LrfConfig};

/// Models of the emulated URG-04LX and accelerometer. Every field has a default.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsConfig {
    /// The URG-04LX's noise and error model. Default: the measured repeatability, an 80 deg
    /// grazing limit, dark surfaces returning to 1 m.
    pub lrf: LrfConfig,
    /// The accelerometer's noise and bias. Default: an ADXL335-class MEMS part.
    pub accelerometer: AccelerometerConfig,
}

impl SensorsConfig {
    /// `Ok`, or the error naming the dotted field (`sensors.lrf.noise_scale`).
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        self.lrf
            .validate()
            .map_err(|err| err.in_table("sensors.lrf"))?;
        self.accelerometer
            .validate()
            .map_err(|err| err.in_table("sensors.accelerometer"))
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use crate::scenario::{Scenario, Surface};

    fn parse(extra: &str) -> Result<Scenario, String> {
        let source = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/inline.toml");
        let text = format!("name = \"s\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n{extra}");
        Scenario::from_toml_str(&text, &source).map_err(|err| err.to_string())
    }

    #[test]
    fn sensor_sections_and_dark_surfaces_are_read() {
        let scenario = parse(
            "[sensors.lrf]\ngrazing_limit_deg = 85.0\n[sensors.accelerometer]\n\
             noise_sigma_mps2 = 0.05\n[scene.ground]\nsurface = \"dark\"\n[[scene.box]]\nname = \"b\"\n\
             size_m = [1, 1, 1]\ncenter_m = [2, 0, 0.5]\nsurface = \"dark\"\n",
        )
        .expect("valid");
        assert_eq!(scenario.sensors.lrf.grazing_limit_deg, 85.0);
        assert_eq!(scenario.sensors.lrf.noise_scale, 1.0, "default kept");
        assert_eq!(scenario.sensors.accelerometer.noise_sigma_mps2, 0.05);
        assert_eq!(scenario.scene.ground.surface, Surface::Dark);
        assert_eq!(scenario.scene.boxes[0].surface, Surface::Dark);
        let plain = parse("").expect("valid");
        assert_eq!(
            plain.scene.ground.surface,
            Surface::Matte,
            "matte by default"
        );
    }

    #[test]
    fn a_bad_sensor_value_or_unknown_field_is_named() {
        let message = parse("[sensors.lrf]\ndark_max_range_m = -1.0\n").expect_err("negative");
        assert!(
            message.contains("field sensors.lrf.dark_max_range_m"),
            "{message}"
        );
        let message = parse("[sensors.accelerometer]\nnoise_sigma_mps2 = nan\n").expect_err("NaN");
        assert!(
            message.contains("field sensors.accelerometer.noise_sigma_mps2"),
            "{message}"
        );
        let message = parse("[sensors.lrf]\nsigma_mm = 3.0\n").expect_err("unknown");
        assert!(message.contains("unknown field `sigma_mm`"), "{message}");
    }
}
