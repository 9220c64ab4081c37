//! A configuration value that cannot be used: the one error every validator returns, from
//! a scenario file's fields to a plane fit's settings.

use std::fmt::Display;

/// A field of a configuration with a value it cannot take, and what it must be.
///
/// The field is the dotted path as the user writes it (`profile.lrf.noise_scale`,
/// `reference[2] ('a').faces`); a validator of a nested table names the field within its
/// table and the caller puts the table in front ([`ConfigError::in_table`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct ConfigError {
    /// The dotted field path.
    pub field: String,
    /// The offending value as written or printed (`-3`, `NaN`, `'stair_9'`); empty when
    /// the problem is an entry that is missing or given twice.
    pub value: String,
    /// What the field must be (`a value in [0, 10]`, `a finite length > 0 m`).
    pub expected: String,
}

/// `field = value: expected ...`, or `field: expected ...` without a value.
impl Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.field)?;
        if !self.value.is_empty() {
            write!(f, " = {}", self.value)?;
        }
        write!(f, ": expected {}", self.expected)
    }
}

impl ConfigError {
    /// `field` has `value`, which is not `expected`.
    pub fn new(field: impl Into<String>, value: impl Display, expected: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// `field` is missing or given twice: an error without a value.
    pub fn without_value(field: impl Into<String>, expected: impl Into<String>) -> Self {
        Self::new(field, "", expected)
    }

    /// The same error with `table.` in front of its field (just `table` for an error that
    /// names no field of its own).
    pub fn in_table(self, table: &str) -> Self {
        let field = match (table.is_empty(), self.field.is_empty()) {
            (true, _) => self.field,
            (false, true) => table.to_owned(),
            (false, false) => format!("{table}.{}", self.field),
        };
        Self { field, ..self }
    }

    /// `Ok` if each `(field, value, low, high)` lies in `[low, high]` (NaN does not).
    pub fn check_ranges(ranges: &[(&str, f64, f64, f64)]) -> Result<(), Self> {
        for &(field, value, low, high) in ranges {
            if !(value >= low && value <= high) {
                return Err(Self::new(
                    field,
                    value,
                    format!("a value in the allowed range [{low}, {high}]"),
                ));
            }
        }
        Ok(())
    }

    /// `Ok` if every one of `values` is finite.
    pub fn check_finite(field: &str, values: &[f64]) -> Result<(), Self> {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(Self::new(field, format!("{values:?}"), "finite numbers"))
        }
    }

    /// `Ok` if `value` is finite and > 0.
    pub fn check_positive(field: &str, value: f64) -> Result<(), Self> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(Self::new(field, value, "a finite value > 0"))
        }
    }

    /// `Ok` if every `(field, value)` is finite and > 0; the error names the first that is
    /// not.
    pub fn check_all_positive(fields: &[(&str, f64)]) -> Result<(), Self> {
        fields
            .iter()
            .try_for_each(|&(field, value)| Self::check_positive(field, value))
    }

    /// `Ok` if `value` is finite and >= 0.
    pub fn check_non_negative(field: &str, value: f64) -> Result<(), Self> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(Self::new(field, value, "a non-negative number"))
        }
    }

    /// `Ok` if `length_m` is finite and > 0 (or >= 0 with `zero_allowed`).
    pub fn check_length(field: &str, length_m: f64, zero_allowed: bool) -> Result<(), Self> {
        let valid = length_m.is_finite() && (length_m > 0.0 || (zero_allowed && length_m == 0.0));
        if valid {
            Ok(())
        } else {
            let expected = if zero_allowed {
                "a finite length >= 0 m"
            } else {
                "a finite length > 0 m"
            };
            Err(Self::new(field, length_m, expected))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_message_names_the_field_the_value_and_what_is_expected() {
        let err = ConfigError::new(
            "profile.lrf.warmup_drift_pp_mm",
            -3.0,
            "a value in [0, 500]",
        );
        assert_eq!(
            err.to_string(),
            "profile.lrf.warmup_drift_pp_mm = -3: expected a value in [0, 500]"
        );
        let missing = ConfigError::without_value("sensing.tilt", "at least one sample");
        assert_eq!(
            missing.to_string(),
            "sensing.tilt: expected at least one sample"
        );
        let nan = ConfigError::new("x_m", f64::NAN, "a finite value");
        assert_eq!(nan.value, "NaN");
    }

    #[test]
    fn a_table_goes_in_front_of_the_field() {
        let err = ConfigError::new("noise_scale", -1.0, "a value in [0, 100]")
            .in_table("lrf")
            .in_table("sensors");
        assert_eq!(err.field, "sensors.lrf.noise_scale");
        assert_eq!(
            (err.value.as_str(), err.expected.as_str()),
            ("-1", "a value in [0, 100]")
        );
        let whole = ConfigError::without_value("", "a pile that can be generated")
            .in_table("scene.rubble[0]");
        assert_eq!(whole.field, "scene.rubble[0]");
        assert_eq!(
            ConfigError::new("a", 1, "b").in_table(""),
            ConfigError::new("a", 1, "b")
        );
    }

    #[test]
    fn the_checks_name_the_first_bad_field() {
        let ranges = [
            ("low", 0.5, 0.0, 1.0),
            ("high", 2.0, 0.0, 1.0),
            ("nan", f64::NAN, 0.0, 1.0),
        ];
        let err = ConfigError::check_ranges(&ranges).expect_err("2 > 1");
        assert_eq!((err.field.as_str(), err.value.as_str()), ("high", "2"));
        assert!(err.expected.contains("[0, 1]"), "{err}");
        assert_eq!(ConfigError::check_ranges(&ranges[..1]), Ok(()));
        let err = ConfigError::check_finite("center_m", &[0.0, f64::INFINITY]).expect_err("inf");
        assert_eq!(err.value, "[0.0, inf]");
        assert!(ConfigError::check_positive("s", 0.0).is_err());
        assert!(ConfigError::check_non_negative("f", 0.0).is_ok());
        assert!(ConfigError::check_non_negative("f", -0.1).is_err());
        assert_eq!(
            ConfigError::check_length("band_m", 0.0, false)
                .expect_err("zero")
                .expected,
            "a finite length > 0 m"
        );
        assert_eq!(
            ConfigError::check_length("edge_margin_m", 0.0, true),
            Ok(())
        );
    }
}
