//! Faults on the hardware path: `twin serve` corrupts, drops and delays its replies and
//! drops its links; the drivers recover (or stop with a clear error), no corrupted data
//! reaches the cloud, and the base MCU's watchdog stops tracks left without commands.

mod common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use common::hardware::{run_hw, serve, try_run_hw};
use common::temp_files;
use crawler_robot::mcu::{Frame, FrameReader, Request, Response};
use serde_json::Value;

const VALLEY: &str = "scenarios/valley.toml";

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
fn assert_clean_result(report: &Value, what: &str) {
    assert_eq!(report["scans"].as_u64(), Some(51), "{what}: every scan");
    let worst_mm = report["reference_points"]
        .as_array()
        .expect("references")
        .iter()
        .map(|r| r["position_error_mm"].as_f64().unwrap_or(f64::INFINITY))
        .fold(0.0, f64::max);
    println!("{what}: largest 3D error {worst_mm:.2} mm");
    assert!(
        worst_mm < 5.0,
        "{what}: a reference point {worst_mm:.2} mm off"
    );
}

#[test]
fn flipped_bits_are_caught_and_the_scans_taken_again() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--flip-bit", "0.0002"]);
    let (report, stdout) = run_hw(VALLEY, &server, dir.path());
    assert!(count(&stdout, "corrupted replies") > 0, "{stdout}");
    assert_clean_result(&report, "flipped bits");
}

#[test]
fn dropped_bytes_are_caught_and_the_scans_taken_again() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--drop-byte", "0.00005"]);
    let (report, stdout) = run_hw(VALLEY, &server, dir.path());
    assert!(
        count(&stdout, "corrupted replies") + count(&stdout, "timeouts") > 0,
        "{stdout}"
    );
    assert_clean_result(&report, "dropped bytes");
}

#[test]
fn delayed_replies_only_slow_the_run() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--delay-ms", "30"]);
    let (report, stdout) = run_hw(VALLEY, &server, dir.path());
    assert_eq!(count(&stdout, "timeouts"), 0, "{stdout}");
    assert_clean_result(&report, "delays");
}

#[test]
fn a_dropped_link_is_reconnected() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--drop-link-after-s", "1.5"]);
    let (report, stdout) = run_hw(VALLEY, &server, dir.path());
    assert!(count(&stdout, "reconnects") >= 1, "{stdout}");
    assert_clean_result(&report, "link drop");
}

#[test]
fn a_link_too_lossy_to_use_stops_the_run_with_a_clear_error() {
    let dir = temp_files(&[]);
    let server = serve(VALLEY, &["--drop-byte", "0.01"]);
    let outcome = try_run_hw(VALLEY, &server, dir.path());
    assert!(!outcome.success, "{}", outcome.stdout);
    assert!(!outcome.stderr.contains("panicked"), "{}", outcome.stderr);
    assert!(
        outcome.stderr.contains("tcp 127.0.0.1:")
            && (outcome.stderr.contains("no valid reply") || outcome.stderr.contains("no reply")),
        "the link and what failed on it: {}",
        outcome.stderr
    );
    println!("{}", outcome.stderr);
    let report = dir.path().join("hw/report.json");
    assert!(!report.exists(), "no report from a run that did not finish");
}

/// Sends `request` to the MCU on `stream` and returns its reply.
fn ask(stream: &mut TcpStream, reader: &mut FrameReader, seq: u8, request: Request) -> Response {
    stream
        .write_all(&request.to_frame(seq).encode())
        .expect("send");
    let deadline = Instant::now() + Duration::from_secs(2);
    let mut buf = [0_u8; 256];
    while Instant::now() < deadline {
        let n = stream.read(&mut buf).unwrap_or(0);
        for line in reader.push(&buf[..n]) {
            let frame = Frame::decode(&line).expect("a valid frame");
            if frame.seq == seq {
                return Response::from_frame(&frame).expect("a reply");
            }
        }
    }
    panic!("no reply to {request:?}");
}

#[test]
fn the_watchdog_stops_tracks_left_without_commands() {
    let server = serve("scenarios/flat.toml", &[]);
    let mut stream = TcpStream::connect(&server.addresses[1]).expect("the base MCU");
    stream
        .set_read_timeout(Some(Duration::from_millis(20)))
        .expect("timeout");
    let mut reader = FrameReader::new();
    let travel = |stream: &mut TcpStream, reader: &mut FrameReader, seq| match ask(
        stream,
        reader,
        seq,
        Request::ReadEncoders,
    ) {
        Response::Encoders { left, right, .. } => (left, right),
        other => panic!("{other:?}"),
    };
    let start = travel(&mut stream, &mut reader, 1);
    let drive = Request::SetTracks {
        left_mmps: 200,
        right_mmps: 200,
    };
    assert_eq!(ask(&mut stream, &mut reader, 2, drive), Response::Ack);
    // 0.3 s of wall time is 1.2 s on the twin at 4x: well past the 500 ms watchdog.
    std::thread::sleep(Duration::from_millis(300));
    let status = ask(&mut stream, &mut reader, 3, Request::Status);
    let Response::Status {
        watchdog_stopped, ..
    } = status
    else {
        panic!("{status:?}");
    };
    assert!(watchdog_stopped, "{status:?}");
    let stopped = travel(&mut stream, &mut reader, 4);
    std::thread::sleep(Duration::from_millis(200));
    let later = travel(&mut stream, &mut reader, 5);
    let moved_counts = stopped.0 - start.0;
    println!(
        "moved {moved_counts} counts before the watchdog; then {} more",
        later.0 - stopped.0
    );
    // 500 ms at 0.2 m/s is 0.1 m = 200 counts; the tracks coast a little after stopping.
    assert!(
        moved_counts > 100 && moved_counts < 400,
        "{moved_counts} counts"
    );
    assert!(
        (later.0 - stopped.0).abs() < 10,
        "still moving after the watchdog: {later:?}"
    );
}
