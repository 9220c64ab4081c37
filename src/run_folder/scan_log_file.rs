//! `scans.jsonl` as a run writes it: each scan appended and flushed as it is recorded (so a
//! run that stops keeps every scan it took), and written anew once the run is over with
//! the truth attached.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crawler_robot::sensing::RecordedScan;

use crate::error::{Error, Result};
use crate::experiment::{RunEnd, RunSink};
use crate::formats::{ScanLine, append_scan_line};
use crate::session::RunObserver;

/// The scan log of a run. A write error during the run is kept and reported by
/// [`ScanLogFile::finish`]; nothing more is written after it.
#[derive(Debug)]
pub struct ScanLogFile {
    path: PathBuf,
    file: Option<BufWriter<File>>,
    error: Option<Error>,
}

impl ScanLogFile {
    /// Creates (truncates) the log at `path`.
    pub fn create(path: &Path) -> Result<Self> {
        let file = File::create(path).map_err(Error::io("creating", path))?;
        Ok(Self {
            path: path.to_owned(),
            file: Some(BufWriter::new(file)),
            error: None,
        })
    }

    /// Where the log is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes the run's final `lines` in place of what was streamed (atomically: a new
    /// file renamed over the old), or the first error of the run's writes.
    pub fn finish(mut self, lines: &[ScanLine]) -> Result<()> {
        self.file.take();
        if let Some(err) = self.error.take() {
            return Err(err);
        }
        let partial = self.path.with_extension("jsonl.partial");
        {
            let file = File::create(&partial).map_err(Error::io("creating", &partial))?;
            let mut writer = BufWriter::new(file);
            for line in lines {
                append_scan_line(&mut writer, line).map_err(Error::io("writing", &partial))?;
            }
        }
        std::fs::rename(&partial, &self.path).map_err(Error::io("writing", &self.path))
    }
}

impl RunObserver for ScanLogFile {
    fn scan(&mut self, scan: &RecordedScan) {
        let Some(file) = &mut self.file else { return };
        if let Err(err) = append_scan_line(file, &ScanLine::new(scan)) {
            self.error = Some(Error::io("writing", &self.path)(err));
            self.file = None;
        }
    }

    fn scans_kept_in(&self) -> Option<PathBuf> {
        Some(self.path.clone())
    }
}

impl RunSink for ScanLogFile {
    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<()> {
        (*self).finish(&end.record.lines)
    }
}
