//! The URG-04LX's own clock: a 24-bit millisecond counter that starts at power-up (or at
//! `RS`), runs at its crystal's rate, and wraps every 2^24 ms (4 h 40 min). Its readings
//! stamp every scan and answer `TM1` and `II`.

use crawler_robot::time::Timestamp;

pub use crate::scenario::COUNTER_WRAP_MS;

/// The device's counter against robot time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeviceClock {
    /// Robot time at which the counter read `reading_at_zero_ms`.
    zero: Timestamp,
    /// The counter's reading at `zero`, ms (0 after a reset).
    reading_at_zero_ms: f64,
    /// How fast the counter runs against robot time, parts per million (positive: fast).
    drift_ppm: f64,
}

impl DeviceClock {
    /// A counter reading `offset_ms` at robot time zero, running `drift_ppm` fast.
    pub fn new(offset_ms: f64, drift_ppm: f64) -> Self {
        Self {
            zero: Timestamp::ZERO,
            reading_at_zero_ms: offset_ms,
            drift_ppm,
        }
    }

    /// How fast the counter runs against robot time, parts per million.
    pub fn drift_ppm(&self) -> f64 {
        self.drift_ppm
    }

    /// The counter at robot time `t`: whole milliseconds (it counts, it does not round),
    /// modulo 2^24.
    pub fn reading_ms(&self, t: Timestamp) -> u32 {
        let since_ms = t.saturating_since(self.zero).as_secs_f64() * 1e3;
        let elapsed_ms = self.reading_at_zero_ms + since_ms * (1.0 + self.drift_ppm * 1e-6);
        (elapsed_ms.floor().max(0.0) as u64 % COUNTER_WRAP_MS) as u32
    }

    /// Restarts the counter from 0 at robot time `t` (`RS`).
    pub fn reset(&mut self, t: Timestamp) {
        self.zero = t;
        self.reading_at_zero_ms = 0.0;
    }
}

impl Default for DeviceClock {
    fn default() -> Self {
        Self::new(0.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(value: u64) -> Timestamp {
        Timestamp::from_nanos(value * 1_000_000)
    }

    #[test]
    fn the_counter_counts_whole_milliseconds_and_wraps_at_24_bits() {
        let clock = DeviceClock::default();
        assert_eq!(clock.reading_ms(ms(0)), 0);
        assert_eq!(clock.reading_ms(Timestamp::from_nanos(1_999_999)), 1);
        assert_eq!(clock.reading_ms(ms(123_456)), 123_456);
        assert_eq!(clock.reading_ms(ms(COUNTER_WRAP_MS - 1)), 0xFF_FFFF);
        assert_eq!(clock.reading_ms(ms(COUNTER_WRAP_MS + 100)), 100);
        // Started near the wrap, it passes it within a minute.
        let near = DeviceClock::new((COUNTER_WRAP_MS - 250) as f64, 0.0);
        let stamps: Vec<u32> = (0..5).map(|k| near.reading_ms(ms(100 * k))).collect();
        assert_eq!(stamps, [16_776_966, 16_777_066, 16_777_166, 50, 150]);
    }

    #[test]
    fn a_drifting_counter_gains_its_parts_per_million_and_a_reset_restarts_it() {
        let mut clock = DeviceClock::new(1000.0, 50.0);
        // 50 ppm over 1000 s is 50 ms.
        assert_eq!(clock.reading_ms(ms(1_000_000)), 1000 + 1_000_000 + 50);
        clock.reset(ms(2_000_000));
        assert_eq!(clock.reading_ms(ms(2_000_000)), 0);
        assert_eq!(clock.reading_ms(ms(2_000_100)), 100);
    }
}
