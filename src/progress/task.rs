//! One piece of work's progress as its loop keeps it: started when made, advanced unit by
//! unit, finished when dropped, so an error that leaves the loop early still ends it.

use super::{Progress, ProgressEvent};

/// A running count of units done, reported to a [`Progress`] as it goes.
pub struct Task<'a> {
    progress: &'a dyn Progress,
    done: u64,
}

impl std::fmt::Debug for Task<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Task")
            .field("done", &self.done)
            .finish_non_exhaustive()
    }
}

impl<'a> Task<'a> {
    /// Starts `what`, of `total` `unit`s if known, on `progress`.
    pub fn start(progress: &'a dyn Progress, what: &str, total: Option<u64>, unit: &str) -> Self {
        progress.report(&ProgressEvent::Started { what, total, unit });
        Self { progress, done: 0 }
    }

    /// One more unit done.
    pub fn advance(&mut self) {
        self.done += 1;
        self.progress.report(&ProgressEvent::Advanced {
            done: self.done,
            failed: 0,
        });
    }
}

impl Drop for Task<'_> {
    fn drop(&mut self) {
        self.progress.report(&ProgressEvent::Finished);
    }
}
