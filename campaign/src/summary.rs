//! What a merge gives: per cell, each figure's distribution over the cell's done runs
//! (and the paper's value where it has one); the whole campaign's counts and cells. Read
//! by the merge's writers and by the plots.

use std::collections::BTreeMap;

use serde::Serialize;

use super::manifest::Setting;
use super::score_ranks::ScoreRank;
use crawler_twin::NoiseMode;
use crawler_twin::evaluation::percentile;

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
    /// The paper's value of the figure, when every run that gave one gave the same (it
    /// comes from the scenario: a reference point's row of the paper's table, or its
    /// summary over the letters measured); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper: Option<f64>,
}

impl FigureSummary {
    /// The summary of `values` (at least one), with the paper's value `paper`.
    pub(crate) fn of(values: &mut [f64], paper: Option<f64>) -> Self {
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
            paper,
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

impl CellSummary {
    /// The cell `cell` of `scenario` with `settings` and `noise`, before any run is counted.
    pub fn empty(cell: String, scenario: String, settings: Vec<Setting>, noise: NoiseMode) -> Self {
        Self {
            cell,
            scenario,
            settings,
            noise,
            runs: 0,
            done: 0,
            failed: 0,
            figures: BTreeMap::new(),
            failures: BTreeMap::new(),
            score_ranks: Vec::new(),
        }
    }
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
