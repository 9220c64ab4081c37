//! `twin campaign merge DIR`: every finished run of a campaign, however many shards and
//! machines wrote them and in whatever order, summarised per cell: for each figure the
//! count, the failures, mean, standard deviation and percentiles; `summary.json`,
//! `summary.csv`, and the runs not there yet listed. The same runs give the same bytes.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::manifest::{Manifest, Setting};
use super::outcome::{RunResult, RunStatus};
use super::runner::runs_dir;
use super::score_ranks::{HEADLINE_SCORE, HEADLINE_TRUTH, ScoreRank, score_ranks};
use crawler_twin::NoiseMode;
use crawler_twin::evaluation::percentile;
use crawler_twin::{Error, Result};

/// A figure over a cell's runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FigureSummary {
    /// Runs that gave it.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one run).
    pub std: f64,
    /// Smallest.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

impl FigureSummary {
    /// The summary of `values` (at least one).
    fn of(values: &mut [f64]) -> Self {
        // Sorted first, so the sums, and the bytes written, do not depend on the order
        // the runs finished in.
        values.sort_by(f64::total_cmp);
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Self {
            count: values.len(),
            mean,
            std: var.sqrt(),
            min: values[0],
            p5: percentile(values, 0.05),
            p50: percentile(values, 0.5),
            p95: percentile(values, 0.95),
            max: values[values.len() - 1],
        }
    }
}

/// One cell of the campaign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellSummary {
    /// Its canonical name.
    pub cell: String,
    /// Its scenario file.
    pub scenario: String,
    /// Its settings.
    pub settings: Vec<Setting>,
    /// Its noise.
    pub noise: NoiseMode,
    /// Runs in the manifest.
    pub runs: usize,
    /// Runs done.
    pub done: usize,
    /// Runs failed.
    pub failed: usize,
    /// Each figure over the done runs.
    pub figures: BTreeMap<String, FigureSummary>,
    /// The failed runs' errors, by run id.
    pub failures: BTreeMap<String, String>,
    /// How each truth-free map score ranks this cell's maps against their true errors.
    pub score_ranks: Vec<ScoreRank>,
}

/// The whole campaign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignSummary {
    /// The campaign's name.
    pub campaign: String,
    /// Its seed.
    pub seed: u64,
    /// Runs in the manifest.
    pub runs: usize,
    /// Runs done.
    pub done: usize,
    /// Runs failed.
    pub failed: usize,
    /// Runs not finished (not run yet, or still running), by id.
    pub missing: Vec<String>,
    /// The cells, in the manifest's order.
    pub cells: Vec<CellSummary>,
    /// How each truth-free map score ranks the maps against their true errors, per
    /// scenario over all its done runs: per method, and over all methods' maps.
    pub score_ranks: Vec<ScoreRank>,
}

