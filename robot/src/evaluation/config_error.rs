//! A measurement setting out of its range.

/// A field of a measurement configuration with a value it cannot take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("configuration field {field} = {value} is invalid: expected {expected}")]
pub struct ConfigError {
    /// The field, as named in the config struct.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

/// `Ok` if `value` is finite and > 0 (or >= 0 with `zero_allowed`), else the error for
/// `field`.
pub(super) fn check_length(
    field: &'static str,
    value: f64,
    zero_allowed: bool,
) -> Result<(), ConfigError> {
    let valid = value.is_finite() && (value > 0.0 || (zero_allowed && value == 0.0));
    if valid {
        Ok(())
    } else {
        Err(ConfigError {
            field,
            value,
            expected: if zero_allowed {
                "a finite length >= 0 m"
            } else {
                "a finite length > 0 m"
            },
        })
    }
}
