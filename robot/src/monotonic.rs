//! The machine's monotonic clock (CLOCK_MONOTONIC) as a shared time line: `twin serve` and
//! `twin run --backend hw` are separate processes whose `Instant`s cannot be compared, but
//! on one machine both read the same monotonic clock, so the server's truth of when a scan
//! started can be set against the host's stamp of it.

use std::time::Instant;

use nix::time::{ClockId, clock_gettime};

/// `at` on the machine's monotonic clock, ns; `None` if the clock cannot be read.
pub fn monotonic_ns(at: Instant) -> Option<u64> {
    let now = Instant::now();
    let reading = clock_gettime(ClockId::CLOCK_MONOTONIC).ok()?;
    let now_ns = u64::try_from(reading.tv_sec()).ok()? * 1_000_000_000
        + u64::try_from(reading.tv_nsec()).ok()?;
    let now_ns = i128::from(now_ns);
    let offset_ns = if at <= now {
        -i128::try_from(now.duration_since(at).as_nanos()).ok()?
    } else {
        i128::try_from(at.duration_since(now).as_nanos()).ok()?
    };
    u64::try_from(now_ns + offset_ns).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn instants_keep_their_spacing_on_the_monotonic_clock() {
        let start = Instant::now();
        let later = start + Duration::from_millis(250);
        let (a, b) = (
            monotonic_ns(start).expect("a reading"),
            monotonic_ns(later).expect("a reading"),
        );
        // The two readings are taken apart, a few microseconds at most.
        let spacing_ms = (b - a) as f64 * 1e-6;
        assert!((spacing_ms - 250.0).abs() < 0.1, "{spacing_ms} ms");
    }
}
