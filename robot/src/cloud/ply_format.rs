//! The PLY layout this crate writes and reads: the header text and the vertex record.
//!
//! ```text
//! ply
//! format binary_little_endian 1.0
//! comment crawler-twin point cloud: map frame, metres
//! element vertex N
//! property float x
//! property float y
//! property float z
//! property uint scan_index
//! property ushort step
//! end_header
//! ```
//!
//! followed by `N` records of 18 bytes: x, y, z as little-endian `f32` (m), the scan
//! index as `u32` and the step as `u16`.

use std::io::{self, BufRead, Read};

/// Bytes of one vertex record: 3 x f32, u32, u16.
pub(super) const RECORD_BYTES: usize = 3 * 4 + 4 + 2;

/// Longest header the reader accepts, bytes; a longer one is not a file of ours.
const MAX_HEADER_BYTES: u64 = 64 * 1024;

/// The vertex properties, in order: the type as written, its PLY synonym, the name.
const VERTEX_PROPERTIES: [(&str, &str, &str); 5] = [
    ("float", "float32", "x"),
    ("float", "float32", "y"),
    ("float", "float32", "z"),
    ("uint", "uint32", "scan_index"),
    ("ushort", "uint16", "step"),
];

/// The header of a cloud of `vertex_count` points, up to and including `end_header\n`.
pub(super) fn header_text(vertex_count: usize) -> String {
    let mut text = String::from(
        "ply\nformat binary_little_endian 1.0\ncomment crawler-twin point cloud: map frame, metres\n",
    );
    text.push_str(&format!("element vertex {vertex_count}\n"));
    for (kind, _, name) in VERTEX_PROPERTIES {
        text.push_str(&format!("property {kind} {name}\n"));
    }
    text.push_str("end_header\n");
    text
}

/// An `InvalidData` error with `message`, prefixed so the reader knows it is the PLY input.
pub(super) fn invalid(message: impl std::fmt::Display) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, format!("PLY: {message}"))
}

/// Where the header parser is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    Magic,
    Format,
    Element,
    /// The next vertex property, by index into `VERTEX_PROPERTIES`.
    Property(usize),
    EndHeader,
}

/// Reads the header up to and including `end_header` and returns the vertex count.
///
/// Accepts only the layout of [`header_text`] (comments and `obj_info` lines may appear
/// anywhere after the first line, and `float32`/`uint32`/`uint16` are accepted for
/// `float`/`uint`/`ushort`); anything else is an `InvalidData` error naming the line.
pub(super) fn read_header(reader: &mut impl BufRead) -> io::Result<usize> {
    let mut expect = Expect::Magic;
    let mut vertex_count = 0_usize;
    let mut consumed = 0_u64;
    let mut line_number = 0_usize;
    let mut raw = Vec::new();
    loop {
        raw.clear();
        let read = (&mut *reader)
            .take(MAX_HEADER_BYTES - consumed)
            .read_until(b'\n', &mut raw)?;
        consumed += read as u64;
        line_number += 1;
        if read == 0 {
            return Err(invalid(format!(
                "the header ends at line {line_number} without 'end_header'"
            )));
        }
        if raw.last() != Some(&b'\n') {
            return Err(if consumed >= MAX_HEADER_BYTES {
                invalid(format!(
                    "no 'end_header' in the first {MAX_HEADER_BYTES} bytes"
                ))
            } else {
                invalid(format!(
                    "the header ends at line {line_number} without 'end_header'"
                ))
            });
        }
        let line = std::str::from_utf8(&raw)
            .map_err(|_| invalid(format!("header line {line_number} is not text")))?
            .trim_end_matches(['\n', '\r']);
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        if expect != Expect::Magic && matches!(words.first(), Some(&"comment" | &"obj_info")) {
            continue;
        }
        expect = match expect {
            Expect::Magic if line == "ply" => Expect::Format,
            Expect::Magic => {
                return Err(invalid(format!(
                    "not a PLY file: the first line is '{line}', expected 'ply'"
                )));
            }
            Expect::Format if words == ["format", "binary_little_endian", "1.0"] => Expect::Element,
            Expect::Format => {
                return Err(invalid(format!(
                    "line {line_number} is '{line}', expected 'format binary_little_endian 1.0' \
                     (the only format this reader takes)"
                )));
            }
            Expect::Element => {
                vertex_count = parse_vertex_element(&words, line, line_number)?;
                Expect::Property(0)
            }
            Expect::Property(index) => {
                let (kind, synonym, name) = VERTEX_PROPERTIES[index];
                let matches = words.len() == 3
                    && words[0] == "property"
                    && (words[1] == kind || words[1] == synonym)
                    && words[2] == name;
                if !matches {
                    return Err(invalid(format!(
                        "line {line_number} is '{line}', expected 'property {kind} {name}' \
                         (vertex property {} of {})",
                        index + 1,
                        VERTEX_PROPERTIES.len()
                    )));
                }
                if index + 1 < VERTEX_PROPERTIES.len() {
                    Expect::Property(index + 1)
                } else {
                    Expect::EndHeader
                }
            }
            Expect::EndHeader if line == "end_header" => return Ok(vertex_count),
            Expect::EndHeader => {
                return Err(invalid(format!(
                    "line {line_number} is '{line}', expected 'end_header' (only the vertex \
                     element with x, y, z, scan_index, step is read)"
                )));
            }
        };
    }
}

/// The vertex count of an `element vertex N` line.
fn parse_vertex_element(words: &[&str], line: &str, line_number: usize) -> io::Result<usize> {
    match words {
        ["element", "vertex", count] => count.parse().map_err(|_| {
            invalid(format!(
                "line {line_number} is '{line}': the vertex count '{count}' is not a \
                 non-negative integer"
            ))
        }),
        _ => Err(invalid(format!(
            "line {line_number} is '{line}', expected 'element vertex N'"
        ))),
    }
}
