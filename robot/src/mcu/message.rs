//! The messages: what the host asks and what the MCUs answer, in integer units (mm/s,
//! encoder counts, mm/s², millidegrees, the MCU's millisecond clock).

use super::{Frame, McuError};

/// A host request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    /// Base: set the track belt speeds, mm/s (-2000..=2000). Also feeds the watchdog.
    SetTracks { left_mmps: i32, right_mmps: i32 },
    /// Base: read the encoder counts.
    ReadEncoders,
    /// Base: read the accelerometer.
    ReadAccel,
    /// Arm: set the three servo angles (shoulder, elbow, wrist), millidegrees.
    SetServos { mdeg: [i32; 3] },
    /// Arm: read the three servo angles.
    ReadServos,
    /// Either: read the status.
    Status,
}

/// An MCU reply.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Response {
    /// Done.
    Ack,
    /// Refused: a code (`RANGE`, `ARGS`, `UNKNOWN`, `FAULT`) and a reason.
    Nak { code: String, reason: String },
    /// Encoder counts (wrapping 32-bit) of the left and right tracks at `ms`.
    Encoders { left: i32, right: i32, ms: u32 },
    /// Specific force in the sensor frame, mm/s², at `ms`.
    Accel { mmps2: [i32; 3], ms: u32 },
    /// Servo angles, millidegrees, at `ms`.
    Servos { mdeg: [i32; 3], ms: u32 },
    /// Status: whether the watchdog has stopped the tracks, frames taken and refused.
    Status {
        watchdog_stopped: bool,
        frames_ok: u32,
        frames_bad: u32,
        ms: u32,
    },
}

impl Request {
    /// The frame of this request with sequence number `seq`.
    pub fn to_frame(&self, seq: u8) -> Frame {
        let fields = match *self {
            Self::SetTracks {
                left_mmps,
                right_mmps,
            } => vec!["TRK".into(), left_mmps.to_string(), right_mmps.to_string()],
            Self::ReadEncoders => vec!["ENC".into()],
            Self::ReadAccel => vec!["ACC".into()],
            Self::SetServos { mdeg } => {
                let mut f = vec!["SRV".to_owned()];
                f.extend(mdeg.iter().map(ToString::to_string));
                f
            }
            Self::ReadServos => vec!["ANG".into()],
            Self::Status => vec!["STA".into()],
        };
        Frame { seq, fields }
    }

    /// The request a frame carries.
    pub fn from_frame(frame: &Frame) -> Result<Self, McuError> {
        let name = frame.fields.first().map(String::as_str).unwrap_or("");
        let args = &frame.fields[1.min(frame.fields.len())..];
        Ok(match (name, args.len()) {
            ("TRK", 2) => {
                let [l, r] = ints(frame, args)?;
                Self::SetTracks {
                    left_mmps: l,
                    right_mmps: r,
                }
            }
            ("ENC", 0) => Self::ReadEncoders,
            ("ACC", 0) => Self::ReadAccel,
            ("SRV", 3) => Self::SetServos {
                mdeg: ints(frame, args)?,
            },
            ("ANG", 0) => Self::ReadServos,
            ("STA", 0) => Self::Status,
            _ => {
                return Err(unknown(
                    frame,
                    format!("no request {name} with {} arguments", args.len()),
                ));
            }
        })
    }
}

impl Response {
    /// The frame of this reply to request `seq`.
    pub fn to_frame(&self, seq: u8) -> Frame {
        let fields: Vec<String> = match self {
            Self::Ack => vec!["ACK".into()],
            Self::Nak { code, reason } => {
                // Commas and stars would break the frame: the reason is made safe.
                let reason: String = reason
                    .chars()
                    .map(|c| {
                        if matches!(c, ',' | '*' | '$' | '\n' | '\r') {
                            ' '
                        } else {
                            c
                        }
                    })
                    .take(64)
                    .collect();
                vec!["NAK".into(), code.clone(), reason]
            }
            Self::Encoders { left, right, ms } => {
                vec![
                    "ENC".into(),
                    left.to_string(),
                    right.to_string(),
                    ms.to_string(),
                ]
            }
            Self::Accel { mmps2, ms } => {
                let mut f = vec!["ACC".to_owned()];
                f.extend(mmps2.iter().map(ToString::to_string));
                f.push(ms.to_string());
                f
            }
            Self::Servos { mdeg, ms } => {
                let mut f = vec!["ANG".to_owned()];
                f.extend(mdeg.iter().map(ToString::to_string));
                f.push(ms.to_string());
                f
            }
            Self::Status {
                watchdog_stopped,
                frames_ok,
                frames_bad,
                ms,
            } => vec![
                "STA".into(),
                u8::from(*watchdog_stopped).to_string(),
                frames_ok.to_string(),
                frames_bad.to_string(),
                ms.to_string(),
            ],
        };
        Frame { seq, fields }
    }

    /// The reply a frame carries.
    pub fn from_frame(frame: &Frame) -> Result<Self, McuError> {
        let name = frame.fields.first().map(String::as_str).unwrap_or("");
        let args = &frame.fields[1.min(frame.fields.len())..];
        Ok(match (name, args.len()) {
            ("ACK", 0) => Self::Ack,
            ("NAK", 2) => Self::Nak {
                code: args[0].clone(),
                reason: args[1].clone(),
            },
            ("ENC", 3) => {
                let [left, right] = ints(frame, &args[..2])?;
                Self::Encoders {
                    left,
                    right,
                    ms: uint(frame, &args[2])?,
                }
            }
            ("ACC", 4) => Self::Accel {
                mmps2: ints(frame, &args[..3])?,
                ms: uint(frame, &args[3])?,
            },
            ("ANG", 4) => Self::Servos {
                mdeg: ints(frame, &args[..3])?,
                ms: uint(frame, &args[3])?,
            },
            ("STA", 4) => Self::Status {
                watchdog_stopped: match args[0].as_str() {
                    "0" => false,
                    "1" => true,
                    other => return Err(unknown(frame, format!("watchdog flag {other}"))),
                },
                frames_ok: uint(frame, &args[1])?,
                frames_bad: uint(frame, &args[2])?,
                ms: uint(frame, &args[3])?,
            },
            _ => {
                return Err(unknown(
                    frame,
                    format!("no reply {name} with {} arguments", args.len()),
                ));
            }
        })
    }
}

fn unknown(frame: &Frame, what: String) -> McuError {
    McuError::Unknown {
        frame: frame.fields.join(","),
        what,
    }
}

fn ints<const N: usize>(frame: &Frame, args: &[String]) -> Result<[i32; N], McuError> {
    let mut out = [0; N];
    for (slot, text) in out.iter_mut().zip(args) {
        *slot = text
            .parse()
            .map_err(|_| unknown(frame, format!("{text:?} is not an integer")))?;
    }
    Ok(out)
}

fn uint(frame: &Frame, text: &str) -> Result<u32, McuError> {
    text.parse()
        .map_err(|_| unknown(frame, format!("{text:?} is not a count")))
}
