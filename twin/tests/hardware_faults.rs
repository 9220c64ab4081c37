//! Faults on the hardware path: `twin serve` corrupts, drops and delays its replies and
//! drops its links; the drivers recover (or stop with a clear error), no corrupted data
//! reaches the cloud, and the base MCU's watchdog stops tracks left without commands.
//!
//! The server draws its faults from its seed (0 here), one stream per device link, by byte
//! position, so each run of a test meets the same faults in the URG's replies (whose
//! lengths do not depend on timing): the counts below repeat from run to run.

mod common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

use common::hardware::{run_hw_with, serve, try_run_hw_with};
use common::{assert_within, temp_files};
use crawler_robot::mcu::{Frame, FrameReader, Request, Response, WATCHDOG_MS};
use crawler_twin::RunReport;

const VALLEY: &str = "scenarios/valley.toml";
/// The links are what these tests try: the exact twin behind them (and a host that reads
/// its servos), so a fault shows against the pipeline alone.
const IDEAL: [&str; 2] = ["--profile", "ideal"];

/// The number after `label` in the hardware run's device summary line.
fn count(stdout: &str, label: &str) -> u64 {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("devices:"))
        .unwrap_or_else(|| panic!("no device summary in {stdout}"));
    let before = line
        .split(label)
        .next()
        .unwrap_or_else(|| panic!("no '{label}' in {line}"));
    before
        .split_whitespace()
        .last()
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count before '{label}' in {line}"))
}

/// The valley's report through faults: every scan of the plan, and a cloud as good as a
/// clean run's (largest 3D error 1.8 mm there; other noise draws after retried scans).
fn assert_clean_result(report: &RunReport, what: &str) {
    assert_eq!(report.header().scans, 51, "{what}: every scan");
    let sensing = report.as_sensing().expect("the valley is a sensing run");
    let worst_mm = sensing
        .reference_points
        .iter()
        .map(|r| r.row.position_error_mm)
        .fold(0.0, f64::max);
    println!("{what}: largest 3D error {worst_mm:.2} mm");
    assert!(
        worst_mm < 5.0,
        "{what}: a reference point {worst_mm:.2} mm off"
    );
}

/// The URG's counts of the run: corrupted replies, dropped scans, timeouts, printed.
fn urg_counts(stdout: &str, what: &str) -> (u64, u64, u64) {
    let counts = (
        count(stdout, "corrupted replies"),
        count(stdout, "dropped scans"),
        count(stdout, "timeouts"),
    );
    println!(
        "{what}: urg {} corrupted replies, {} dropped scans, {} timeouts",
        counts.0, counts.1, counts.2
    );
    counts
}

// At --flip-bit 0.0002 a 2134-byte GD reply is corrupted with p = 1 - 0.9998^2134 = 0.35:
// about 27 corrupted replies in a 51-scan run, and a scan lost to three in a row with
// p = 0.042. The driver drops such a scan and takes the next.
#[test]
fn flipped_bits_are_caught_and_the_scans_taken_again() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--flip-bit", "0.0002", "--profile", "ideal"]);
    let (report, stdout) = run_hw_with(VALLEY, &server, dir.path(), &IDEAL);
    let (corrupted, _, _) = urg_counts(&stdout, "flipped bits");
    assert!(corrupted > 0, "{stdout}");
    assert_clean_result(&report, "flipped bits");
}

// At --flip-bit 0.0003 a GD reply is corrupted with p = 0.47 and a scan lost with
// p = 0.47^3 = 0.106: some scans of the run are lost for any seed (none lost has
// p = 0.894^51 = 0.003), five in a row hardly ever (51 x 0.106^5 = 7e-4).
#[test]
fn a_scan_lost_to_a_noisy_link_is_dropped_and_the_run_goes_on() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--flip-bit", "0.0003", "--profile", "ideal"]);
    let (report, stdout) = run_hw_with(VALLEY, &server, dir.path(), &IDEAL);
    let (corrupted, dropped, _) = urg_counts(&stdout, "lost scans");
    assert!(dropped > 0, "{stdout}");
    assert!(corrupted >= 3 * dropped, "{stdout}");
    assert_clean_result(&report, "lost scans");
}

