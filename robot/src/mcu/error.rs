//! What can go wrong decoding an MCU frame.

/// An MCU frame or message that fails its checks; each says what.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum McuError {
    /// The CRC does not match the frame's bytes.
    #[error("frame {frame:?}: CRC {found:04X}, the bytes give {expected:04X}")]
    Crc {
        frame: String,
        expected: u16,
        found: u16,
    },
    /// Not the shape `$SEQ,CMD[,ARG...]*CRC`.
    #[error("malformed frame {frame:?}: {what}")]
    Malformed { frame: String, what: &'static str },
    /// A well-formed frame with a command or arguments the protocol does not have.
    #[error("unknown message {frame:?}: {what}")]
    Unknown { frame: String, what: String },
}
