//! A URG-04LX's side of SCIP 2.0, as the reference describes the real device: the
//! information commands, the laser, time-adjust mode, single and continuous scans, and an
//! echo with an error status for anything else, never silence.

use crawler_robot::devices::ScanGeometry;
use crawler_robot::scip::{
    ScanRequest, checksum, encode_scan_lines, encode_value, info_line, valid_tag, with_checksum,
};

use super::HardwareFault;

/// Where the device's scans and clock come from (the twin's emulated URG-04LX).
pub trait ScanSource {
    /// The device's millisecond counter now.
    fn time_ms(&mut self) -> u32;
    /// One scan: the counter at step 0 and one raw value (mm, or an error code) per
    /// measurable step, `first_step..=last_step`; a fault is answered with status `0L`.
    fn scan(&mut self) -> Result<(u32, Vec<u16>), HardwareFault>;
    /// Restarts the counter from 0 (`RS` resets the timer).
    fn reset_time(&mut self);
}

/// A continuous scan request being served.
#[derive(Debug, Clone)]
struct Stream {
    request: ScanRequest,
    base: String,
    tag: Option<String>,
    remaining: u8,
    forever: bool,
    skip: u8,
}

/// The device's protocol state.
#[derive(Debug, Clone)]
pub struct UrgDevice {
    geometry: ScanGeometry,
    scip2: bool,
    laser_on: bool,
    time_adjust: bool,
    stream: Option<Stream>,
}

impl UrgDevice {
    /// A device of `geometry`, powered up: SCIP 2.0, laser off.
    pub fn new(geometry: ScanGeometry) -> Self {
        Self {
            geometry,
            scip2: true,
            laser_on: false,
            time_adjust: false,
            stream: None,
        }
    }

    /// A device still speaking SCIP 1.1 (answers only `SCIP2.0` until switched).
    pub fn in_scip_1_1(geometry: ScanGeometry) -> Self {
        Self {
            scip2: false,
            ..Self::new(geometry)
        }
    }

    /// Whether a continuous scan is being served.
    pub fn streaming(&self) -> bool {
        self.stream.is_some()
    }

    /// The reply to one request line (without its line end; an empty line gets nothing).
    pub fn handle_line(&mut self, line: &[u8], source: &mut dyn ScanSource) -> Vec<u8> {
        let text = String::from_utf8_lossy(line).into_owned();
        if text.is_empty() {
            return Vec::new();
        }
        let (command, tag) = match text.split_once(';') {
            Some((command, tag)) => (command.to_owned(), Some(tag.to_owned())),
            None => (text.clone(), None),
        };
        if !self.scip2 {
            return if command == "SCIP2.0" {
                self.scip2 = true;
                reply_single(&text, b'0')
            } else {
                // SCIP 1.1 answers what it does not know with an `E`-class status.
                reply_single(&text, b'E')
            };
        }
        if let Some(tag) = &tag {
            if tag.len() > 16 {
                return status_reply(&text, "0G");
            }
            if !valid_tag(tag) {
                return status_reply(&text, "0H");
            }
        }
        if self.time_adjust && !command.starts_with("TM") {
            return status_reply(&text, "0E");
        }
        let head = command.get(..2).unwrap_or(&command).to_owned();
        match head.as_str() {
            "SC" if command == "SCIP2.0" => status_reply(&text, "0E"),
            "VV" if command == "VV" => self.version(&text),
            "PP" if command == "PP" => self.parameters(&text),
            "II" if command == "II" => self.state(&text, source),
            "BM" if command == "BM" => {
                let code = if self.laser_on { "02" } else { "00" };
                self.laser_on = true;
                status_reply(&text, code)
            }
            "QT" if command == "QT" => {
                self.laser_on = false;
                self.stream = None;
                status_reply(&text, "00")
            }
            "RS" if command == "RS" => {
                *self = Self::new(self.geometry);
                source.reset_time();
                status_reply(&text, "00")
            }
            "TM" => self.time(&text, &command, source),
            "GD" | "GS" => self.single_scan(&text, &command, source),
            "MD" | "MS" => self.start_stream(&text, &command, tag),
            _ => status_reply(&text, "0E"),
        }
    }

