//! A run's evaluation, sensing or mapping as its scenario says: the one place that
//! chooses, for a run, a replay and every output that writes what was measured.

use crawler_sim::scenario::Scenario;
use nalgebra::Isometry3;

use super::{MappingEvaluation, SensingEvaluation, evaluate_mapping, evaluate_sensing};
use crate::error::Result;
use crate::formats::{RunHeader, RunReport, ScanLine};

/// What a run measured: its report with the clouds, maps and trajectories behind it.
#[derive(Debug, Clone)]
pub enum Evaluation {
    /// A sensing run (the paper's standing sweeps).
    Sensing(Box<SensingEvaluation>),
    /// A mapping run (the paper's moving robot).
    Mapping(Box<MappingEvaluation>),
}

impl Evaluation {
    /// Evaluates `lines` as `scenario` asks: its `[mapping]` table makes it a mapping run
    /// with the map frame at `world_from_map`, else a sensing run (which places each scan
    /// by its own truth and does not use `world_from_map`). `header` describes the
    /// run; its scan and point counts are filled in here.
    pub fn of_run(
        scenario: &Scenario,
        lines: &[ScanLine],
        world_from_map: &Isometry3<f64>,
        header: RunHeader,
    ) -> Result<Self> {
        Ok(match &scenario.mapping {
            Some(spec) => Self::Mapping(Box::new(evaluate_mapping(
                scenario,
                spec,
                lines,
                world_from_map,
                header,
            )?)),
            None => Self::Sensing(Box::new(evaluate_sensing(scenario, lines, header)?)),
        })
    }

    /// The report, as `report.json` holds it.
    pub fn report(&self) -> RunReport {
        match self {
            Self::Sensing(evaluation) => RunReport::Sensing(Box::new(evaluation.report.clone())),
            Self::Mapping(evaluation) => RunReport::Mapping(Box::new(evaluation.report.clone())),
        }
    }

    /// The report's header.
    pub fn header_mut(&mut self) -> &mut RunHeader {
        match self {
            Self::Sensing(evaluation) => &mut evaluation.report.header,
            Self::Mapping(evaluation) => &mut evaluation.report.header,
        }
    }

    /// The mapping run's evaluation, if this is one.
    pub fn as_mapping(&self) -> Option<&MappingEvaluation> {
        match self {
            Self::Mapping(evaluation) => Some(evaluation),
            Self::Sensing(_) => None,
        }
    }

    /// The sensing run's evaluation, if this is one.
    pub fn as_sensing(&self) -> Option<&SensingEvaluation> {
        match self {
            Self::Sensing(evaluation) => Some(evaluation),
            Self::Mapping(_) => None,
        }
    }
}
