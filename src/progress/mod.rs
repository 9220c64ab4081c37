//! How far long work has got (a campaign, a study, a benchmark, a run), as the libraries
//! report it: events to a [`Progress`] the caller hands in, so a program can draw a bar or
//! print lines while the libraries know neither. Progress only watches: nothing it is told
//! feeds back into the work, so results do not depend on it.
//!
//! This module is a leaf: it imports nothing of the crate, and every layer may report
//! through it.

mod lines;
mod pace;
mod task;

pub use lines::{ProgressLines, Throttle};
pub use pace::{Pace, duration_text};
pub use task::Task;

/// One thing a long piece of work tells of itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressEvent<'a> {
    /// The work starts: what it is, and how many `unit`s it takes if that is known.
    Started {
        /// What the work is, e.g. `campaign smoke`.
        what: &'a str,
        /// Units in all; `None` when the work cannot say beforehand.
        total: Option<u64>,
        /// What is counted, plural: `runs`, `scans`, `seeds`.
        unit: &'a str,
    },
    /// `done` units are done so far (a count that never falls), `failed` of them failed.
    Advanced {
        /// Units done, failed ones included.
        done: u64,
        /// Units that failed.
        failed: u64,
    },
    /// The work ended, finished or stopped by an error.
    Finished,
}

/// Told how long work goes. `Sync`, for work spread over threads tells it from each.
pub trait Progress: Sync {
    /// One event of the work.
    fn report(&self, event: &ProgressEvent<'_>);
}

/// Tells no one.
impl Progress for () {
    fn report(&self, _event: &ProgressEvent<'_>) {}
}

impl<T: Progress + ?Sized> Progress for &T {
    fn report(&self, event: &ProgressEvent<'_>) {
        (**self).report(event);
    }
}

impl<T: Progress + Send + ?Sized> Progress for std::sync::Arc<T> {
    fn report(&self, event: &ProgressEvent<'_>) {
        (**self).report(event);
    }
}
