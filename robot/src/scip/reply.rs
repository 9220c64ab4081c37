//! SCIP 2.0 replies: cutting the byte stream into reply blocks (the echo, the status line,
//! the data lines, an empty line), and checking each against the request it answers.

use super::{ScipError, checksum, status_meaning};

/// Largest reply block accepted, bytes: a full 3-character scan is about 2.1 kB; anything
/// far longer without an empty line is garbage, dropped instead of buffered without end.
const MAX_BLOCK_BYTES: usize = 64 * 1024;

/// One reply block: its lines without line feeds (and without a carriage return a client
/// may have added).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reply {
    /// The echoed request (tag included).
    pub echo: String,
    /// The status line: two characters and a checksum, or a single character (the reply to
    /// `SCIP2.0`, or a SCIP 1.1 device's).
    pub status_line: Vec<u8>,
    /// The data lines, each still ending with its checksum character.
    pub lines: Vec<Vec<u8>>,
}

impl Reply {
    /// Parses a block's `lines` (the empty end line not included).
    pub fn from_lines(mut lines: Vec<Vec<u8>>) -> Result<Self, ScipError> {
        if lines.len() < 2 {
            return Err(ScipError::Malformed {
                what: format!("a reply of {} lines (echo and status needed)", lines.len()),
            });
        }
        let rest = lines.split_off(2);
        let status_line = lines.pop().unwrap_or_default();
        let echo = String::from_utf8_lossy(&lines.pop().unwrap_or_default()).into_owned();
        Ok(Self {
            echo,
            status_line,
            lines: rest,
        })
    }

    /// The status code, checked: two characters whose checksum matches, or a single
    /// character.
    pub fn status(&self) -> Result<String, ScipError> {
        match self.status_line.as_slice() {
            [c] => Ok(char::from(*c).to_string()),
            [a, b, sum] => {
                let expected = checksum(&[*a, *b]);
                if expected == *sum {
                    Ok(String::from_utf8_lossy(&[*a, *b]).into_owned())
                } else {
                    Err(ScipError::Checksum {
                        command: self.echo.clone(),
                        line: 2,
                        expected: char::from(expected),
                        found: char::from(*sum),
                    })
                }
            }
            other => Err(ScipError::Malformed {
                what: format!(
                    "status line {:?} of the reply to {}",
                    String::from_utf8_lossy(other),
                    self.echo
                ),
            }),
        }
    }

    /// An error unless the status is one of `accepted`.
    pub fn expect_status(&self, accepted: &[&str]) -> Result<String, ScipError> {
        let code = self.status()?;
        if accepted.contains(&code.as_str()) {
            Ok(code)
        } else {
            Err(ScipError::Status {
                meaning: status_meaning(&self.echo, &code),
                command: self.echo.clone(),
                code,
            })
        }
    }

    /// The data lines' payloads, each checksum checked (line numbers count from 1 at the
    /// echo).
    pub fn data(&self) -> Result<Vec<&[u8]>, ScipError> {
        self.lines
            .iter()
            .enumerate()
            .map(|(i, line)| {
                let (payload, sum) = line.split_at(line.len().saturating_sub(1));
                let expected = checksum(payload);
                match sum {
                    [found] if *found == expected => Ok(payload),
                    _ => Err(ScipError::Checksum {
                        command: self.echo.clone(),
                        line: i + 3,
                        expected: char::from(expected),
                        found: sum.first().map_or('?', |b| char::from(*b)),
                    }),
                }
            })
            .collect()
    }
}

/// Accumulates received bytes and hands out complete reply blocks.
#[derive(Debug, Default)]
pub struct ReplyReader {
    pending: Vec<u8>,
    lines: Vec<Vec<u8>>,
    dropped_bytes: usize,
}

impl ReplyReader {
    /// A reader with nothing received.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds received bytes.
    pub fn push(&mut self, bytes: &[u8]) {
        self.pending.extend_from_slice(bytes);
    }

    /// The next complete block's lines (without the empty end line), if one has arrived.
    /// Leading empty lines (stray line feeds) are skipped; a block growing past 64 kB is
    /// dropped and counted.
    pub fn next_block(&mut self) -> Option<Vec<Vec<u8>>> {
        while let Some(end) = self.pending.iter().position(|&b| b == b'\n') {
            let mut line: Vec<u8> = self.pending.drain(..=end).collect();
            line.pop();
            if line.last() == Some(&b'\r') {
                line.pop();
            }
            if line.is_empty() {
                if self.lines.is_empty() {
                    continue;
                }
                return Some(std::mem::take(&mut self.lines));
            }
            self.lines.push(line);
        }
        let held = self.pending.len() + self.lines.iter().map(Vec::len).sum::<usize>();
        if held > MAX_BLOCK_BYTES {
            self.dropped_bytes += held;
            self.pending.clear();
            self.lines.clear();
        }
        None
    }

    /// Drops everything received and not yet handed out (after garbage, before a new
    /// request); returns how many bytes that was.
    pub fn clear(&mut self) -> usize {
        let held = self.pending.len() + self.lines.iter().map(Vec::len).sum::<usize>();
        self.pending.clear();
        self.lines.clear();
        held
    }

    /// Bytes dropped as overlong blocks so far.
    pub fn dropped_bytes(&self) -> usize {
        self.dropped_bytes
    }
}
