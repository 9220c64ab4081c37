//! Progress as plain lines, for logs (CI, pipes, Slurm's output files) where a bar cannot
//! redraw itself: a line now and then with the count, the pace and the time left, and one
//! when the work ends, so a long job's log stays a few lines long.

use std::io::Write;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::{Pace, Progress, ProgressEvent, duration_text};

/// When a line is written while work goes on; the line at the end is always written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Throttle {
    /// A line each time the work passes another this many per cent of its total.
    pub step_pct: u64,
    /// Never two lines closer together than this.
    pub min_gap: Duration,
    /// A line after this long without one, total known or not (that the work is alive).
    pub heartbeat: Duration,
}

impl Default for Throttle {
    /// A line every 10 %, at most one in 2 s, and one at least every 30 s.
    fn default() -> Self {
        Self {
            step_pct: 10,
            min_gap: Duration::from_secs(2),
            heartbeat: Duration::from_secs(30),
        }
    }
}

/// The clock lines are timed by: time since some fixed moment.
type Clock = Box<dyn Fn() -> Duration + Send + Sync>;

/// Writes progress as lines to `W` (stderr, or a buffer in a test), [`Throttle`]d.
pub struct ProgressLines<W> {
    state: Mutex<State<W>>,
    clock: Clock,
    throttle: Throttle,
}

impl<W> std::fmt::Debug for ProgressLines<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProgressLines")
            .field("throttle", &self.throttle)
            .finish_non_exhaustive()
    }
}

/// The work going on, if any, and the writer.
struct State<W> {
    out: W,
    work: Option<Work>,
}

/// One piece of work between its start and its end.
struct Work {
    what: String,
    unit: String,
    total: Option<u64>,
    done: u64,
    failed: u64,
    started_at: Duration,
    last_line_at: Duration,
    last_step: u64,
}

impl Work {
    /// The step (of `step_pct` per cent) the count is in; 0 without a total.
    fn step(&self, step_pct: u64) -> u64 {
        match self.total {
            Some(total) if total > 0 && step_pct > 0 => {
                self.done.min(total).saturating_mul(100) / total / step_pct
            }
            _ => 0,
        }
    }

    /// The count against the total (never below the count: a plan's estimate may fall
    /// short).
    fn total(&self) -> Option<u64> {
        self.total.map(|total| total.max(self.done))
    }

    fn pace(&self, now: Duration) -> Pace {
        Pace {
            done: self.done,
            total: self.total(),
            elapsed: now.saturating_sub(self.started_at),
        }
    }

    fn failures(&self) -> String {
        if self.failed > 0 {
            format!(", {} failed", self.failed)
        } else {
            String::new()
        }
    }

    /// `campaign smoke: 400/1000 runs (40 %), 4.1 runs/s, 2m26s left, 3 failed`.
    fn going_line(&self, now: Duration) -> String {
        let pace = self.pace(now);
        match self.total() {
            Some(total) => format!(
                "{}: {}/{total} {} ({} %), {}, {}{}",
                self.what,
                self.done,
                self.unit,
                (self.done * 100).checked_div(total).unwrap_or(100),
                pace.rate_text(&self.unit),
                pace.left_text(),
                self.failures()
            ),
            None => format!(
                "{}: {} {}, {}, {} so far{}",
                self.what,
                self.done,
                self.unit,
                pace.rate_text(&self.unit),
                duration_text(pace.elapsed),
                self.failures()
            ),
        }
    }

    /// `campaign smoke: 1000/1000 runs in 4m02s, 4.1 runs/s, 3 failed`.
    fn end_line(&self, now: Duration) -> String {
        let pace = self.pace(now);
        let count = match self.total() {
            Some(total) => format!("{}/{total}", self.done),
            None => self.done.to_string(),
        };
        format!(
            "{}: {count} {} in {}, {}{}",
            self.what,
            self.unit,
            duration_text(pace.elapsed),
            pace.rate_text(&self.unit),
            self.failures()
        )
    }
}

impl<W: Write + Send> ProgressLines<W> {
    /// Lines to `out`, timed by the wall clock, with the default [`Throttle`].
    pub fn new(out: W) -> Self {
        let start = Instant::now();
        Self::with_clock(out, Throttle::default(), move || start.elapsed())
    }

    /// Lines to `out`, as `throttle` says, timed by `clock` (a test's own, which moves only
    /// when the test moves it).
    pub fn with_clock(
        out: W,
        throttle: Throttle,
        clock: impl Fn() -> Duration + Send + Sync + 'static,
    ) -> Self {
        Self {
            state: Mutex::new(State { out, work: None }),
            clock: Box::new(clock),
            throttle,
        }
    }

    /// The writer back, with what was written to it.
    pub fn into_inner(self) -> W {
        self.state
            .into_inner()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .out
    }

    /// Writes `line` as it is (a failure to tell, between the progress lines).
    pub fn line(&self, line: &str) {
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let _ = writeln!(state.out, "{line}");
    }
}