#[test]
fn dropped_bytes_are_caught_and_the_scans_taken_again() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--drop-byte", "0.00005", "--profile", "ideal"]);
    let (report, stdout) = run_hw_with(VALLEY, &server, dir.path(), &IDEAL);
    let (corrupted, _, timeouts) = urg_counts(&stdout, "dropped bytes");
    assert!(corrupted + timeouts > 0, "{stdout}");
    assert_clean_result(&report, "dropped bytes");
}

#[test]
fn delayed_replies_only_slow_the_run() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--delay-ms", "30", "--profile", "ideal"]);
    let (report, stdout) = run_hw_with(VALLEY, &server, dir.path(), &IDEAL);
    assert_eq!(count(&stdout, "timeouts"), 0, "{stdout}");
    assert_clean_result(&report, "delays");
}

#[test]
fn a_dropped_link_is_reconnected() {
    let dir = temp_files(&[]);
    let server = serve(
        VALLEY,
        &["--drop-link-after-s", "1.5", "--profile", "ideal"],
    );
    let (report, stdout) = run_hw_with(VALLEY, &server, dir.path(), &IDEAL);
    assert!(count(&stdout, "reconnects") >= 1, "{stdout}");
    // The twin's counter runs on across the drop: the calibration again continues it.
    assert_eq!(count(&stdout, "counter restarts"), 0, "{stdout}");
    assert_clean_result(&report, "link drop");
}

#[test]
fn a_link_too_lossy_to_use_stops_the_run_with_a_clear_error() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--drop-byte", "0.01", "--profile", "ideal"]);
    let ideal = IDEAL.map(std::ffi::OsStr::new);
    let outcome = try_run_hw_with(VALLEY, &server, dir.path(), &ideal);
    assert!(!outcome.success, "{}", outcome.stdout);
    assert!(!outcome.stderr.contains("panicked"), "{}", outcome.stderr);
    assert!(
        outcome.stderr.contains("tcp 127.0.0.1:")
            && (outcome.stderr.contains("no valid reply")
                || outcome.stderr.contains("no reply")
                || outcome.stderr.contains("too noisy to use")),
        "the link and what failed on it: {}",
        outcome.stderr
    );
    println!("{}", outcome.stderr);
    let report = dir.path().join("hw/report.json");
    assert!(!report.exists(), "no report from a run that did not finish");
}

/// The base MCU on a test's own connection, asked one request at a time.
struct BaseClient {
    stream: TcpStream,
    reader: FrameReader,
    seq: u8,
}

/// Reads of 20 ms without the reply before [`BaseClient::ask`] gives up: 2 s.
const EMPTY_READS: u32 = 100;

impl BaseClient {
    fn connect(address: &str) -> Self {
        let stream = TcpStream::connect(address).expect("the base MCU");
        stream
            .set_read_timeout(Some(Duration::from_millis(20)))
            .expect("timeout");
        Self {
            stream,
            reader: FrameReader::new(),
            seq: 0,
        }
    }

    /// Sends `request` and returns its reply.
    fn ask(&mut self, request: Request) -> Response {
        self.seq = self.seq.wrapping_add(1);
        self.stream
            .write_all(&request.to_frame(self.seq).encode())
            .expect("send");
        let mut buf = [0_u8; 256];
        for _ in 0..EMPTY_READS {
            let n = self.stream.read(&mut buf).unwrap_or(0);
            for line in self.reader.push(&buf[..n]) {
                let frame = Frame::decode(&line).expect("a valid frame");
                if frame.seq == self.seq {
                    return Response::from_frame(&frame).expect("a reply");
                }
            }
        }
        panic!("no reply to {request:?}");
    }

    /// The left track's encoder count and the MCU's clock, ms of robot time.
    fn left_count(&mut self) -> (i32, u32) {
        match self.ask(Request::ReadEncoders) {
            Response::Encoders { left, ms, .. } => (left, ms),
            other => panic!("{other:?}"),
        }
    }

    /// Whether the watchdog has stopped the tracks, and the MCU's clock.
    fn watchdog(&mut self) -> (bool, u32) {
        match self.ask(Request::Status) {
            Response::Status {
                watchdog_stopped,
                ms,
                ..
            } => (watchdog_stopped, ms),
            other => panic!("{other:?}"),
        }
    }

