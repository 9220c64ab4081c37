//! What kind of link stands between a device and its host, as `twin serve --link` names it,
//! with where each figure comes from.
//!
//! - `direct`: the bytes cross at once (loopback TCP or a pseudo-terminal as they are).
//! - `usb`: USB 2.0 full speed, as the URG-04LX's CDC-ACM port: a bulk endpoint is served
//!   once per 1 ms frame, at most 19 packets of 64 bytes per frame (USB 2.0 specification,
//!   sec. 5.8 and table 5-9).
//! - `bluetooth`: a Bluetooth serial adapter on each end, as the paper's robot (SENA
//!   Parani-SD100): the device's UART at `baud` (8N1: 10 bits a byte; the Parani-SD100 takes
//!   1200..230400 baud, its user guide, table 3-3), then the radio in baseband packets of at
//!   most 339 bytes (DH5, 5 slots of 625 us; DH3 183 bytes, 3 slots; DH1 27 bytes, 1 slot:
//!   Bluetooth Core Specification 2.0, Baseband, packet types), each followed by the other
//!   side's slot. A link that has been idle waits for its next poll, up to the Link
//!   Manager's default poll interval Tpoll of 40 slots (25 ms; Core Specification, LMP,
//!   quality of service); a
//!   packet is lost with probability `per` and sent again in the next slot pair (the
//!   baseband's ARQ, so bytes are late, never lost); and `dropout_s` long outages come on
//!   average every `dropout_every_s` (the radio out of range or drowned), during which
//!   nothing crosses. Morón et al. (2008, Electronics Letters 44(18)) model the serial port
//!   profile's delay the same way: segmentation into baseband packets plus their airtime.
//!
//! The figures are robot time: at `--speed 4` a 25 ms poll wait is 6.25 ms of wall time.

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

/// A link's kind and settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkModel {
    /// At once.
    Direct,
    /// USB 2.0 full speed.
    Usb,
    /// A Bluetooth serial adapter pair.
    Bluetooth(BluetoothLink),
}

/// A Bluetooth serial link's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BluetoothLink {
    /// The device side's UART, bit/s (8N1). Default 115200: the fastest standard rate both
    /// the URG-04LX's RS-232 (19.2k..750k) and the Parani-SD100 (up to 230.4k) take that
    /// the paper's MCUs' UARTs also reach; the paper does not say.
    pub baud: u32,
    /// Probability that a baseband packet is lost and sent again. Default 0.
    pub per: f64,
    /// Mean time between outages, s; 0: none, else at least 0.1. Default 0.
    pub dropout_every_s: f64,
    /// Length of an outage, s. Default 0.5.
    pub dropout_s: f64,
}

impl Default for BluetoothLink {
    fn default() -> Self {
        Self {
            baud: 115_200,
            per: 0.0,
            dropout_every_s: 0.0,
            dropout_s: 0.5,
        }
    }
}

/// Baseband slot, s.
pub const SLOT_S: f64 = 625e-6;
/// The Link Manager's default poll interval, slots.
pub const POLL_SLOTS: u32 = 40;
/// USB full-speed frame.
pub const USB_FRAME: Duration = Duration::from_millis(1);
/// Bytes a full-speed bulk endpoint moves in one frame: 19 packets of 64 bytes.
pub const USB_BYTES_PER_FRAME: usize = 19 * 64;

/// The baseband packets, (payload bytes, slots), smallest first.
pub const BASEBAND_PACKETS: [(usize, u32); 3] = [(27, 1), (183, 3), (339, 5)];

impl BluetoothLink {
    /// The time one byte takes on the UART (start bit, 8 data bits, stop bit).
    pub fn byte_time(&self) -> Duration {
        Duration::from_secs_f64(10.0 / f64::from(self.baud))
    }
}

impl fmt::Display for LinkModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Direct => f.write_str("direct"),
            Self::Usb => f.write_str("usb"),
            Self::Bluetooth(link) => {
                write!(f, "bluetooth:baud={},per={}", link.baud, link.per)?;
                if link.dropout_every_s > 0.0 {
                    write!(
                        f,
                        ",dropout_every_s={},dropout_s={}",
                        link.dropout_every_s, link.dropout_s
                    )?;
                }
                Ok(())
            }
        }
    }
}

