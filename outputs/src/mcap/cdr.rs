//! OMG CDR, the wire encoding of ROS 2 messages: little-endian, each primitive aligned to
//! its own size (at most 8) counted from the end of the 4-byte encapsulation header,
//! strings as a length with their NUL, sequences as a count then their elements.

/// The encapsulation header of plain little-endian CDR (XCDR1, `CDR_LE`).
const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Builds one CDR-encoded message.
#[derive(Debug, Clone)]
pub struct CdrWriter {
    bytes: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty message: the encapsulation header only.
    pub fn new() -> Self {
        Self {
            bytes: CDR_LE_HEADER.to_vec(),
        }
    }

    /// The encoded message.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }

    fn align(&mut self, size: usize) {
        let offset = self.bytes.len() - CDR_LE_HEADER.len();
        let padding = (size - offset % size) % size;
        self.bytes.resize(self.bytes.len() + padding, 0);
    }

    /// A `uint8`.
    pub fn u8(&mut self, value: u8) {
        self.bytes.push(value);
    }

    /// A `bool`, one byte.
    pub fn bool(&mut self, value: bool) {
        self.bytes.push(u8::from(value));
    }

    /// A `uint32`.
    pub fn u32(&mut self, value: u32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, value: i32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `float32`.
    pub fn f32(&mut self, value: f32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, value: f64) {
        self.align(8);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `string`: its byte length with the NUL, the bytes, the NUL.
    pub fn string(&mut self, value: &str) {
        self.sequence_len(value.len() + 1);
        self.bytes.extend_from_slice(value.as_bytes());
        self.bytes.push(0);
    }

    /// The element count that starts a sequence (`T[]`).
    pub fn sequence_len(&mut self, len: usize) {
        self.u32(u32::try_from(len).unwrap_or(u32::MAX));
    }

    /// A `float32[]`.
    pub fn f32_sequence(&mut self, values: &[f32]) {
        self.sequence_len(values.len());
        for &value in values {
            self.f32(value);
        }
    }

    /// A `float64[]`.
    pub fn f64_sequence(&mut self, values: &[f64]) {
        self.sequence_len(values.len());
        for &value in values {
            self.f64(value);
        }
    }

    /// A `uint8[]` (no alignment inside).
    pub fn byte_sequence(&mut self, values: &[u8]) {
        self.sequence_len(values.len());
        self.bytes.extend_from_slice(values);
    }

    /// A `float64[N]` (no count on the wire).
    pub fn f64_array(&mut self, values: &[f64]) {
        for &value in values {
            self.f64(value);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_are_aligned_after_the_header() {
        let mut cdr = CdrWriter::new();
        cdr.u8(7);
        cdr.u32(1);
        cdr.u8(9);
        cdr.f64(1.5);
        let bytes = cdr.into_bytes();
        assert_eq!(&bytes[..4], &CDR_LE_HEADER);
        assert_eq!(bytes[4], 7);
        // u32 at offset 4 of the body (3 bytes of padding), u8 at 8, f64 at 16.
        assert_eq!(&bytes[8..12], &1u32.to_le_bytes());
        assert_eq!(bytes[12], 9);
        assert_eq!(&bytes[20..28], &1.5f64.to_le_bytes());
        assert_eq!(bytes.len(), 28);
    }

    #[test]
    fn a_string_carries_its_nul_in_its_length() {
        let mut cdr = CdrWriter::new();
        cdr.string("map");
        assert_eq!(cdr.into_bytes()[4..], [4, 0, 0, 0, b'm', b'a', b'p', 0]);
    }
}
