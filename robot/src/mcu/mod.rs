//! The protocol of the robot's two microcontrollers (the base MCU: tracks, encoders,
//! accelerometer; the arm MCU: three servos), designed for this project and specified in
//! `docs/mcu-protocol.md`: ASCII lines `$SEQ,CMD[,ARG...]*CRC` with a CRC-16 over
//! everything between `$` and `*`, a sequence number echoed in each reply, and an
//! acknowledgement or a typed refusal for every request. A pure codec, no IO.

mod crc;
mod error;
mod frame;
mod message;

pub use crc::crc16;
pub use error::McuError;
pub use frame::{Frame, FrameReader, MAX_FRAME_BYTES};
pub use message::{Request, Response};

/// How long the base MCU keeps the tracks running without a valid `TRK`, ms: the links are
/// Bluetooth serial and drop.
pub const WATCHDOG_MS: u32 = 500;

#[cfg(test)]
mod tests;
