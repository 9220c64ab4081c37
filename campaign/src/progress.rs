//! What a campaign run tells as it goes: the runs it has to do, then each run as it ends
//! with the counts so far, then its end. [`CampaignEvent::progress`] says the same as the
//! experiment library's progress events, so a program shows a campaign as any other work.

use crawler_twin::ProgressEvent;

use super::manifest::RunEntry;
use super::outcome::RunStatus;

/// One step of a campaign run, as `run_campaign` tells its caller.
#[derive(Debug, Clone, Copy)]
pub enum CampaignEvent<'a> {
    /// The runs to do now are known.
    Started {
        /// `campaign <name>`.
        what: &'a str,
        /// Runs this shard does now.
        runs: usize,
        /// Runs of this shard skipped, done before.
        skipped: usize,
    },
    /// A run ended (in the order runs end, which the workers decide).
    RunEnded {
        /// The run.
        run: &'a RunEntry,
        /// How it ended.
        status: &'a RunStatus,
        /// Runs ended so far, this one included.
        ended: usize,
        /// Of those, runs that failed.
        failed: usize,
    },
    /// No run is left going (all ended, or the campaign stopped on an error).
    Finished,
}

impl CampaignEvent<'_> {
    /// The event as progress of the campaign's runs.
    pub fn progress(&self) -> ProgressEvent<'_> {
        match *self {
            Self::Started { what, runs, .. } => ProgressEvent::Started {
                what,
                total: Some(runs as u64),
                unit: "runs",
            },
            Self::RunEnded { ended, failed, .. } => ProgressEvent::Advanced {
                done: ended as u64,
                failed: failed as u64,
            },
            Self::Finished => ProgressEvent::Finished,
        }
    }
}
