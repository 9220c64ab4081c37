//! SCIP 2.0, the protocol of Hokuyo's URG range finders: a pure codec (no IO) for requests,
//! replies, checksums, the 2-, 3- and 4-character encodings and multi-line data blocks, the
//! device side's encoders (for emulators), and the URG driver over a byte transport.
//!
//! Framing (Hokuyo C-42-03320B): a request is `CMD[params][;tag]` and a line feed; a reply
//! echoes the request, then a status line (2 characters and a checksum), then data lines
//! each with its checksum, and ends with an empty line.

mod checksum;
mod encoding;
mod error;
mod info;
mod reply;
mod request;
mod scan_data;
mod status;

pub use checksum::{checksum, with_checksum};
pub use encoding::{decode_value, encode_value};
pub use error::ScipError;
pub use info::{info_line, parse_info, sensor_geometry};
pub use reply::{Reply, ReplyReader};
pub use request::{Request, ScanRequest, valid_tag};
pub use scan_data::{ScanData, decode_scan, encode_scan_lines};
pub use status::status_meaning;

#[cfg(test)]
mod tests;
