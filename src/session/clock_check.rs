//! How well a run through the drivers put the sensor's scans on the host's time base,
//! measured against the server's truth: both processes read the machine's monotonic clock,
//! so the time a scan's step 0 passed in the twin is known on the host's time line too.

use crate::formats::{ScanLine, TruthLog};

use super::robot::HostClockState;

/// `at` on the machine's monotonic clock, ns; `None` without the `serial` feature (the
/// host's clock is read through nix), so the check is then not made.
#[cfg(feature = "serial")]
fn host_monotonic_ns(at: std::time::Instant) -> Option<u64> {
    crawler_robot::monotonic::monotonic_ns(at)
}

/// Without the `serial` feature the host's monotonic clock is not read.
#[cfg(not(feature = "serial"))]
fn host_monotonic_ns(_at: std::time::Instant) -> Option<u64> {
    None
}

/// The host's step-0 stamps against the server's truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockCheck {
    /// Scans the truth log times.
    pub scans: usize,
    /// Median of stamp minus truth, ms of robot time.
    pub median_error_ms: f64,
    /// Largest |stamp minus truth|, ms of robot time.
    pub max_abs_error_ms: f64,
    /// The drift the driver found, ppm.
    pub drift_ppm: f64,
    /// The served sensor's drift, ppm, if the log says.
    pub true_drift_ppm: Option<f64>,
}

impl ClockCheck {
    /// The check of `lines` against `log`; `None` when the log times no scan of them.
    pub fn measure(lines: &[ScanLine], log: &TruthLog, clock: &HostClockState) -> Option<Self> {
        let start_ns = host_monotonic_ns(clock.start)? as f64;
        let mut errors_ms: Vec<f64> = lines
            .iter()
            .filter_map(|line| {
                let truth_ns = log.step0_monotonic_ns(line.device_stamp_ms?)? as f64;
                let true_robot_ms = (truth_ns - start_ns) * clock.scale * 1e-6;
                Some(line.step0_stamp().as_nanos() as f64 * 1e-6 - true_robot_ms)
            })
            .collect();
        if errors_ms.is_empty() {
            return None;
        }
        errors_ms.sort_by(f64::total_cmp);
        let median_error_ms = errors_ms[errors_ms.len() / 2];
        let max_abs_error_ms = errors_ms.iter().map(|e| e.abs()).fold(0.0, f64::max);
        Some(Self {
            scans: errors_ms.len(),
            median_error_ms,
            max_abs_error_ms,
            drift_ppm: clock.urg_drift_ppm,
            true_drift_ppm: log.clock_drift_ppm,
        })
    }
}

impl std::fmt::Display for ClockCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} scans' step 0 against the server's truth: median {:+.2} ms, largest {:.2} ms; \
             drift found {:.1} ppm",
            self.scans, self.median_error_ms, self.max_abs_error_ms, self.drift_ppm
        )?;
        if let Some(truth) = self.true_drift_ppm {
            write!(f, " (served {truth:.1} ppm)")?;
        }
        Ok(())
    }
}