    /// The next frame of a continuous scan, if one is being served (one call per scan
    /// period; skipped scans give `None` for their period).
    pub fn stream_frame(&mut self, source: &mut dyn ScanSource) -> Option<Vec<u8>> {
        let mut stream = self.stream.take()?;
        let scan = source.scan();
        for _ in 0..stream.skip {
            let _ = source.scan();
        }
        if !stream.forever {
            stream.remaining = stream.remaining.saturating_sub(1);
        }
        let mut echo = format!("{}{:02}", stream.base, stream.remaining);
        if let Some(tag) = &stream.tag {
            echo = format!("{echo};{tag}");
        }
        let frame = match scan {
            Ok((stamp, values)) => {
                scan_reply(&echo, "99", stamp, &values, &stream.request, &self.geometry)
            }
            Err(_) => status_reply(&echo, "0L"),
        };
        if stream.forever || stream.remaining > 0 {
            self.stream = Some(stream);
        }
        Some(frame)
    }

    fn version(&self, echo: &str) -> Vec<u8> {
        info_reply(
            echo,
            &[
                ("VEND", "Hokuyo Automatic Co.,Ltd."),
                ("PROD", "SOKUIKI Sensor URG-04LX"),
                ("FIRM", "3.4.03(17/Dec./2012)"),
                ("PROT", "SCIP 2.0"),
                ("SERI", "H0000001 (crawler-twin)"),
            ],
        )
    }

    fn parameters(&self, echo: &str) -> Vec<u8> {
        let g = &self.geometry;
        let rpm = (60.0 / g.scan_period.as_secs_f64()).round() as u32;
        info_reply(
            echo,
            &[
                ("MODL", "URG-04LX(Hokuyo Automatic Co.,Ltd.)"),
                ("DMIN", &g.min_range_mm.to_string()),
                ("DMAX", &g.max_range_mm.to_string()),
                ("ARES", &g.steps_per_turn.to_string()),
                ("AMIN", &g.first_step.to_string()),
                ("AMAX", &g.last_step.to_string()),
                ("AFRT", &g.front_step.to_string()),
                ("SCAN", &rpm.to_string()),
            ],
        )
    }

    fn state(&self, echo: &str, source: &mut dyn ScanSource) -> Vec<u8> {
        let time = String::from_utf8_lossy(
            &encode_value(source.time_ms() & 0xFF_FFFF, 4).unwrap_or_default(),
        )
        .into_owned();
        info_reply(
            echo,
            &[
                ("MODL", "URG-04LX"),
                ("LASR", if self.laser_on { "ON" } else { "OFF" }),
                ("SCSP", "Initial(600[rpm])"),
                ("MESM", "Measuring by Normal Mode"),
                ("SBPS", "USB only"),
                ("TIME", &time),
                ("STAT", "Stable 000 no error."),
            ],
        )
    }

    fn time(&mut self, echo: &str, command: &str, source: &mut dyn ScanSource) -> Vec<u8> {
        match (command, self.time_adjust) {
            ("TM0", false) => {
                self.time_adjust = true;
                status_reply(echo, "00")
            }
            ("TM0", true) => status_reply(echo, "02"),
            ("TM1", true) => {
                let stamp = encode_value(source.time_ms() & 0xFF_FFFF, 4).unwrap_or_default();
                let mut out = status_lines(echo, "00");
                out.extend(with_checksum(&stamp));
                out.push(b'\n');
                out.push(b'\n');
                out
            }
            ("TM1", false) => status_reply(echo, "04"),
            ("TM2", true) => {
                self.time_adjust = false;
                status_reply(echo, "00")
            }
            ("TM2", false) => status_reply(echo, "03"),
            _ => status_reply(echo, "01"),
        }
    }

    fn single_scan(&mut self, echo: &str, command: &str, source: &mut dyn ScanSource) -> Vec<u8> {
        let request = match parse_scan(command, &self.geometry, false) {
            Ok(request) => request,
            Err(code) => return status_reply(echo, code),
        };
        if !self.laser_on {
            return status_reply(echo, "10");
        }
        match source.scan() {
            Ok((stamp, values)) => scan_reply(echo, "00", stamp, &values, &request, &self.geometry),
            Err(_) => status_reply(echo, "0L"),
        }
    }

