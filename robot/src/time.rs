//! Typed time: a timestamp on the robot's clock, simulated or real.

use std::fmt;
use std::ops::{Add, Sub};
use std::time::Duration;

/// A point in time on a device clock, in nanoseconds since the clock's start.
///
/// Integer nanoseconds keep simulated time exact and runs bit-for-bit repeatable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Timestamp {
    nanos: u64,
}

impl Timestamp {
    /// The clock's start.
    pub const ZERO: Self = Self { nanos: 0 };

    /// A timestamp `nanos` nanoseconds after the clock's start.
    pub const fn from_nanos(nanos: u64) -> Self {
        Self { nanos }
    }

    /// A timestamp `span` after the clock's start.
    pub fn from_duration(span: Duration) -> Self {
        Self::from_nanos(u64::try_from(span.as_nanos()).unwrap_or(u64::MAX))
    }

    /// Nanoseconds since the clock's start.
    pub const fn as_nanos(self) -> u64 {
        self.nanos
    }

    /// Seconds since the clock's start.
    pub fn as_secs_f64(self) -> f64 {
        self.nanos as f64 * 1e-9
    }

    /// Time since the clock's start.
    pub const fn since_start(self) -> Duration {
        Duration::from_nanos(self.nanos)
    }

    /// Time from `earlier` to `self`, zero if `earlier` is later.
    pub fn saturating_since(self, earlier: Self) -> Duration {
        Duration::from_nanos(self.nanos.saturating_sub(earlier.nanos))
    }

    /// `span` before `self`, the clock's start if that is earlier.
    pub fn saturating_sub(self, span: Duration) -> Self {
        let span_nanos = u64::try_from(span.as_nanos()).unwrap_or(u64::MAX);
        Self::from_nanos(self.nanos.saturating_sub(span_nanos))
    }
}

impl Add<Duration> for Timestamp {
    type Output = Self;
    fn add(self, span: Duration) -> Self {
        let span_nanos = u64::try_from(span.as_nanos()).unwrap_or(u64::MAX);
        Self::from_nanos(self.nanos.saturating_add(span_nanos))
    }
}

impl Sub for Timestamp {
    type Output = Duration;
    /// The span from `earlier` to `self`; zero if `earlier` is later (see
    /// [`Timestamp::saturating_since`]).
    fn sub(self, earlier: Self) -> Duration {
        self.saturating_since(earlier)
    }
}

impl fmt::Display for Timestamp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.3} s", self.as_secs_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_exact_in_nanoseconds() {
        let t = Timestamp::ZERO + Duration::from_millis(2) + Duration::from_micros(3);
        assert_eq!(t.as_nanos(), 2_003_000);
        assert_eq!(t - Timestamp::from_nanos(3_000), Duration::from_millis(2));
        assert_eq!(
            Timestamp::ZERO - t,
            Duration::ZERO,
            "earlier minus later saturates"
        );
    }
}
