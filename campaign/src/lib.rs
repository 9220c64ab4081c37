//! Campaigns: many seeded runs of the twin over scenarios and settings, on one machine
//! (`--jobs N`) or split into shards for the engines labs already run (Slurm job arrays,
//! Kubernetes Indexed Jobs, AWS Batch), then merged into one summary. Every run's seed and
//! id come from the campaign file alone, so the summary does not depend on how the
//! campaign was split or in what order its runs finished.
//!
//! Role and layers: studies of many runs. It depends on the experiment library
//! (`crawler-twin`) and serde's formats only; each run writes the run folder through the
//! library's sinks, and nothing below it depends on it. It is no scheduler: it hands its
//! shards to the engine the lab runs.

mod atomic;
mod figures;
mod manifest;
mod merge;
mod outcome;
mod plots;
mod progress;
mod runner;
mod score_ranks;
mod seeds;
mod shard;
mod spec;
mod summary;

pub use figures::{figures, paper_figures};
pub use manifest::{Manifest, RunEntry, Setting};
pub use merge::merge;
pub use outcome::{RunResult, RunStatus};
pub use progress::CampaignEvent;
pub use runner::{CampaignOptions, CampaignTally, run_campaign};
pub use score_ranks::{ALL_METHODS, ScoreRank, score_ranks};
pub use shard::Shard;
pub use spec::{CampaignSpec, SampleSpec};
pub use summary::{CampaignSummary, CellSummary, FigureSummary};

/// The cores this process may use: the scheduler's affinity mask and cgroup quota, as
/// the standard library reads them; 1 if it cannot tell.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}
