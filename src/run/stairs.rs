//! The stairs' steps recovered from the cloud against their true rise and run.

use crawler_robot::cloud::PointCloud;
use crawler_robot::evaluation::{Face, StairsConfig, measure_stairs};
use crawler_sim::scenario::{Scenario, StairsSpec};
use nalgebra::Point3;
use serde::Serialize;

use super::evaluate::without_shared_edges;
use super::truth::MapTruth;

/// One step's measured rise and run and their errors, mm; a value that could not be
/// measured is `None` with the reason.
#[derive(Debug, Clone, Serialize)]
pub struct StepResult {
    pub step: usize,
    pub rise_mm: Option<f64>,
    pub rise_error_mm: Option<f64>,
    pub run_mm: Option<f64>,
    pub run_error_mm: Option<f64>,
    pub tread_points: usize,
    pub riser_points: usize,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub missing: Vec<String>,
}

/// The stairs' results.
#[derive(Debug, Clone, Serialize)]
pub struct StairsResult {
    pub true_rise_mm: f64,
    pub true_run_mm: f64,
    pub steps: Vec<StepResult>,
    /// The largest |error| over every measured rise and run, mm.
    pub max_abs_error_mm: Option<f64>,
}

/// Measures the stairs of `spec` in `cloud` (map frame).
pub fn evaluate_stairs(
    scenario: &Scenario,
    spec: &StairsSpec,
    truth: &MapTruth,
    cloud: &PointCloud,
) -> anyhow::Result<StairsResult> {
    let faces = |names: &[String]| -> anyhow::Result<Vec<Face>> {
        names
            .iter()
            .map(|name| truth.face(scenario, name))
            .collect()
    };
    let treads = faces(&spec.treads)?;
    let risers = faces(&spec.risers)?;
    let config = StairsConfig::default();
    let points: Vec<Point3<f64>> = cloud.iter().map(|p| p.position_m).collect();
    let all_faces: Vec<Face> = treads.iter().chain(&risers).cloned().collect();
    let usable = without_shared_edges(&points, &all_faces, config.band_m);
    let measurement = measure_stairs(&usable, &treads, &risers, &config)?;
    let steps: Vec<StepResult> = measurement
        .steps
        .iter()
        .map(|step| {
            let mut missing = Vec::new();
            let mut value = |result: &Result<f64, _>, what: &str| match result {
                Ok(metres) => Some(metres * 1e3),
                Err(reason) => {
                    missing.push(format!("{what}: {reason}"));
                    None
                }
            };
            let rise_mm = value(&step.rise_m, "rise");
            let run_mm = value(&step.run_m, "run");
            StepResult {
                step: step.step,
                rise_mm,
                rise_error_mm: rise_mm.map(|v| v - spec.rise_mm),
                run_mm,
                run_error_mm: run_mm.map(|v| v - spec.run_mm),
                tread_points: step.tread_points_used,
                riser_points: step.riser_points_used,
                missing,
            }
        })
        .collect();
    let max_abs_error_mm = steps
        .iter()
        .flat_map(|s| [s.rise_error_mm, s.run_error_mm])
        .flatten()
        .map(f64::abs)
        .reduce(f64::max);
    Ok(StairsResult {
        true_rise_mm: spec.rise_mm,
        true_run_mm: spec.run_mm,
        steps,
        max_abs_error_mm,
    })
}

impl StairsResult {
    /// The steps as a table.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let show = |v: Option<f64>| v.map_or("      -".to_owned(), |v| format!("{v:7.1}"));
        let mut out = format!(
            "step  rise mm  error  run mm  error   (true rise {:.0} mm, run {:.0} mm)\n",
            self.true_rise_mm, self.true_run_mm
        );
        for s in &self.steps {
            let _ = writeln!(
                out,
                "{:<4} {} {} {} {}",
                s.step,
                show(s.rise_mm),
                show(s.rise_error_mm),
                show(s.run_mm),
                show(s.run_error_mm)
            );
        }
        let _ = writeln!(
            out,
            "largest step error {} mm",
            self.max_abs_error_mm
                .map_or("-".to_owned(), |v| format!("{v:.1}"))
        );
        out
    }
}
