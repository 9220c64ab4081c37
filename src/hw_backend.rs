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

/// The robot on its links, noting the sensor's own timestamp of every scan it returns (to
/// match them with a truth log).
pub struct StampedHardware {
    /// The robot.
    pub robot: Hardware,
    /// The sensor's timestamp of each scan returned, in order.
    pub device_ms: Vec<u32>,
}

impl StampedHardware {
    /// Connects every device `devices` (a DEVICES.toml) names.
    pub fn connect(devices: &Path) -> anyhow::Result<Self> {
        let file = DevicesFile::read(devices)?;
        Ok(Self {
            robot: connect(&file)
                .with_context(|| format!("the devices of {}", devices.display()))?,
            device_ms: Vec::new(),
        })
    }
}

impl std::fmt::Debug for StampedHardware {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StampedHardware")
            .field("scans", &self.device_ms.len())
            .finish_non_exhaustive()
    }
}

impl crawler_robot::devices::TrackDrive for StampedHardware {
    fn set_track_speeds(
        &mut self,
        speeds: crawler_robot::devices::TrackSpeeds,
    ) -> Result<(), crawler_robot::devices::DeviceError> {
        self.robot.set_track_speeds(speeds)
    }

    fn track_travel(
        &mut self,
    ) -> Result<crawler_robot::devices::TrackTravel, crawler_robot::devices::DeviceError> {
        self.robot.track_travel()
    }
}

impl crawler_robot::devices::ArmServos for StampedHardware {
    fn set_joint_targets(
        &mut self,
        targets: crawler_robot::kinematics::ArmJoints,
    ) -> Result<(), crawler_robot::devices::DeviceError> {
        self.robot.set_joint_targets(targets)
    }

    fn joint_angles(
        &mut self,
    ) -> Result<crawler_robot::kinematics::ArmJoints, crawler_robot::devices::DeviceError> {
        self.robot.joint_angles()
    }
}

impl crawler_robot::devices::Clock for StampedHardware {
    fn now(&self) -> crawler_robot::time::Timestamp {
        self.robot.now()
    }

    fn wait(
        &mut self,
        span: std::time::Duration,
    ) -> Result<(), crawler_robot::devices::DeviceError> {
        self.robot.wait(span)
    }
}

impl crawler_robot::devices::RangeFinder for StampedHardware {
    fn scan(
        &mut self,
    ) -> Result<crawler_robot::devices::LaserScan, crawler_robot::devices::DeviceError> {
        let scan = self.robot.scan()?;
        self.device_ms.push(
            self.robot
                .urg
                .last_device_timestamp_ms()
                .unwrap_or(u32::MAX),
        );
        Ok(scan)
    }
}

impl crawler_robot::devices::Accelerometer for StampedHardware {
    fn read_acceleration(
        &mut self,
    ) -> Result<crawler_robot::devices::AccelSample, crawler_robot::devices::DeviceError> {
        self.robot.read_acceleration()
    }
}

/// The scan lines of `scans`, with the truth `truth` holds for each (by the sensor's
/// timestamps `device_ms`, in the same order), or without truth when there is no log.
pub fn lines_with_truth(
    scans: &[crawler_robot::sensing::RecordedScan],
    device_ms: &[u32],
    truth: Option<&crate::run::TruthLog>,
) -> anyhow::Result<Vec<crate::run::scan_log::ScanLine>> {
    scans
        .iter()
        .zip(device_ms.iter().chain(std::iter::repeat(&u32::MAX)))
        .map(|(scan, &ms)| {
            let mut line = crate::run::scan_log::ScanLine::new(scan);
            if let Some(log) = truth {
                line.truth = Some(log.scan(ms).with_context(|| {
                    format!(
                        "scan {} (sensor time {ms} ms) is not in the truth log: was it written by \
                         the server this run used?",
                        scan.index
                    )
                })?);
            }
            Ok(line)
        })
        .collect()
}