/// `direct`, `usb`, or `bluetooth[:key=value,...]` with keys `baud`, `per`,
/// `dropout_every_s`, `dropout_s`.
impl FromStr for LinkModel {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let (kind, settings) = text.split_once(':').unwrap_or((text, ""));
        match kind {
            "direct" | "usb" if !settings.is_empty() => Err(format!(
                "the {kind} link has no settings (got {settings:?})"
            )),
            "direct" => Ok(Self::Direct),
            "usb" => Ok(Self::Usb),
            "bluetooth" => parse_bluetooth(settings).map(Self::Bluetooth),
            other => Err(format!(
                "unknown link {other:?}: expected direct, usb or bluetooth[:baud=B,per=P,\
                 dropout_every_s=S,dropout_s=S]"
            )),
        }
    }
}

fn parse_bluetooth(settings: &str) -> Result<BluetoothLink, String> {
    let mut link = BluetoothLink::default();
    for setting in settings.split(',').filter(|s| !s.is_empty()) {
        let (key, value) = setting
            .split_once('=')
            .ok_or_else(|| format!("bluetooth setting {setting:?}: expected key=value"))?;
        let number = |low: f64, high: f64| -> Result<f64, String> {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| (low..=high).contains(v))
                .ok_or_else(|| format!("bluetooth {key}={value}: a number in [{low}, {high}]"))
        };
        match key {
            "baud" => {
                link.baud = value
                    .parse::<u32>()
                    .ok()
                    .filter(|b| (1200..=921_600).contains(b))
                    .ok_or_else(|| {
                        format!("bluetooth baud={value}: a whole number in [1200, 921600]")
                    })?;
            }
            "per" => link.per = number(0.0, 0.9)?,
            "dropout_every_s" => {
                link.dropout_every_s = number(0.0, 3600.0)?;
                if link.dropout_every_s > 0.0 && link.dropout_every_s < 0.1 {
                    return Err(format!(
                        "bluetooth dropout_every_s={value}: 0 (none) or at least 0.1 s"
                    ));
                }
            }
            "dropout_s" => link.dropout_s = number(0.0, 10.0)?,
            other => {
                return Err(format!(
                    "unknown bluetooth setting {other:?}: expected baud, per, dropout_every_s \
                     or dropout_s"
                ));
            }
        }
    }
    Ok(link)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_parse_with_their_defaults_and_settings() {
        assert_eq!("direct".parse(), Ok(LinkModel::Direct));
        assert_eq!("usb".parse(), Ok(LinkModel::Usb));
        assert_eq!(
            "bluetooth".parse(),
            Ok(LinkModel::Bluetooth(BluetoothLink::default()))
        );
        let link: LinkModel = "bluetooth:baud=57600,per=0.05,dropout_every_s=20"
            .parse()
            .expect("a link");
        assert_eq!(
            link,
            LinkModel::Bluetooth(BluetoothLink {
                baud: 57_600,
                per: 0.05,
                dropout_every_s: 20.0,
                dropout_s: 0.5,
            })
        );
        assert_eq!(link.to_string().parse(), Ok(link), "{link}");
    }

    #[test]
    fn a_bad_link_says_what_is_wrong() {
        for (text, expected) in [
            ("serial", "unknown link"),
            ("usb:baud=9600", "no settings"),
            ("bluetooth:baud=100", "[1200, 921600]"),
            ("bluetooth:per=1.5", "[0, 0.9]"),
            ("bluetooth:speed=3", "unknown bluetooth setting"),
            ("bluetooth:baud", "key=value"),
            ("bluetooth:dropout_every_s=0.01", "at least 0.1 s"),
        ] {
            let err = text.parse::<LinkModel>().expect_err(text);
            assert!(err.contains(expected), "{text}: {err}");
        }
    }

    #[test]
    fn a_byte_at_115200_baud_takes_ten_bit_times() {
        let us = BluetoothLink::default().byte_time().as_secs_f64() * 1e6;
        assert!((us - 86.805).abs() < 0.01, "{us} us");
    }
}
