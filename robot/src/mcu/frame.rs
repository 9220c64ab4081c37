//! The frame: `$SEQ,FIELD[,FIELD...]*CRC` and a line feed, SEQ 0..=255 in decimal, CRC the
//! CRC-16 of the bytes between `$` and `*` in four upper-case hex digits.

use super::{McuError, crc16};

/// Longest frame accepted, bytes; a longer line is garbage.
pub const MAX_FRAME_BYTES: usize = 128;

/// A decoded frame: its sequence number and fields.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// The sequence number: chosen by the host, echoed by the MCU.
    pub seq: u8,
    /// The command or reply name, then its arguments.
    pub fields: Vec<String>,
}

impl Frame {
    /// The bytes of the frame, line feed included.
    pub fn encode(&self) -> Vec<u8> {
        let body = format!("{},{}", self.seq, self.fields.join(","));
        format!("${body}*{:04X}\n", crc16(body.as_bytes())).into_bytes()
    }

    /// Decodes one line (without its line feed; a trailing carriage return is allowed).
    pub fn decode(line: &[u8]) -> Result<Self, McuError> {
        let text = String::from_utf8_lossy(line);
        let text = text.trim_end_matches('\r');
        let malformed = |what| McuError::Malformed {
            frame: text.chars().take(MAX_FRAME_BYTES).collect(),
            what,
        };
        if line.len() > MAX_FRAME_BYTES {
            return Err(malformed("longer than 128 bytes"));
        }
        let body_and_crc = text
            .strip_prefix('$')
            .ok_or_else(|| malformed("no leading '$'"))?;
        let (body, crc_text) = body_and_crc
            .rsplit_once('*')
            .ok_or_else(|| malformed("no '*' before the CRC"))?;
        if crc_text.len() != 4 || !crc_text.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(malformed("the CRC is not four hex digits"));
        }
        let found = u16::from_str_radix(crc_text, 16).map_err(|_| malformed("bad CRC"))?;
        let expected = crc16(body.as_bytes());
        if found != expected {
            return Err(McuError::Crc {
                frame: text.to_owned(),
                expected,
                found,
            });
        }
        let mut fields = body.split(',');
        let seq = fields
            .next()
            .and_then(|s| s.parse::<u8>().ok())
            .ok_or_else(|| malformed("the sequence number is not 0..=255"))?;
        let fields: Vec<String> = fields.map(str::to_owned).collect();
        if fields.first().is_none_or(String::is_empty) {
            return Err(malformed("no command"));
        }
        Ok(Self { seq, fields })
    }
}

/// Cuts a byte stream into frame lines, dropping garbage: bytes before a `$`, and lines
/// longer than [`MAX_FRAME_BYTES`].
#[derive(Debug, Default)]
pub struct FrameReader {
    line: Vec<u8>,
    in_frame: bool,
    dropped: usize,
}

impl FrameReader {
    /// A reader with nothing received.
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds `bytes`; returns the complete frame lines among them (not yet decoded).
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Vec<u8>> {
        let mut lines = Vec::new();
        for &byte in bytes {
            match byte {
                b'$' => {
                    // A new frame starts; whatever was pending was cut off.
                    self.dropped += self.line.len();
                    self.line.clear();
                    self.line.push(byte);
                    self.in_frame = true;
                }
                b'\n' if self.in_frame => {
                    lines.push(std::mem::take(&mut self.line));
                    self.in_frame = false;
                }
                _ if self.in_frame => {
                    self.line.push(byte);
                    if self.line.len() > MAX_FRAME_BYTES {
                        self.dropped += self.line.len();
                        self.line.clear();
                        self.in_frame = false;
                    }
                }
                _ => self.dropped += 1,
            }
        }
        lines
    }

    /// Bytes dropped as garbage so far.
    pub fn dropped_bytes(&self) -> usize {
        self.dropped
    }
}
