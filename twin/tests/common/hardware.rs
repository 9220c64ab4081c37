//! The virtual hardware in tests: `twin serve` on free loopback ports, and `twin run
//! --backend hw` against it.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};

use crawler_twin::RunReport;

use super::{root, twin};

/// Simulated seconds per wall second on the server (and the drivers' time scale).
pub const SPEED: f64 = 4.0;

/// A running `twin serve`, killed when dropped.
pub struct Server {
    child: Child,
    /// The DEVICES.toml that reaches it.
    pub devices_toml: String,
    /// The ports it serves: urg, base, arm.
    pub addresses: [String; 3],
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `twin serve scenario` on free loopback ports (`extra` appended to its
/// arguments) and returns it with the DEVICES.toml that reaches it.
pub fn serve(scenario: &str, extra: &[&str]) -> Server {
    serve_on(scenario, SPEED, extra, "tcp")
}

/// [`serve`] at `speed` times real time (a DEVICES.toml with that time scale).
pub fn serve_at(scenario: &str, speed: f64, extra: &[&str]) -> Server {
    serve_on(scenario, speed, extra, "tcp")
}

/// Starts `twin serve scenario --pty` (the devices on pseudo-terminals).
pub fn serve_pty(scenario: &str) -> Server {
    serve_on(scenario, SPEED, &["--pty"], "pty")
}

/// Starts the server; `link` is how it reports its devices: `tcp` or `pty`.
fn serve_on(scenario: &str, speed: f64, extra: &[&str], link: &str) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_twin"))
        .args(["serve", scenario, "--speed", &speed.to_string()])
        .args([
            "--urg-tcp",
            "127.0.0.1:0",
            "--base-tcp",
            "127.0.0.1:0",
            "--arm-tcp",
            "127.0.0.1:0",
        ])
        .args(["--duration-s", "120"])
        .args(extra)
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("start twin serve");
    let stdout = child.stdout.take().expect("stdout");
    let mut lines = BufReader::new(stdout).lines();
    let mut address = |device: &str| -> String {
        let line = lines
            .next()
            .and_then(Result::ok)
            .unwrap_or_else(|| panic!("twin serve printed no address for the {device}"));
        line.strip_prefix(&format!("{device}: {link} "))
            .unwrap_or_else(|| panic!("unexpected line {line:?}"))
            .to_owned()
    };
    let (urg, base, arm) = (address("urg"), address("base"), address("arm"));
    // Keep reading the server's output so it never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    let key = if link == "pty" { "serial" } else { "tcp" };
    let devices_toml = format!(
        "time_scale = {speed}\n[urg]\n{key} = \"{urg}\"\n[base]\n{key} = \"{base}\"\n\
         counts_per_m = 2000\n[arm]\n{key} = \"{arm}\"\n"
    );
    Server {
        child,
        devices_toml,
        addresses: [urg, base, arm],
    }
}

pub use super::run_report as report;

/// Runs `scenario` through the hardware backend against `server`; its report and output.
pub fn run_hw(scenario: &str, server: &Server, dir: &Path) -> (RunReport, String) {
    run_hw_with(scenario, server, dir, &[])
}

/// The same with `extra` arguments to `twin run`.
pub fn run_hw_with(
    scenario: &str,
    server: &Server,
    dir: &Path,
    extra: &[&str],
) -> (RunReport, String) {
    let extra: Vec<&std::ffi::OsStr> = extra.iter().map(|a| a.as_ref()).collect();
    let outcome = try_run_hw_with(scenario, server, dir, &extra);
    assert!(
        outcome.success,
        "twin run {scenario} --backend hw failed:\n{}\n{}",
        outcome.stdout, outcome.stderr
    );
    println!("{}", outcome.stdout);
    (report(&dir.join("hw")), outcome.stdout)
}

/// Runs `scenario` through the hardware backend against `server`, as it goes.
pub fn try_run_hw(scenario: &str, server: &Server, dir: &Path) -> super::Outcome {
    try_run_hw_with(scenario, server, dir, &[])
}

/// [`try_run_hw`] with `extra` arguments.
pub fn try_run_hw_with(
    scenario: &str,
    server: &Server,
    dir: &Path,
    extra: &[&std::ffi::OsStr],
) -> super::Outcome {
    let devices = dir.join("devices.toml");
    std::fs::write(&devices, &server.devices_toml).expect("devices.toml");
    let out = dir.join("hw");
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "run".as_ref(),
        scenario.as_ref(),
        "--backend".as_ref(),
        "hw".as_ref(),
        "--hw".as_ref(),
        devices.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra);
    twin(args)
}
