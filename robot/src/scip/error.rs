//! What can go wrong speaking SCIP 2.0.

/// A SCIP decoding or protocol failure; every variant says what and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScipError {
    /// A line's checksum does not match its bytes.
    #[error(
        "line {line} of the reply to {command}: checksum '{found}' but the line sums to '{expected}'"
    )]
    Checksum {
        command: String,
        line: usize,
        expected: char,
        found: char,
    },
    /// A byte outside the encoding's range 0x30..=0x6F.
    #[error("byte 0x{byte:02x} is not a SCIP character")]
    BadCharacter { byte: u8 },
    /// A value too large for its number of characters.
    #[error("{value} does not fit in {chars} SCIP characters")]
    ValueTooLarge { value: u32, chars: usize },
    /// The bytes are not the shape SCIP prescribes.
    #[error("malformed SCIP: {what}")]
    Malformed { what: String },
    /// The reply echoes another request than the one sent.
    #[error("sent {sent:?} but the reply echoes {echoed:?}")]
    UnexpectedEcho { sent: String, echoed: String },
    /// The device answered with an error status.
    #[error("{command}: status {code}: {meaning}")]
    Status {
        command: String,
        code: String,
        meaning: &'static str,
    },
    /// A scan has another number of values than the request asks for.
    #[error("{command}: {found} range values, {expected} expected")]
    WrongLength {
        command: String,
        expected: usize,
        found: usize,
    },
    /// A request that cannot be sent (bad tag, parameters out of range).
    #[error("invalid request: {what}")]
    InvalidRequest { what: String },
}
