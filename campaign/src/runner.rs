//! `twin campaign run`: this shard's runs of a campaign, `jobs` at a time, each into a
//! folder of its own that appears whole when it is done. A run's result depends on its
//! manifest entry alone, never on the shard, the worker or the order, so any split of the
//! campaign merges to the same summary.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::figures::{figures, paper_figures};
use super::manifest::{Manifest, RunEntry};
use super::outcome::{RunResult, RunStatus};
use super::progress::CampaignEvent;
use super::shard::Shard;
use super::spec::CampaignSpec;
use crawler_twin::experiment::{Backend, Experiment};
use crawler_twin::run_folder::folder_sinks;
use crawler_twin::{Error, Result};

/// How a campaign is to run.
#[derive(Debug, Clone)]
pub struct CampaignOptions {
    /// The output folder.
    pub out: PathBuf,
    /// Runs at once.
    pub jobs: usize,
    /// Which runs are this process's.
    pub shard: Shard,
    /// Skip runs already done (failed ones run again).
    pub resume: bool,
}

/// What a campaign run did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CampaignTally {
    /// This shard's runs.
    pub runs: usize,
    /// Runs done now.
    pub done: usize,
    /// Runs skipped, done before.
    pub skipped: usize,
    /// Runs that failed.
    pub failed: usize,
}

/// The runs folder of a campaign's output.
pub fn runs_dir(out: &Path) -> PathBuf {
    out.join("runs")
}

/// Runs this shard of the campaign at `campaign`; `progress` is told how many runs it
/// has to do, then of each run as it ends (with the counts so far, one call at a time),
/// then that it ended. An error if the campaign cannot run at all (a bad file, a folder
/// not writable, runs already there without `resume`); a run that fails is counted, not
/// an error.
pub fn run_campaign(
    campaign: &Path,
    options: &CampaignOptions,
    progress: &(dyn Fn(&CampaignEvent<'_>) + Sync),
) -> Result<CampaignTally> {
    let spec = CampaignSpec::read(campaign)?;
    let manifest = spec.expand(campaign.parent().unwrap_or(Path::new(".")))?;
    if options.jobs == 0 {
        return Err(Error::setting("--jobs", "at least 1"));
    }
    let runs_dir = runs_dir(&options.out);
    std::fs::create_dir_all(&runs_dir).map_err(Error::io("creating", &runs_dir))?;
    if let Ok(existing) = Manifest::read(&options.out)
        && existing != manifest
    {
        return Err(Error::setting(
            options.out.display().to_string(),
            format!(
                "holds campaign {:?} with other runs: a changed campaign goes into a new --out",
                existing.campaign
            ),
        ));
    }
    manifest.write(&options.out)?;
    let mine: Vec<&RunEntry> = manifest
        .runs
        .iter()
        .enumerate()
        .filter(|(position, _)| options.shard.holds(*position))
        .map(|(_, run)| run)
        .collect();
    let mut tally = CampaignTally {
        runs: mine.len(),
        ..CampaignTally::default()
    };
    let mut todo = Vec::new();
    for run in mine {
        let dir = runs_dir.join(&run.id);
        match RunResult::read(&dir)? {
            Some(result) if result.status == RunStatus::Done && options.resume => {
                tally.skipped += 1;
            }
            Some(_) if options.resume => {
                std::fs::remove_dir_all(&dir).map_err(Error::io("removing", &dir))?;
                todo.push(run);
            }
            Some(_) => {
                return Err(Error::setting(
                    options.out.display().to_string(),
                    format!(
                        "run {} is there already: --resume to skip finished runs",
                        run.id
                    ),
                ));
            }
            None => todo.push(run),
        }
    }
    let what = format!("campaign {}", manifest.campaign);
    progress(&CampaignEvent::Started {
        what: &what,
        runs: todo.len(),
        skipped: tally.skipped,
    });
    let next = AtomicUsize::new(0);
    let counts = Mutex::new((0_usize, 0_usize));
    let worker_error: Mutex<Option<Error>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..options.jobs.min(todo.len().max(1)) {
            scope.spawn(|| {
                while let Some(run) = todo.get(next.fetch_add(1, Ordering::SeqCst)) {
                    match run_one(run, &runs_dir) {
                        Ok(status) => {
                            // Counted and told under one lock: the counts told never fall.
                            let mut counts = counts.lock().unwrap_or_else(|e| e.into_inner());
                            match status {
                                RunStatus::Done => counts.0 += 1,
                                RunStatus::Failed { .. } => counts.1 += 1,
                            }
                            progress(&CampaignEvent::RunEnded {
                                run,
                                status: &status,
                                ended: counts.0 + counts.1,
                                failed: counts.1,
                            });
                        }
                        Err(err) => {
                            // The folder could not be written: the campaign cannot go on.
                            worker_error
                                .lock()
                                .unwrap_or_else(|e| e.into_inner())
                                .get_or_insert(err);
                            next.store(todo.len(), Ordering::SeqCst);
                        }
                    }
                }
            });
        }
    });
    progress(&CampaignEvent::Finished);
    if let Some(err) = worker_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(err);
    }
    let (done, failed) = counts.into_inner().unwrap_or_else(|e| e.into_inner());
    tally.done = done;
    tally.failed = failed;
    Ok(tally)
}

/// Runs `run` into a temporary folder and renames it to `runs_dir/<id>` once its result is
/// written. Its own failure is its status; an error only if the folder cannot be written.
fn run_one(run: &RunEntry, runs_dir: &Path) -> Result<RunStatus> {
    let temporary = runs_dir.join(format!(".{}.{}.tmp", run.id, std::process::id()));
    if temporary.exists() {
        std::fs::remove_dir_all(&temporary).map_err(Error::io("removing", &temporary))?;
    }
    std::fs::create_dir_all(&temporary).map_err(Error::io("creating", &temporary))?;
    let (status, figures, paper) = match experiment(run)
        .and_then(|experiment| experiment.run(&Backend::Twin, folder_sinks(&temporary)?))
    {
        Ok(outcome) => {
            let report = serde_json::to_value(&outcome.report)
                .map_err(|err| Error::format(format!("run {}", run.id), err))?;
            (RunStatus::Done, figures(&report), paper_figures(&report))
        }
        Err(err) => (
            RunStatus::Failed {
                error: error_chain(&err),
            },
            Default::default(),
            Default::default(),
        ),
    };
    RunResult {
        id: run.id.clone(),
        cell: run.cell.clone(),
        status: status.clone(),
        figures,
        paper,
    }
    .write(&temporary)?;
    let dir = runs_dir.join(&run.id);
    std::fs::rename(&temporary, &dir).map_err(Error::io("renaming into place", &dir))?;
    Ok(status)
}

/// The experiment of `run`: its scenario, settings, noise and seed.
fn experiment(run: &RunEntry) -> Result<Experiment> {
    let mut experiment = Experiment::load(&run.scenario)?
        .with_seed(run.seed)
        .with_noise(run.noise);
    for setting in &run.settings {
        experiment = experiment.with_field(&setting.field, setting.value.clone())?;
    }
    Ok(experiment)
}

/// An error and its causes, `outer: inner: ...`.
fn error_chain(err: &dyn std::error::Error) -> String {
    let mut text = err.to_string();
    let mut source = err.source();
    while let Some(cause) = source {
        text.push_str(&format!(": {cause}"));
        source = cause.source();
    }
    text
}
