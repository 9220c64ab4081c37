//! The emulated sensors' models: documented configuration with defaults.

use serde::Deserialize;

/// Models of the emulated URG-04LX and accelerometer. Every field has a default.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsConfig {}

impl SensorsConfig {
    pub(super) fn validate(&self) -> Result<(), (String, String)> {
        Ok(())
    }
}
