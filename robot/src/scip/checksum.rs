//! The SCIP line checksum: the sum of the line's bytes, low 6 bits, plus 0x30.

/// The checksum character of `line` (without its line feed).
pub fn checksum(line: &[u8]) -> u8 {
    let sum = line.iter().fold(0_u32, |sum, &b| sum + u32::from(b));
    (sum & 0x3F) as u8 + 0x30
}

/// `line` followed by its checksum character.
pub fn with_checksum(line: &[u8]) -> Vec<u8> {
    let mut out = line.to_vec();
    out.push(checksum(line));
    out
}
