//! Whether the emulated sensors add their noise. Geometry tests want exact readings; runs
//! that stand in for the real robot want the configured noise models.

use serde::{Deserialize, Serialize};

/// Which readings the emulated sensors give: one type for the library, the command line
/// (`--noise none|default`), campaigns (`noise = ["none"]`) and the manifests, written as
/// `none` and `default`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseMode {
    /// Exact readings. The URG-04LX still reports integer millimetres and still reports
    /// its error codes (quantisation and the error model are the device's behaviour, not
    /// noise); the accelerometer has neither noise nor bias.
    None,
    /// The scenario's models: `[sensors.lrf]` range noise and `[sensors.accelerometer]`
    /// noise and bias, drawn from a stream seeded by the backend's seed.
    #[default]
    Default,
}

impl NoiseMode {
    /// Both modes, in the order the command line lists them.
    pub const ALL: [Self; 2] = [Self::None, Self::Default];

    /// `none` or `default`.
    pub fn key(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Default => "default",
        }
    }

    /// What the mode gives, in a line (the command line's help).
    pub fn help(self) -> &'static str {
        match self {
            Self::None => "Exact ranges and accelerometer",
            Self::Default => "The scenario's (or the default) noise models",
        }
    }
}

impl std::fmt::Display for NoiseMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl std::str::FromStr for NoiseMode {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|mode| mode.key() == text)
            .ok_or_else(|| format!("noise '{text}' must be 'none' or 'default'"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_mode_reads_back_from_its_key_and_its_serde_form() {
        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct Cell {
            noise: NoiseMode,
        }
        for mode in NoiseMode::ALL {
            assert_eq!(mode.key().parse::<NoiseMode>(), Ok(mode));
            let text = toml::to_string(&Cell { noise: mode }).expect("toml");
            assert_eq!(text.trim(), format!("noise = \"{}\"", mode.key()));
            assert_eq!(
                toml::from_str::<Cell>(&text).expect("reads back").noise,
                mode
            );
        }
        assert!("loud".parse::<NoiseMode>().is_err());
    }
}
