//! The base and arm MCUs' side of the MCU protocol (`docs/mcu-protocol.md`): frames in,
//! replies out, a `NAK` for anything wrong, and the base's watchdog that stops the tracks
//! when no valid track command has come for [`WATCHDOG_MS`].

use crawler_robot::mcu::{Frame, FrameReader, McuError, Request, Response, WATCHDOG_MS};

use super::HardwareFault;

/// What the base MCU drives and reads (the twin's tracks, encoders and accelerometer).
pub trait BaseHardware {
    /// Sets the belt speeds, m/s.
    fn set_tracks_mps(&mut self, left_mps: f64, right_mps: f64);
    /// Belt travel since power-up, m.
    fn travel_m(&mut self) -> (f64, f64);
    /// The accelerometer's specific force, m/s², in its own frame; a fault is answered
    /// with `NAK FAULT`.
    fn specific_force_mps2(&mut self) -> Result<[f64; 3], HardwareFault>;
    /// The MCU's millisecond clock.
    fn time_ms(&mut self) -> u32;
}

/// What the arm MCU drives and reads (the twin's servos).
pub trait ArmHardware {
    /// Sets the three servo targets, rad; a fault (a target outside its limits) is
    /// answered with `NAK RANGE`.
    fn set_targets_rad(&mut self, targets: [f64; 3]) -> Result<(), HardwareFault>;
    /// The three servo angles, rad.
    fn angles_rad(&mut self) -> [f64; 3];
    /// The MCU's millisecond clock.
    fn time_ms(&mut self) -> u32;
}

/// Largest track speed the base accepts, mm/s.
const MAX_TRACK_MMPS: i32 = 2000;

/// Frame counters and the frame reader both MCUs share.
#[derive(Debug, Default)]
struct Framing {
    reader: FrameReader,
    ok: u32,
    bad: u32,
}

impl Framing {
    /// The decoded requests in `bytes` with their sequence numbers; corrupted frames are
    /// counted and get no reply (the host times out and asks again).
    fn requests(&mut self, bytes: &[u8]) -> Vec<(u8, Result<Request, McuError>)> {
        let mut out = Vec::new();
        for line in self.reader.push(bytes) {
            match Frame::decode(&line) {
                Ok(frame) => {
                    self.ok += 1;
                    out.push((frame.seq, Request::from_frame(&frame)));
                }
                Err(_) => self.bad += 1,
            }
        }
        out
    }
}

fn nak(code: &str, reason: impl Into<String>) -> Response {
    Response::Nak {
        code: code.into(),
        reason: reason.into(),
    }
}

/// The base MCU.
#[derive(Debug)]
pub struct BaseMcuDevice {
    framing: Framing,
    counts_per_m: f64,
    last_track_command_ms: Option<u32>,
    moving: bool,
    watchdog_stopped: bool,
}

impl BaseMcuDevice {
    /// A base MCU whose encoders give `counts_per_m` per metre of belt.
    pub fn new(counts_per_m: f64) -> Self {
        Self {
            framing: Framing::default(),
            counts_per_m,
            last_track_command_ms: None,
            moving: false,
            watchdog_stopped: false,
        }
    }

    /// Whether the watchdog has stopped the tracks since the last track command.
    pub fn watchdog_stopped(&self) -> bool {
        self.watchdog_stopped
    }

    /// Takes received bytes and returns the replies to the complete frames among them.
    pub fn receive(&mut self, bytes: &[u8], hw: &mut dyn BaseHardware) -> Vec<u8> {
        let mut out = Vec::new();
        for (seq, request) in self.framing.requests(bytes) {
            let reply = match request {
                Err(err) => nak("UNKNOWN", err.to_string()),
                Ok(request) => self.handle(request, hw),
            };
            out.extend(reply.to_frame(seq).encode());
        }
        out
    }

    /// The watchdog: stops the tracks if they run and no valid track command came within
    /// [`WATCHDOG_MS`]. Call it often (the twin's server does every step).
    pub fn tick(&mut self, hw: &mut dyn BaseHardware) {
        let now = hw.time_ms();
        if self.moving
            && self
                .last_track_command_ms
                .is_none_or(|t| now.wrapping_sub(t) > WATCHDOG_MS)
        {
            hw.set_tracks_mps(0.0, 0.0);
            self.moving = false;
            self.watchdog_stopped = true;
        }
    }

    fn handle(&mut self, request: Request, hw: &mut dyn BaseHardware) -> Response {
        match request {
            Request::SetTracks {
                left_mmps,
                right_mmps,
            } => {
                if left_mmps.abs() > MAX_TRACK_MMPS || right_mmps.abs() > MAX_TRACK_MMPS {
                    return nak(
                        "RANGE",
                        format!("tracks {left_mmps} {right_mmps} mm/s: at most {MAX_TRACK_MMPS}"),
                    );
                }
                hw.set_tracks_mps(
                    f64::from(left_mmps) / 1000.0,
                    f64::from(right_mmps) / 1000.0,
                );
                self.last_track_command_ms = Some(hw.time_ms());
                self.moving = left_mmps != 0 || right_mmps != 0;
                self.watchdog_stopped = false;
                Response::Ack
            }
            Request::ReadEncoders => {
                let (left, right) = hw.travel_m();
                // 32-bit counters wrap, as the MCU's do.
                let counts = |m: f64| ((m * self.counts_per_m).round() as i64) as i32;
                Response::Encoders {
                    left: counts(left),
                    right: counts(right),
                    ms: hw.time_ms(),
                }
            }
            Request::ReadAccel => match hw.specific_force_mps2() {
                Ok(force) => Response::Accel {
                    mmps2: force.map(|f| (f * 1000.0).round() as i32),
                    ms: hw.time_ms(),
                },
                Err(fault) => nak("FAULT", fault.to_string()),
            },
            Request::Status => Response::Status {
                watchdog_stopped: self.watchdog_stopped,
                frames_ok: self.framing.ok,
                frames_bad: self.framing.bad,
                ms: hw.time_ms(),
            },
            Request::SetServos { .. } | Request::ReadServos => {
                nak("UNKNOWN", "the base MCU has no servos")
            }
        }
    }
}

/// The arm MCU.
#[derive(Debug, Default)]
pub struct ArmMcuDevice {
    framing: Framing,
}

impl ArmMcuDevice {
    /// An arm MCU.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes received bytes and returns the replies to the complete frames among them.
    pub fn receive(&mut self, bytes: &[u8], hw: &mut dyn ArmHardware) -> Vec<u8> {
        let mut out = Vec::new();
        for (seq, request) in self.framing.requests(bytes) {
            let reply = match request {
                Err(err) => nak("UNKNOWN", err.to_string()),
                Ok(Request::SetServos { mdeg }) => {
                    match hw.set_targets_rad(mdeg.map(|v| (f64::from(v) / 1000.0).to_radians())) {
                        Ok(()) => Response::Ack,
                        Err(fault) => nak("RANGE", fault.to_string()),
                    }
                }
                Ok(Request::ReadServos) => Response::Servos {
                    mdeg: hw
                        .angles_rad()
                        .map(|a| (a.to_degrees() * 1000.0).round() as i32),
                    ms: hw.time_ms(),
                },
                Ok(Request::Status) => Response::Status {
                    watchdog_stopped: false,
                    frames_ok: self.framing.ok,
                    frames_bad: self.framing.bad,
                    ms: hw.time_ms(),
                },
                Ok(_) => nak("UNKNOWN", "the arm MCU drives no tracks"),
            };
            out.extend(reply.to_frame(seq).encode());
        }
        out
    }
}
