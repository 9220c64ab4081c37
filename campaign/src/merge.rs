//! `twin campaign merge DIR`: every finished run of a campaign, however many shards and
//! machines wrote them and in whatever order, summarised per cell: for each figure the
//! count, the failures, mean, standard deviation and percentiles; `summary.json`,
//! `summary.csv`, and the runs not there yet listed. The same runs give the same bytes.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::manifest::Manifest;
use super::outcome::{RunResult, RunStatus};
use super::runner::runs_dir;
use super::score_ranks::{HEADLINE_SCORE, HEADLINE_TRUTH, ScoreRank, score_ranks};
use super::summary::{CampaignSummary, CellSummary, FigureSummary};
use crawler_twin::{Error, Result};

/// Summarises the campaign in `dir` and writes `summary.json` and `summary.csv` there.
pub fn merge(dir: &Path) -> Result<CampaignSummary> {
    let manifest = Manifest::read(dir)?;
    let runs = runs_dir(dir);
    let mut cells: Vec<CellSummary> = Vec::new();
    let mut values: Vec<BTreeMap<String, Vec<f64>>> = Vec::new();
    let mut papers: Vec<BTreeMap<String, Vec<f64>>> = Vec::new();
    let mut missing = Vec::new();
    let mut cell_runs: Vec<Vec<(String, BTreeMap<String, f64>)>> = Vec::new();
    for run in &manifest.runs {
        let index = match cells.iter().position(|c| c.cell == run.cell) {
            Some(index) => index,
            None => {
                cells.push(CellSummary::empty(
                    run.cell.clone(),
                    run.scenario.display().to_string(),
                    run.settings.clone(),
                    run.noise,
                ));
                values.push(BTreeMap::new());
                papers.push(BTreeMap::new());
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
                    for (name, value) in &result.paper {
                        papers[index].entry(name.clone()).or_default().push(*value);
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
    for ((cell, mut figures), papers) in cells.iter_mut().zip(values).zip(&papers) {
        cell.figures = figures
            .iter_mut()
            .map(|(name, values)| {
                let paper = agreed(papers.get(name).map_or(&[], Vec::as_slice), values.len());
                (name.clone(), FigureSummary::of(values, paper))
            })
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

/// The paper's value of a figure that `runs` runs gave: the one value `papers` holds when
/// every one of those runs gave it, else none (a line that held for some runs only would
/// mislead). Independent of the runs' order.
fn agreed(papers: &[f64], runs: usize) -> Option<f64> {
    let first = *papers.first()?;
    (papers.len() == runs && papers.iter().all(|p| p.to_bits() == first.to_bits())).then_some(first)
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

#[cfg(test)]
mod tests {
    use super::agreed;

    #[test]
    fn the_papers_value_is_kept_only_when_every_run_gave_the_same() {
        let cases: [(&[f64], usize, Option<f64>); 4] = [
            (&[7.6, 7.6], 2, Some(7.6)),
            (&[7.6, 5.2], 2, None),
            (&[7.6], 2, None),
            (&[], 2, None),
        ];
        for (papers, runs, expected) in cases {
            assert_eq!(agreed(papers, runs), expected, "{papers:?} of {runs} runs");
        }
    }
}