    fn start_stream(&mut self, echo: &str, command: &str, tag: Option<String>) -> Vec<u8> {
        let request = match parse_scan(command, &self.geometry, true) {
            Ok(request) => request,
            Err(code) => return status_reply(echo, code),
        };
        let (skip, scans) = request.continuous.unwrap_or((0, 0));
        self.laser_on = true;
        self.stream = Some(Stream {
            request,
            base: command[..command.len() - 2].to_owned(),
            tag,
            remaining: scans,
            forever: scans == 0,
            skip,
        });
        status_reply(echo, "00")
    }
}

/// The scan request `command` states, or the status code for what is wrong with it.
fn parse_scan(
    command: &str,
    geometry: &ScanGeometry,
    continuous: bool,
) -> Result<ScanRequest, &'static str> {
    let digits = |range: std::ops::Range<usize>, code: &'static str| -> Result<u32, &'static str> {
        command
            .get(range)
            .filter(|s| s.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|s| s.parse().ok())
            .ok_or(code)
    };
    let expected_len = if continuous { 15 } else { 12 };
    if command.len() != expected_len {
        return Err(if command.len() < expected_len {
            "01"
        } else {
            "0F"
        });
    }
    let start = digits(2..6, "01")?;
    let end = digits(6..10, "02")?;
    let cluster = digits(10..12, "03")?;
    if end > u32::from(geometry.last_step) || start < u32::from(geometry.first_step) {
        return Err("04");
    }
    if end < start {
        return Err("05");
    }
    let continuous = if continuous {
        Some((digits(12..13, "06")? as u8, digits(13..15, "07")? as u8))
    } else {
        None
    };
    Ok(ScanRequest {
        start_step: start as u16,
        end_step: end as u16,
        cluster: cluster as u8,
        three_char: command.as_bytes()[1] == b'D',
        continuous,
    })
}

/// The reply carrying one scan: every value of the requested steps (each cluster's
/// minimum non-error value, or its first error code).
fn scan_reply(
    echo: &str,
    status: &str,
    stamp: u32,
    values: &[u16],
    request: &ScanRequest,
    geometry: &ScanGeometry,
) -> Vec<u8> {
    let offset = usize::from(request.start_step - geometry.first_step);
    let steps = usize::from(request.end_step - request.start_step) + 1;
    let requested = values.get(offset..offset + steps).unwrap_or(&[]);
    let min_valid = u32::from(geometry.min_range_mm);
    let clustered: Vec<u32> = requested
        .chunks(usize::from(request.cluster.max(1)))
        .map(|cluster| {
            cluster
                .iter()
                .map(|&v| u32::from(v))
                .filter(|&v| v >= min_valid)
                .min()
                .unwrap_or_else(|| cluster.first().map_or(0, |&v| u32::from(v)))
        })
        .collect();
    let mut out = status_lines(echo, status);
    for line in encode_scan_lines(stamp, &clustered, request.chars_per_value()) {
        out.extend(line);
        out.push(b'\n');
    }
    out.push(b'\n');
    out
}

fn info_reply(echo: &str, pairs: &[(&str, &str)]) -> Vec<u8> {
    let mut out = status_lines(echo, "00");
    for (key, value) in pairs {
        out.extend(info_line(key, value));
        out.push(b'\n');
    }
    out.push(b'\n');
    out
}

/// The echo and the status line (code and checksum).
fn status_lines(echo: &str, code: &str) -> Vec<u8> {
    let mut out = echo.as_bytes().to_vec();
    out.push(b'\n');
    out.extend(code.as_bytes());
    out.push(checksum(code.as_bytes()));
    out.push(b'\n');
    out
}

/// A reply of the echo and a status only.
fn status_reply(echo: &str, code: &str) -> Vec<u8> {
    let mut out = status_lines(echo, code);
    out.push(b'\n');
    out
}

/// A reply with a single-character status and no checksum (`SCIP2.0`, SCIP 1.1).
fn reply_single(echo: &str, status: u8) -> Vec<u8> {
    let mut out = echo.as_bytes().to_vec();
    out.extend([b'\n', status, b'\n', b'\n']);
    out
}
