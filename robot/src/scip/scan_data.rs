//! The data block of a scan reply (GD, GS, MD, MS): a timestamp line (4 characters), then
//! the values, 2 or 3 characters each, in lines of 64 characters, each with its checksum.

use super::{Reply, ScanRequest, ScipError, decode_value, encode_value, with_checksum};

/// Characters per data line before its checksum.
const LINE_CHARS: usize = 64;

/// One decoded scan.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScanData {
    /// The sensor's 24-bit millisecond counter at step 0.
    pub timestamp_ms: u32,
    /// The values: distances in mm, or error codes below DMIN.
    pub values: Vec<u32>,
}

/// Decodes the scan in `reply` to `request`: every line's checksum checked, the value count
/// checked against the request. Never returns part of a scan.
pub fn decode_scan(reply: &Reply, request: &ScanRequest) -> Result<ScanData, ScipError> {
    let data = reply.data()?;
    let Some((stamp, rest)) = data.split_first() else {
        return Err(ScipError::Malformed {
            what: format!("the reply to {} has no timestamp line", reply.echo),
        });
    };
    if stamp.len() != 4 {
        return Err(ScipError::Malformed {
            what: format!(
                "timestamp line {:?} of the reply to {}",
                String::from_utf8_lossy(stamp),
                reply.echo
            ),
        });
    }
    let timestamp_ms = decode_value(stamp)?;
    let chars = request.chars_per_value();
    let joined: Vec<u8> = rest.iter().flat_map(|line| line.iter().copied()).collect();
    if !joined.len().is_multiple_of(chars) {
        return Err(ScipError::WrongLength {
            command: reply.echo.clone(),
            expected: request.value_count(),
            found: joined.len() / chars,
        });
    }
    let values = joined
        .chunks(chars)
        .map(decode_value)
        .collect::<Result<Vec<_>, _>>()?;
    if values.len() != request.value_count() {
        return Err(ScipError::WrongLength {
            command: reply.echo.clone(),
            expected: request.value_count(),
            found: values.len(),
        });
    }
    Ok(ScanData {
        timestamp_ms,
        values,
    })
}

/// The data lines of a scan (the device side): the timestamp line, then the values in
/// `chars` characters each (values too large are clipped to the largest), 64 to a line,
/// every line with its checksum.
pub fn encode_scan_lines(timestamp_ms: u32, values: &[u32], chars: usize) -> Vec<Vec<u8>> {
    let max = (1_u32 << (6 * chars.clamp(1, 4))) - 1;
    let stamp = encode_value(timestamp_ms & 0xFF_FFFF, 4).unwrap_or_default();
    let encoded: Vec<u8> = values
        .iter()
        .flat_map(|&v| encode_value(v.min(max), chars).unwrap_or_default())
        .collect();
    std::iter::once(with_checksum(&stamp))
        .chain(encoded.chunks(LINE_CHARS).map(with_checksum))
        .collect()
}
