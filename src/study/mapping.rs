//! The seed study of a mapping run: each method's trajectory error, drift, map error and
//! rejected registrations over the seeds.

use std::fmt::Write;

use crawler_robot::mapper::MappingMethod;

use super::Spread;
use super::{calibrated, calibrated_title, seed_range, seeds_from, seeds_task};
use crate::error::{Error, Result};
use crate::experiment::Experiment;
use crate::progress::Progress;

/// One method over the seeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MethodStudy {
    /// The method.
    pub method: MappingMethod,
    /// ATE RMS, mm.
    pub ate_rms_mm: Option<Spread>,
    /// Final drift, mm.
    pub final_drift_mm: Option<Spread>,
    /// Map points' RMS distance from the true surfaces, mm.
    pub map_rms_mm: Option<Spread>,
    /// Their 95th percentile, mm.
    pub map_p95_mm: Option<Spread>,
    /// How far apart the scans put the same surface, scored without the truth
    /// ([`MapScore::scan_offset_rms_mm`](crawler_robot::mapping::MapScore)), mm.
    pub scan_offsets_mm: Option<Spread>,
    /// Rejected registrations per run.
    pub rejected_scans: Option<Spread>,
    /// Seeds in which this method had the lowest ATE.
    pub best_in: usize,
}

/// The study of one mapping run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MappingStudy {
    /// The scenario's name.
    pub scenario: String,
    /// Its error profile.
    pub profile: String,
    /// The first seed run.
    pub first_seed: u64,
    /// Seeds run: `first_seed..first_seed + seeds`.
    pub seeds: u64,
    /// The sensing scenario each seed's robot was calibrated on first, if any.
    pub calibrated_on: Option<String>,
    /// Each method, in the reports' order.
    pub methods: Vec<MethodStudy>,
}

/// Runs the mapping `experiment` on the twin with `seeds` seeds from its own (`0..seeds` for seed 0) and summarises each
/// method.
/// With `calibrate_on`, each seed's robot is calibrated on that sensing experiment first;
/// `progress` is told of each seed as it is done.
pub fn mapping_study(
    experiment: &Experiment,
    seeds: u64,
    calibrate_on: Option<&Experiment>,
    progress: &dyn Progress,
) -> Result<MappingStudy> {
    if seeds == 0 {
        return Err(Error::setting("--seeds", "at least one seed"));
    }
    let mut values: Vec<[Vec<f64>; 6]> = vec![Default::default(); MappingMethod::ALL.len()];
    let mut best = vec![0; MappingMethod::ALL.len()];
    let first_seed = experiment.seed();
    let seed_range = seed_range(first_seed, seeds)?;
    let mut task = seeds_task(progress, experiment, seeds);
    for seed in seed_range {
        let outcome = calibrated::seeded(experiment, seed, calibrate_on)?.run_twin()?;
        let report = outcome
            .report
            .as_mapping()
            .ok_or_else(|| Error::setting("scenario", "a mapping study needs a mapping run"))?;
        for (index, method) in MappingMethod::ALL.iter().enumerate() {
            let Some(m) = report.mapping.get(method) else {
                continue;
            };
            let truth = m.truth()?;
            // The map score is absent where no neighbourhood could be scored.
            let quantities = [
                Some(truth.ate_rms_mm),
                Some(truth.final_drift_mm),
                Some(truth.map_rms_mm),
                Some(truth.map_p95_mm),
                m.map_score.scan_offset_rms_mm,
                Some(m.rejected_scans as f64),
            ];
            for (list, value) in values[index].iter_mut().zip(quantities) {
                list.extend(value);
            }
        }
        if let Some(first) = report.ate_order.first()
            && let Some(index) = MappingMethod::ALL.iter().position(|m| m == first)
        {
            best[index] += 1;
        }
        task.advance();
    }
    drop(task);
    let scenario = experiment.scenario();
    Ok(MappingStudy {
        scenario: scenario.name.clone(),
        profile: scenario.profile.name.to_string(),
        first_seed,
        seeds,
        calibrated_on: calibrate_on.map(|c| c.scenario_file().to_owned()),
        methods: MappingMethod::ALL
            .iter()
            .zip(&values)
            .zip(&best)
            .map(
                |((method, [ate, drift, rms, p95, offsets, rejected]), best_in)| MethodStudy {
                    method: *method,
                    ate_rms_mm: Spread::of(ate),
                    final_drift_mm: Spread::of(drift),
                    map_rms_mm: Spread::of(rms),
                    map_p95_mm: Spread::of(p95),
                    scan_offsets_mm: Spread::of(offsets),
                    rejected_scans: Spread::of(rejected),
                    best_in: *best_in,
                },
            )
            .collect(),
    })
}

impl MappingStudy {
    /// The study as a table: each method's quantities, mean (5..95 %).
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} over {} seeds{}, profile {}{}: mean (5..95 %)\n\
             method            ATE rms mm            final drift mm        map rms mm            map p95 mm            scan offsets mm       rejected          best\n",
            self.scenario,
            self.seeds,
            seeds_from(self.first_seed),
            self.profile,
            calibrated_title(self.calibrated_on.as_deref())
        );
        let cell = |value: Option<Spread>, decimals| {
            value.map_or_else(
                || format!("{:<21}", "-"),
                |s| format!("{:<21}", s.cell(decimals)),
            )
        };
        for m in &self.methods {
            let _ = writeln!(
                out,
                "{:<17} {} {} {} {} {} {} {}",
                m.method.key(),
                cell(m.ate_rms_mm, 1),
                cell(m.final_drift_mm, 1),
                cell(m.map_rms_mm, 1),
                cell(m.map_p95_mm, 1),
                cell(m.scan_offsets_mm, 1),
                cell(m.rejected_scans, 1),
                m.best_in
            );
        }
        out
    }
}
