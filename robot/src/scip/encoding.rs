//! SCIP's character encoding of numbers: 6 bits per character, plus 0x30, most significant
//! character first (2 characters up to 4095, 3 up to 262143, 4 for timestamps).

use super::ScipError;

/// `value` in `chars` characters; an error if it does not fit.
pub fn encode_value(value: u32, chars: usize) -> Result<Vec<u8>, ScipError> {
    if !(1..=4).contains(&chars) || u64::from(value) >= 1_u64 << (6 * chars) {
        return Err(ScipError::ValueTooLarge { value, chars });
    }
    Ok((0..chars)
        .rev()
        .map(|i| ((value >> (6 * i)) & 0x3F) as u8 + 0x30)
        .collect())
}

/// The number `chars` encode; an error naming the first character outside 0x30..=0x6F.
pub fn decode_value(chars: &[u8]) -> Result<u32, ScipError> {
    if chars.is_empty() || chars.len() > 4 {
        return Err(ScipError::Malformed {
            what: format!("a {}-character value", chars.len()),
        });
    }
    chars.iter().try_fold(0_u32, |value, &c| {
        if (0x30..=0x6F).contains(&c) {
            Ok((value << 6) | u32::from(c - 0x30))
        } else {
            Err(ScipError::BadCharacter { byte: c })
        }
    })
}
