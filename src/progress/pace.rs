//! The pace of work, from a count, its total and the time taken so far: units per second
//! and the time left, and both as the short text of a progress line.

use std::time::Duration;

/// Where work stands at one moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pace {
    /// Units done.
    pub done: u64,
    /// Units in all, if known.
    pub total: Option<u64>,
    /// Time since the work started.
    pub elapsed: Duration,
}

impl Pace {
    /// Units per second so far; `None` before a unit is done or any time has passed.
    pub fn per_second(&self) -> Option<f64> {
        let seconds = self.elapsed.as_secs_f64();
        (self.done > 0 && seconds > 0.0).then(|| self.done as f64 / seconds)
    }

    /// The time the units left take at the pace so far; `None` without a total or a pace.
    pub fn left(&self) -> Option<Duration> {
        let total = self.total?;
        let rate = self.per_second()?;
        Duration::try_from_secs_f64(total.saturating_sub(self.done) as f64 / rate).ok()
    }

    /// The pace as text: `4.1 runs/s`, `38 scans/s`, `1.5 runs/min` for work slower than
    /// a unit in ten seconds, `- runs/s` while it is not known.
    pub fn rate_text(&self, unit: &str) -> String {
        match self.per_second() {
            None => format!("- {unit}/s"),
            Some(rate) if rate >= 10.0 => format!("{rate:.0} {unit}/s"),
            Some(rate) if rate >= 0.1 => format!("{rate:.1} {unit}/s"),
            Some(rate) => format!("{:.1} {unit}/min", rate * 60.0),
        }
    }

    /// The time left as text: `2m26s left`, or `time left unknown`.
    pub fn left_text(&self) -> String {
        self.left().map_or_else(
            || "time left unknown".to_owned(),
            |left| format!("{} left", duration_text(left)),
        )
    }
}

/// A duration as a progress line gives it: `0.04s` under a second, `3.2s` under ten, then
/// `42s`, `4m05s`, `1h07m`.
pub fn duration_text(duration: Duration) -> String {
    let seconds = duration.as_secs_f64();
    if seconds < 1.0 {
        return format!("{seconds:.2}s");
    }
    if seconds < 10.0 {
        return format!("{seconds:.1}s");
    }
    let whole = duration.as_secs() + u64::from(duration.subsec_millis() >= 500);
    match whole {
        0..60 => format!("{whole}s"),
        60..3600 => format!("{}m{:02}s", whole / 60, whole % 60),
        _ => format!("{}h{:02}m", whole / 3600, whole % 3600 / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pace(done: u64, total: Option<u64>, elapsed_s: f64) -> Pace {
        Pace {
            done,
            total,
            elapsed: Duration::from_secs_f64(elapsed_s),
        }
    }

    #[test]
    fn no_time_or_no_unit_gives_no_pace_and_no_time_left() {
        for still in [
            pace(0, Some(10), 0.0),
            pace(5, Some(10), 0.0),
            pace(0, Some(10), 3.0),
        ] {
            let (rate, left) = (still.rate_text("runs"), still.left_text());
            println!("{still:?}: {rate}, {left}");
            assert_eq!(still.per_second(), None);
            assert_eq!(rate, "- runs/s");
            assert_eq!(left, "time left unknown");
        }
        assert_eq!(pace(5, None, 2.0).left(), None, "no total, no time left");
    }

    #[test]
    fn the_pace_and_the_time_left_read_as_a_person_says_them() {
        let cases = [
            (pace(250, Some(1000), 60.0), "4.2 runs/s", "3m00s left"),
            (pace(760, Some(1000), 20.0), "38 runs/s", "6.3s left"),
            (pace(3, Some(100), 120.0), "1.5 runs/min", "1h04m left"),
            (pace(1000, Some(1000), 240.0), "4.2 runs/s", "0.00s left"),
        ];
        for (pace, rate, left) in cases {
            let text = (pace.rate_text("runs"), pace.left_text());
            println!("{pace:?}: {text:?}");
            assert_eq!(text, (rate.to_owned(), left.to_owned()));
        }
        assert_eq!(duration_text(Duration::from_millis(40)), "0.04s");
        assert_eq!(duration_text(Duration::from_millis(3240)), "3.2s");
        assert_eq!(duration_text(Duration::from_secs(42)), "42s");
        assert_eq!(duration_text(Duration::from_millis(59_600)), "1m00s");
    }
}