    /// Asks the status until `done` takes it, or fails the test once `limit_ms` of robot
    /// time have passed since `since_ms`: the last status `done` refused (if any) and the
    /// one it took.
    fn poll(
        &mut self,
        since_ms: u32,
        limit_ms: u32,
        what: &str,
        done: impl Fn(bool, u32) -> bool,
    ) -> (Option<(bool, u32)>, (bool, u32)) {
        let mut refused = None;
        // A generous bound in case the twin's clock stood still: at 4x a few thousand
        // requests pass in a second of robot time.
        for _ in 0..1_000_000 {
            let status = self.watchdog();
            if done(status.0, status.1) {
                return (refused, status);
            }
            assert!(
                status.1.wrapping_sub(since_ms) <= limit_ms,
                "{what}: not after {limit_ms} ms of robot time ({status:?})"
            );
            refused = Some(status);
        }
        panic!("{what}: the MCU's clock stands at {refused:?}");
    }
}

#[test]
fn the_watchdog_stops_tracks_left_without_commands() {
    let server = serve("scenarios/flat.toml", &[]);
    let mut base = BaseClient::connect(&server.addresses[1]);
    let (start_count, before_ms) = base.left_count();
    let drive = Request::SetTracks {
        left_mmps: 200,
        right_mmps: 200,
    };
    assert_eq!(base.ask(drive), Response::Ack);
    // The command arrived between `before_ms` and `after_ms` on the MCU's clock.
    let (stopped, after_ms) = base.watchdog();
    assert!(!stopped, "stopped at once ({after_ms} ms)");
    // Wait on robot time, not the wall clock: ask until the watchdog reports the stop.
    let (running, (_, stop_ms)) =
        base.poll(after_ms, 10 * WATCHDOG_MS, "watchdog stop", |stopped, _| {
            stopped
        });
    let last_running_ms = running.map_or(after_ms, |(_, ms)| ms);
    println!(
        "command at {before_ms}..{after_ms} ms, still running at {last_running_ms} ms, stopped \
         at {stop_ms} ms (robot time)"
    );
    assert_within(
        "robot time from the command to the first status reporting the stop, ms",
        f64::from(stop_ms.wrapping_sub(before_ms)),
        f64::from(WATCHDOG_MS),
        f64::INFINITY,
    );
    // Within 4 watchdog periods: slack for a loaded machine, where the twin steps its
    // clock (and its watchdog) in coarser slices.
    assert_within(
        "robot time from the acknowledged command to the last status with the tracks running, ms",
        f64::from(last_running_ms.wrapping_sub(after_ms)),
        0.0,
        f64::from(4 * WATCHDOG_MS),
    );
    // Let the belts coast to rest (0.1 s at 2 m/s^2), then read the travel twice, 0.5 s of
    // robot time apart.
    base.poll(stop_ms, 5_000, "coasting", |_, ms| {
        ms.wrapping_sub(stop_ms) >= 300
    });
    let (stopped_count, stopped_ms) = base.left_count();
    base.poll(stopped_ms, 5_000, "standing", |_, ms| {
        ms.wrapping_sub(stopped_ms) >= 500
    });
    let (later_count, _) = base.left_count();
    let moved_counts = stopped_count - start_count;
    println!(
        "moved {moved_counts} counts before the watchdog; then {} more",
        later_count - stopped_count
    );
    // 0.2 m/s is 0.4 counts per ms at 2000 counts/m for as long as the watchdog let the
    // tracks run (the belts' ramp up and their coasting roughly cancel: 20 counts each).
    let counts_per_ms = 0.2 * 2000.0 / 1000.0;
    assert_within(
        "encoder counts moved before the watchdog",
        f64::from(moved_counts),
        counts_per_ms * f64::from(last_running_ms.wrapping_sub(after_ms)) - 40.0,
        counts_per_ms * f64::from(stop_ms.wrapping_sub(before_ms)) + 40.0,
    );
    assert!(
        (later_count - stopped_count).abs() < 10,
        "still moving after the watchdog: {stopped_count} then {later_count}"
    );
}
