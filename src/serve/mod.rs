//! `twin serve`: the twin as the real robot's hardware. The simulation runs in real time
//! (or `--speed` times faster), and its URG-04LX, base MCU and arm MCU answer on loopback
//! TCP exactly as the real devices answer on their links, so the real drivers, controller
//! and mapper run against it unchanged (`twin run --backend hw`).

mod connection;
mod faults;
mod pty;
mod twin_devices;

use std::net::{SocketAddr, TcpListener};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use crawler_robot::devices::Clock;
use crawler_sim::{NoiseMode, SimBackend, SimWorld};

pub use faults::FaultSpec;
pub use twin_devices::SharedTwin;

use crate::loaded::Loaded;

/// What `twin serve` was asked for.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// The URG-04LX's address (Ethernet Hokuyos use port 10940).
    pub urg: SocketAddr,
    /// The base MCU's address.
    pub base: SocketAddr,
    /// The arm MCU's address.
    pub arm: SocketAddr,
    /// Simulated seconds per wall-clock second.
    pub speed: f64,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Sensor noise.
    pub noise: NoiseMode,
    /// Stop after this much wall time (default: run until killed).
    pub duration: Option<Duration>,
    /// Faults injected into the replies.
    pub faults: FaultSpec,
    /// Serve on pseudo-terminals instead of TCP.
    pub pty: bool,
    /// Write the ground truth of every scan served here (for `twin run --truth`).
    pub truth_log: Option<std::path::PathBuf>,
}

/// Runs the server for the scenario at `path`.
pub fn run(path: &std::path::Path, options: &ServeOptions) -> anyhow::Result<()> {
    anyhow::ensure!(
        options.speed.is_finite() && options.speed > 0.0 && options.speed <= 100.0,
        "--speed {} must be in (0, 100]",
        options.speed
    );
    for (device, address) in [
        ("urg", options.urg),
        ("base", options.base),
        ("arm", options.arm),
    ] {
        anyhow::ensure!(
            address.ip().is_loopback(),
            "--{device}-tcp {address}: the virtual hardware binds loopback addresses only"
        );
    }
    options.faults.validate()?;
    let loaded = Loaded::read(path)?;
    let world = SimWorld::new(&loaded.scenario, &loaded.description)?;
    let mut backend = SimBackend::new(world, &loaded.scenario, options.seed, options.noise)?;
    backend.wait(Duration::from_secs_f64(crate::run::LANDING_S))?;
    let twin = Arc::new(SharedTwin::new(
        backend,
        options.speed,
        options.truth_log.as_deref(),
    )?);
    let stop = Arc::new(AtomicBool::new(false));
    let faults = Arc::new(faults::Faults::new(options.faults));
    let mut threads = Vec::new();
    for (device, address) in [
        (connection::Device::Urg, options.urg),
        (connection::Device::Base, options.base),
        (connection::Device::Arm, options.arm),
    ] {
        let (twin, stop, faults) = (Arc::clone(&twin), Arc::clone(&stop), Arc::clone(&faults));
        if options.pty {
            let pty =
                pty::Pty::open().with_context(|| format!("the {device}'s pseudo-terminal"))?;
            outln!("{device}: pty {}", pty.path.display());
            threads.push(std::thread::spawn(move || {
                connection::serve_pty(device, pty, &twin, &faults, &stop);
            }));
        } else {
            let listener = TcpListener::bind(address)
                .with_context(|| format!("binding {address} for the {device}"))?;
            listener.set_nonblocking(true)?;
            outln!("{device}: tcp {}", listener.local_addr()?);
            threads.push(std::thread::spawn(move || {
                connection::serve(device, &listener, &twin, &faults, &stop);
            }));
        }
    }
    outln!(
        "serving {} at {}x real time; stop with Ctrl-C",
        loaded.scenario.name,
        options.speed
    );
    let started = Instant::now();
    let outcome = twin.run_clock(
        &stop,
        |elapsed| options.duration.is_some_and(|d| elapsed >= d),
        started,
    );
    stop.store(true, Ordering::SeqCst);
    for thread in threads {
        let _ = thread.join();
    }
    outcome
}