/// Summarises the campaign in `dir` and writes `summary.json` and `summary.csv` there.
pub fn merge(dir: &Path) -> Result<CampaignSummary> {
    let manifest = Manifest::read(dir)?;
    let runs = runs_dir(dir);
    let mut cells: Vec<CellSummary> = Vec::new();
    let mut values: Vec<BTreeMap<String, Vec<f64>>> = Vec::new();
    let mut missing = Vec::new();
    let mut cell_runs: Vec<Vec<(String, BTreeMap<String, f64>)>> = Vec::new();
    for run in &manifest.runs {
        let index = match cells.iter().position(|c| c.cell == run.cell) {
            Some(index) => index,
            None => {
                cells.push(CellSummary {
                    cell: run.cell.clone(),
                    scenario: run.scenario.display().to_string(),
                    settings: run.settings.clone(),
                    noise: run.noise,
                    runs: 0,
                    done: 0,
                    failed: 0,
                    figures: BTreeMap::new(),
                    failures: BTreeMap::new(),
                    score_ranks: Vec::new(),
                });
                values.push(BTreeMap::new());
                cell_runs.push(Vec::new());
                cells.len() - 1
            }
        };
        let cell = &mut cells[index];
        cell.runs += 1;
        match RunResult::read(&runs.join(&run.id))? {
            None => missing.push(run.id.clone()),
            Some(result) if result.id != run.id => {
                return Err(Error::format(
                    runs.join(&run.id).join("result.json").display(),
                    format!("the result of run {}, not {}", result.id, run.id),
                ));
            }
            Some(result) => match result.status {
                RunStatus::Done => {
                    cell.done += 1;
                    for (name, value) in &result.figures {
                        values[index].entry(name.clone()).or_default().push(*value);
                    }
                    cell_runs[index].push((run.scenario.display().to_string(), result.figures));
                }
                RunStatus::Failed { error } => {
                    cell.failed += 1;
                    cell.failures.insert(run.id.clone(), error);
                }
            },
        }
    }
    for (cell, runs) in cells.iter_mut().zip(&cell_runs) {
        cell.score_ranks = score_ranks(runs);
    }
    for (cell, mut figures) in cells.iter_mut().zip(values) {
        cell.figures = figures
            .iter_mut()
            .map(|(name, values)| (name.clone(), FigureSummary::of(values)))
            .collect();
    }
    missing.sort();
    let summary = CampaignSummary {
        campaign: manifest.campaign.clone(),
        seed: manifest.seed,
        runs: manifest.runs.len(),
        done: cells.iter().map(|c| c.done).sum(),
        failed: cells.iter().map(|c| c.failed).sum(),
        missing,
        cells,
        score_ranks: score_ranks(&cell_runs.concat()),
    };
    let json = serde_json::to_string_pretty(&summary)
        .map_err(|err| Error::format(dir.join("summary.json").display(), err))?;
    super::atomic::write_file(&dir.join("summary.json"), json.as_bytes())?;
    super::atomic::write_file(&dir.join("summary.csv"), summary.csv().as_bytes())?;
    super::plots::write_plots(&summary, &dir.join("plots"))?;
    Ok(summary)
}

impl CampaignSummary {
    /// One line per cell and figure.
    pub fn csv(&self) -> String {
        let mut out = String::from("cell,figure,count,failures,mean,std,min,p5,p50,p95,max\n");
        for cell in &self.cells {
            for (name, f) in &cell.figures {
                let _ = writeln!(
                    out,
                    "\"{}\",{name},{},{},{},{},{},{},{},{},{}",
                    cell.cell.replace('"', "\"\""),
                    f.count,
                    cell.failed,
                    f.mean,
                    f.std,
                    f.min,
                    f.p5,
                    f.p50,
                    f.p95,
                    f.max
                );
            }
        }
        out
    }

    /// The summary as a short text: the counts, the missing runs, each cell's headline.
    pub fn text(&self) -> String {
        let mut out = format!(
            "campaign {}: {} runs, {} done, {} failed, {} missing\n",
            self.campaign,
            self.runs,
            self.done,
            self.failed,
            self.missing.len()
        );
        if !self.missing.is_empty() {
            let _ = writeln!(out, "missing: {}", self.missing.join(", "));
        }
        for cell in &self.cells {
            let _ = writeln!(out, "{} ({} of {} done)", cell.cell, cell.done, cell.runs);
            for (name, f) in &cell.figures {
                if name.ends_with("ate_rms_mm") || name.starts_with("summary.max_error") {
                    let _ = writeln!(
                        out,
                        "  {name}: mean {:.2}, 5..95 % {:.2}..{:.2}",
                        f.mean, f.p5, f.p95
                    );
                }
            }
        }
        let ranked: Vec<&ScoreRank> = self
            .score_ranks
            .iter()
            .filter(|r| r.score == HEADLINE_SCORE && r.truth == HEADLINE_TRUTH)
            .collect();
        if !ranked.is_empty() {
            let _ = writeln!(
                out,
                "map score (scan offsets) against the true map error, Spearman rank correlation:"
            );
        }
        for r in ranked {
            let rho = r
                .spearman
                .map_or_else(|| "-".to_owned(), |v| format!("{v:+.2}"));
            let _ = writeln!(
                out,
                "  {} {}: {rho} over {} maps",
                r.scenario, r.method, r.maps
            );
        }
        out
    }
}
