//! Reading back a cloud written by `write_ply`.

use std::io::{self, BufReader, Read};

use nalgebra::Point3;

use super::ply_format::{RECORD_BYTES, invalid, read_header};
use super::{CloudPoint, PointCloud};

/// Largest number of points reserved up front, so a corrupt vertex count cannot make the
/// reader allocate gigabytes before it finds the body too short.
const MAX_RESERVED_POINTS: usize = 1 << 20;

/// Reads a cloud in the binary little-endian PLY layout that [`write_ply`] writes.
///
/// Errors are `InvalidData` with a message saying what is wrong: a header that does not
/// open with `ply` / `format binary_little_endian 1.0` / `element vertex N`, a property
/// other than `float x, y, z`, `uint scan_index`, `ushort step` (in that order), a body
/// shorter than `N` records (naming the record it ends in), bytes after the last record,
/// or a non-finite coordinate.
///
/// [`write_ply`]: super::write_ply
pub fn read_ply(reader: impl Read) -> io::Result<PointCloud> {
    let mut reader = BufReader::new(reader);
    let vertex_count = read_header(&mut reader)?;
    let mut cloud = PointCloud {
        points: Vec::with_capacity(vertex_count.min(MAX_RESERVED_POINTS)),
    };
    let mut record = [0_u8; RECORD_BYTES];
    for index in 0..vertex_count {
        let filled = read_full(&mut reader, &mut record)?;
        if filled < RECORD_BYTES {
            return Err(invalid(format!(
                "truncated body: the header declares {vertex_count} vertices of \
                 {RECORD_BYTES} bytes, the data ends {filled} bytes into vertex {index}"
            )));
        }
        let coordinate = |at: usize| {
            f32::from_le_bytes([record[at], record[at + 1], record[at + 2], record[at + 3]])
        };
        let (x, y, z) = (coordinate(0), coordinate(4), coordinate(8));
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(invalid(format!(
                "vertex {index} has a non-finite position ({x}, {y}, {z})"
            )));
        }
        cloud.push(CloudPoint {
            position_m: Point3::new(f64::from(x), f64::from(y), f64::from(z)),
            scan_index: u32::from_le_bytes([record[12], record[13], record[14], record[15]]),
            step: u16::from_le_bytes([record[16], record[17]]),
        });
    }
    let mut rest = [0_u8; 1];
    if read_full(&mut reader, &mut rest)? > 0 {
        return Err(invalid(format!(
            "data after the {vertex_count} declared vertices (is the vertex count wrong?)"
        )));
    }
    Ok(cloud)
}

/// Reads until `buffer` is full or the input ends; returns the bytes read.
fn read_full(reader: &mut impl Read, buffer: &mut [u8]) -> io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match reader.read(&mut buffer[filled..]) {
            Ok(0) => break,
            Ok(read) => filled += read,
            Err(err) if err.kind() == io::ErrorKind::Interrupted => {}
            Err(err) => return Err(err),
        }
    }
    Ok(filled)
}
