//! `--backend hw`: the robot's devices through the real drivers, as `DEVICES.toml` says how
//! to reach them (a serial device or a TCP address each).

use std::net::SocketAddr;
use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use crawler_robot::drivers::{
    ArmMcu, BaseMcu, HardwareRobot, HostClock, McuConfig, McuLink, UrgConfig, UrgDriver,
};
use crawler_robot::link::{SerialTransport, TcpTransport, Transport};
use serde::Deserialize;

/// The robot on its links.
pub type Hardware = HardwareRobot<Box<dyn Transport>, Box<dyn Transport>, Box<dyn Transport>>;

/// `DEVICES.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DevicesFile {
    /// Robot seconds per host second: 1 on the robot; the server's `--speed` on the twin.
    #[serde(default = "one")]
    pub time_scale: f64,
    /// The URG-04LX.
    pub urg: LinkSpec,
    /// The base MCU.
    pub base: BaseSpec,
    /// The arm MCU.
    pub arm: LinkSpec,
}

fn one() -> f64 {
    1.0
}

/// A link: a serial device or a TCP address.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// A serial device, e.g. `/dev/ttyACM0` or `/dev/rfcomm0`.
    pub serial: Option<String>,
    /// Its baud rate (irrelevant on USB). Default 115200.
    #[serde(default = "default_baud")]
    pub baud: u32,
    /// A TCP address, e.g. `127.0.0.1:10940`.
    pub tcp: Option<SocketAddr>,
}

/// The base MCU's link and encoder scale.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    #[serde(flatten)]
    pub link: LinkSpec,
    /// Encoder counts per metre of belt.
    pub counts_per_m: f64,
}

fn default_baud() -> u32 {
    115_200
}

impl DevicesFile {
    /// Reads `path`.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let file: Self = toml::from_str(&text).with_context(|| format!("{}", path.display()))?;
        anyhow::ensure!(
            file.time_scale.is_finite() && file.time_scale > 0.0,
            "{}: time_scale {} must be positive",
            path.display(),
            file.time_scale
        );
        anyhow::ensure!(
            file.base.counts_per_m.is_finite() && file.base.counts_per_m > 0.0,
            "{}: base.counts_per_m {} must be positive",
            path.display(),
            file.base.counts_per_m
        );
        Ok(file)
    }
}

fn open(name: &str, spec: &LinkSpec) -> anyhow::Result<Box<dyn Transport>> {
    match (&spec.serial, spec.tcp) {
        (Some(path), None) => Ok(Box::new(
            SerialTransport::open(path, spec.baud).with_context(|| format!("the {name}"))?,
        )),
        (None, Some(address)) => Ok(Box::new(
            TcpTransport::connect(address)
                .with_context(|| format!("the {name} at tcp {address}"))?,
        )),
        _ => anyhow::bail!(
            "[{name}] needs exactly one of serial = \"/dev/...\" or tcp = \"host:port\""
        ),
    }
}

/// Connects every device of `file`.
pub fn connect(file: &DevicesFile) -> anyhow::Result<Hardware> {
    let clock = HostClock::new(Instant::now(), file.time_scale);
    let stamp = move || clock.now();
    let urg = UrgDriver::connect(
        open("urg", &file.urg)?,
        UrgConfig::default(),
        Box::new(stamp),
    )
    .context("connecting the URG-04LX")?;
    let base = BaseMcu::new(
        McuLink::new(open("base", &file.base.link)?, McuConfig::default()),
        file.base.counts_per_m,
        Box::new(stamp),
    );
    let arm = ArmMcu::new(McuLink::new(open("arm", &file.arm)?, McuConfig::default()));
    Ok(HardwareRobot::new(urg, base, arm, clock))
}
