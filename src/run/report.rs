//! `report.json` and the printed table: what a run measured, beside the paper's values.

use serde::Serialize;

use super::analysis::RunMeta;
use super::evaluate::{Excluded, ReferenceResult};
use super::stairs::StairsResult;

/// Max and mean of the error ratios, ours and the paper's.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub reference_points_measured: usize,
    pub reference_points_excluded: usize,
    pub max_error_ratio_pct: Option<f64>,
    pub mean_error_ratio_pct: Option<f64>,
    pub max_position_error_mm: Option<f64>,
    pub paper_max_error_ratio_pct: Option<f64>,
    pub paper_mean_error_ratio_pct: Option<f64>,
}

/// What every run report opens with: which scenario, how it was run, and its size.
#[derive(Debug, Clone, Serialize)]
pub struct RunHeader {
    pub scenario: String,
    pub scenario_file: String,
    pub seed: u64,
    pub noise: &'static str,
    pub sim_time_s: f64,
    /// The one field that depends on the machine.
    pub wall_time_s: f64,
    pub scans: usize,
    pub points: usize,
}

impl RunHeader {
    /// The header of a run of `scenario` described by `meta`, with `scans` and `points`;
    /// the wall time is set once the run's outputs are ready.
    pub fn new(scenario: &str, meta: &RunMeta, scans: usize, points: usize) -> Self {
        Self {
            scenario: scenario.to_owned(),
            scenario_file: meta.scenario_file.clone(),
            seed: meta.seed,
            noise: meta.noise,
            sim_time_s: meta.sim_time_s,
            wall_time_s: 0.0,
            scans,
            points,
        }
    }
}

/// The run report (schema in the README).
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    #[serde(flatten)]
    pub header: RunHeader,
    pub error_beams: usize,
    pub reference_points: Vec<ReferenceResult>,
    pub excluded_reference_points: Vec<Excluded>,
    pub summary: Summary,
    pub stairs: Option<StairsResult>,
}

impl Summary {
    pub fn new(rows: &[ReferenceResult], excluded: usize) -> Self {
        let ratios: Vec<f64> = rows.iter().filter_map(|r| r.row.error_ratio_pct).collect();
        let paper: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.paper.map(|p| p.error_ratio_pct))
            .collect();
        Self {
            reference_points_measured: rows.len(),
            reference_points_excluded: excluded,
            max_error_ratio_pct: max(&ratios),
            mean_error_ratio_pct: mean(&ratios),
            max_position_error_mm: max(&rows
                .iter()
                .map(|r| r.row.position_error_mm)
                .collect::<Vec<_>>()),
            paper_max_error_ratio_pct: max(&paper),
            paper_mean_error_ratio_pct: mean(&paper),
        }
    }
}

fn max(values: &[f64]) -> Option<f64> {
    values.iter().copied().reduce(f64::max)
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

impl Report {
    /// The paper-style table and the run's figures, for the terminal.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{}: {} scans, {} points, {} error-code beams, {:.1} s simulated (seed {}, noise {})",
            self.header.scenario,
            self.header.scans,
            self.header.points,
            self.error_beams,
            self.header.sim_time_s,
            self.header.seed,
            self.header.noise
        );
        if !self.reference_points.is_empty() {
            let _ = writeln!(
                out,
                "point  kind    actual mm  measured mm  error mm  ratio %  3D error mm | paper: actual  measured  ratio %"
            );
            for row in &self.reference_points {
                let paper = row.paper.map_or_else(
                    || "-".to_owned(),
                    |p| {
                        format!(
                            "{:8.1}  {:8.1}  {:7.1}",
                            p.actual_mm, p.measured_mm, p.error_ratio_pct
                        )
                    },
                );
                let _ = writeln!(
                    out,
                    "{:<6} {:<7} {:9.1}  {:11.1}  {:8.1}  {:>7}  {:11.1} | {paper}",
                    row.row.name,
                    row.feature,
                    row.row.actual_mm,
                    row.row.measured_mm,
                    row.row.error_mm,
                    row.row
                        .error_ratio_pct
                        .map_or("-".to_owned(), |r| format!("{r:.2}")),
                    row.row.position_error_mm
                );
            }
            let s = &self.summary;
            let show = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.2}"));
            let _ = writeln!(
                out,
                "error ratio: max {} %, mean {} % (paper: max {} %, mean {} %); largest 3D error {} mm",
                show(s.max_error_ratio_pct),
                show(s.mean_error_ratio_pct),
                show(s.paper_max_error_ratio_pct),
                show(s.paper_mean_error_ratio_pct),
                show(s.max_position_error_mm)
            );
        }
        for excluded in &self.excluded_reference_points {
            let _ = writeln!(
                out,
                "point {} not measured: {}",
                excluded.name, excluded.reason
            );
        }
        if let Some(stairs) = &self.stairs {
            out.push_str(&stairs.table());
        }
        out
    }
}
