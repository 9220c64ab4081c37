//! SCIP 2.0 requests: a command with its parameters and an optional tag, and the scan
//! requests GD, GS, MD and MS.

use super::ScipError;

/// A request line: `CMD[params][;tag]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// The command and its parameters, e.g. `GD0044072501`.
    pub command: String,
    /// The tag the device echoes back, to match replies to requests.
    pub tag: Option<String>,
}

impl Request {
    /// `command` without a tag.
    pub fn new(command: impl Into<String>) -> Self {
        Self {
            command: command.into(),
            tag: None,
        }
    }

    /// `command` tagged with `tag`; an error if the tag is longer than 16 characters or
    /// has characters outside `[A-Za-z0-9 ._+@]`.
    pub fn tagged(command: impl Into<String>, tag: impl Into<String>) -> Result<Self, ScipError> {
        let tag = tag.into();
        if !valid_tag(&tag) {
            return Err(ScipError::InvalidRequest {
                what: format!("tag {tag:?}: up to 16 characters of [A-Za-z0-9 ._+@]"),
            });
        }
        Ok(Self {
            command: command.into(),
            tag: Some(tag),
        })
    }

    /// The line the device echoes: the request without its line feed.
    pub fn echo(&self) -> String {
        match &self.tag {
            Some(tag) => format!("{};{tag}", self.command),
            None => self.command.clone(),
        }
    }

    /// The bytes to send, with the line feed.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut bytes = self.echo().into_bytes();
        bytes.push(b'\n');
        bytes
    }
}

/// Whether `tag` is a tag SCIP accepts.
pub fn valid_tag(tag: &str) -> bool {
    tag.len() <= 16
        && tag
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b" ._+@".contains(&b))
}

/// A scan request: one scan (`GD` 3-character, `GS` 2-character values) or continuous scans
/// (`MD`, `MS`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanRequest {
    /// First step.
    pub start_step: u16,
    /// Last step.
    pub end_step: u16,
    /// Adjacent steps merged into one value (the minimum of their distances), 0..=99
    /// (0 and 1 both mean none).
    pub cluster: u8,
    /// 3-character values (GD/MD, up to 262143 mm) rather than 2 (GS/MS, up to 4095 mm).
    pub three_char: bool,
    /// For MD/MS: `(skip, scans)`, sending every `skip + 1`-th scan (skip 0..=9), `scans`
    /// of them (1..=99, 0 for until QT). `None` for a single scan (GD/GS).
    pub continuous: Option<(u8, u8)>,
}

impl ScanRequest {
    /// One 3-character scan of `start_step..=end_step`, unclustered.
    pub fn single(start_step: u16, end_step: u16) -> Self {
        Self {
            start_step,
            end_step,
            cluster: 1,
            three_char: true,
            continuous: None,
        }
    }

    /// The request line; an error for out-of-range parameters.
    pub fn to_request(&self) -> Result<Request, ScipError> {
        let invalid = |what: String| Err(ScipError::InvalidRequest { what });
        if self.start_step > 9999 || self.end_step > 9999 || self.end_step < self.start_step {
            return invalid(format!(
                "steps {}..{}: four digits each, end not before start",
                self.start_step, self.end_step
            ));
        }
        if self.cluster > 99 {
            return invalid(format!("cluster count {}: 0..=99", self.cluster));
        }
        let letter = if self.three_char { 'D' } else { 'S' };
        let base = format!(
            "{:04}{:04}{:02}",
            self.start_step, self.end_step, self.cluster
        );
        let command = match self.continuous {
            None => format!("G{letter}{base}"),
            Some((skip, scans)) => {
                if skip > 9 || scans > 99 {
                    return invalid(format!("skip {skip} (0..=9), scans {scans} (0..=99)"));
                }
                format!("M{letter}{base}{skip}{scans:02}")
            }
        };
        Ok(Request::new(command))
    }

    /// Values a scan of this request holds.
    pub fn value_count(&self) -> usize {
        let steps = usize::from(self.end_step - self.start_step) + 1;
        let cluster = usize::from(self.cluster.max(1));
        steps.div_ceil(cluster)
    }

    /// Characters per value.
    pub fn chars_per_value(&self) -> usize {
        if self.three_char { 3 } else { 2 }
    }
}