impl<W: Write + Send> Progress for ProgressLines<W> {
    fn report(&self, event: &ProgressEvent<'_>) {
        let now = (self.clock)();
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let State { out, work } = &mut *state;
        // A line that cannot be written (stderr closed) is dropped: progress never stops
        // the work.
        match *event {
            ProgressEvent::Started { what, total, unit } => {
                if let Some(previous) = work.take() {
                    let _ = writeln!(out, "{}", previous.end_line(now));
                }
                *work = Some(Work {
                    what: what.to_owned(),
                    unit: unit.to_owned(),
                    total,
                    done: 0,
                    failed: 0,
                    started_at: now,
                    last_line_at: now,
                    last_step: 0,
                });
            }
            ProgressEvent::Advanced { done, failed } => {
                let Some(work) = work else { return };
                work.done = work.done.max(done);
                work.failed = work.failed.max(failed);
                let since = now.saturating_sub(work.last_line_at);
                let step = work.step(self.throttle.step_pct);
                if since >= self.throttle.min_gap
                    && (step > work.last_step || since >= self.throttle.heartbeat)
                {
                    let _ = writeln!(out, "{}", work.going_line(now));
                    work.last_line_at = now;
                    work.last_step = step;
                }
            }
            ProgressEvent::Finished => {
                if let Some(work) = work.take() {
                    let _ = writeln!(out, "{}", work.end_line(now));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicU64, Ordering};

    use super::*;

    /// Lines to a buffer, timed by a clock the test sets (in ms).
    fn lines() -> (ProgressLines<Vec<u8>>, Arc<AtomicU64>) {
        let now_ms = Arc::new(AtomicU64::new(0));
        let clock = Arc::clone(&now_ms);
        let lines = ProgressLines::with_clock(Vec::new(), Throttle::default(), move || {
            Duration::from_millis(clock.load(Ordering::SeqCst))
        });
        (lines, now_ms)
    }

    fn text(lines: ProgressLines<Vec<u8>>) -> String {
        String::from_utf8(lines.into_inner()).expect("utf-8")
    }

    /// Starts `total` units, reports each `step_ms` apart, and ends.
    fn run(total: u64, step_ms: u64) -> String {
        let (lines, now_ms) = lines();
        lines.report(&ProgressEvent::Started {
            what: "campaign smoke",
            total: Some(total),
            unit: "runs",
        });
        for done in 1..=total {
            now_ms.fetch_add(step_ms, Ordering::SeqCst);
            lines.report(&ProgressEvent::Advanced {
                done,
                failed: done / 100,
            });
        }
        lines.report(&ProgressEvent::Finished);
        text(lines)
    }

    #[test]
    fn a_thousand_units_give_a_few_lines_the_last_of_them_all() {
        // 1000 runs 240 ms apart: 4 minutes, a line every 10 %.
        let text = run(1000, 240);
        println!("{text}");
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            (2..=12).contains(&lines.len()),
            "{} lines for 1000 units",
            lines.len()
        );
        assert_eq!(
            lines.first().copied(),
            Some("campaign smoke: 100/1000 runs (10 %), 4.2 runs/s, 3m36s left, 1 failed")
        );
        assert_eq!(
            lines.last().copied(),
            Some("campaign smoke: 1000/1000 runs in 4m00s, 4.2 runs/s, 10 failed")
        );
    }

    #[test]
    fn fast_work_is_not_told_more_often_than_the_gap_allows() {
        // 1000 units in 1 s: no line before the end.
        let text = run(1000, 1);
        println!("{text}");
        assert_eq!(
            text,
            "campaign smoke: 1000/1000 runs in 1.0s, 1000 runs/s, 10 failed\n"
        );
    }

    #[test]
    fn work_at_no_time_divides_by_nothing() {
        let at_once = run(1000, 0);
        println!("{at_once}");
        assert_eq!(
            at_once,
            "campaign smoke: 1000/1000 runs in 0.00s, - runs/s, 10 failed\n"
        );
        let (lines, _) = lines();
        lines.report(&ProgressEvent::Started {
            what: "empty",
            total: Some(0),
            unit: "runs",
        });
        lines.report(&ProgressEvent::Advanced { done: 0, failed: 0 });
        lines.report(&ProgressEvent::Finished);
        assert_eq!(text(lines), "empty: 0/0 runs in 0.00s, - runs/s\n");
    }

    #[test]
    fn work_of_unknown_size_says_it_is_alive_every_heartbeat() {
        let (lines, now_ms) = lines();
        lines.report(&ProgressEvent::Started {
            what: "run valley",
            total: None,
            unit: "scans",
        });
        // 600 scans 1 s apart: ten minutes, a line every 30 s.
        for done in 1..=600 {
            now_ms.fetch_add(1000, Ordering::SeqCst);
            lines.report(&ProgressEvent::Advanced { done, failed: 0 });
        }
        lines.report(&ProgressEvent::Finished);
        let text = text(lines);
        let count = text.lines().count();
        println!("{count} lines:\n{text}");
        assert_eq!(count, 21, "20 heartbeats and the end");
        assert!(text.starts_with("run valley: 30 scans, 1.0 scans/s, 30s so far\n"));
        assert!(text.ends_with("run valley: 600 scans in 10m00s, 1.0 scans/s\n"));
    }

    #[test]
    fn a_count_past_the_estimate_raises_the_total() {
        let (lines, now_ms) = lines();
        lines.report(&ProgressEvent::Started {
            what: "run corridor",
            total: Some(18),
            unit: "scans",
        });
        now_ms.store(19_000, Ordering::SeqCst);
        lines.report(&ProgressEvent::Advanced {
            done: 19,
            failed: 0,
        });
        lines.report(&ProgressEvent::Finished);
        let text = text(lines);
        println!("{text}");
        assert!(text.contains("19/19 scans (100 %)"), "{text}");
        assert!(text.ends_with("run corridor: 19/19 scans in 19s, 1.0 scans/s\n"));
    }
}
