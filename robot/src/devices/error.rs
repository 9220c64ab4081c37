//! Device failures, as the host code sees them.

use std::time::Duration;

/// A device did not do what was asked.
#[derive(Debug, thiserror::Error)]
pub enum DeviceError {
    /// No (valid) answer within the allowed time.
    #[error("{device}: no answer within {} ms", after.as_millis())]
    Timeout {
        /// Which device.
        device: &'static str,
        /// How long the host waited.
        after: Duration,
    },
    /// The command is outside what the device accepts (a value out of range).
    #[error("{device}: command rejected: {detail}")]
    Rejected {
        /// Which device.
        device: &'static str,
        /// What was wrong with it.
        detail: String,
    },
    /// The backend behind the device failed: a broken link, or the simulated robot
    /// tipping over or becoming unstable. The source says which.
    #[error("{device} failed")]
    Backend {
        /// Which device.
        device: &'static str,
        /// The backend's own, typed error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}
