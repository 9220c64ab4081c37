//! Running an experiment: the one path from a scenario to its report, for the twin and the
//! drivers, sensing and mapping alike: the session drives the robot while the sinks
//! observe it, then the evaluation measures the lines it yields and each sink is told how
//! the run ended.

use std::time::Instant;

use crawler_sim::SimBackend;

use super::sink::Sinks;
use super::{Backend, Experiment, RunEnd, RunOutcome, RunSink};
use crate::error::Result;
use crate::evaluation::{Evaluation, laser_gap_warnings};
use crate::formats::{NoiseLabel, RunHeader};
use crate::session::{RunRecord, connect, run_session};

impl Experiment {
    /// Runs the experiment on the twin, writing nothing: the report and the scan lines.
    pub fn run_twin(&self) -> Result<RunOutcome> {
        self.run(&Backend::Twin, Vec::new())
    }

    /// Runs the experiment on `backend`, each of `sinks` seeing it as it goes and told how
    /// it ended. A run that fails part-way leaves what the sinks wrote (the scan log, the
    /// recording ending with the error).
    pub fn run(&self, backend: &Backend, sinks: Vec<Box<dyn RunSink>>) -> Result<RunOutcome> {
        let wall = Instant::now();
        let mut sinks = Sinks(sinks);
        let (record, evaluation) = match self.drive_and_evaluate(backend, &mut sinks, wall) {
            Ok(done) => done,
            Err(err) => {
                sinks.failed(&err);
                return Err(err);
            }
        };
        let report = evaluation.report();
        let mut warnings = sinks.warnings();
        sinks.finish(&RunEnd {
            loaded: self.loaded(),
            record: &record,
            evaluation: &evaluation,
            report: &report,
        })?;
        warnings.extend(record.warnings.iter().cloned());
        warnings.extend(laser_gap_warnings(&record.lines));
        Ok(RunOutcome {
            report,
            lines: record.lines,
            link_summary: record.link_summary,
            warnings,
        })
    }

    /// Drives the robot of `backend` through the session, `sinks` observing, and
    /// evaluates what it recorded; the wall time is counted from `wall`.
    fn drive_and_evaluate(
        &self,
        backend: &Backend,
        sinks: &mut Sinks,
        wall: Instant,
    ) -> Result<(RunRecord, Evaluation)> {
        let loaded = self.loaded();
        let scenario = &loaded.scenario;
        let (record, noise, robot_errors) = match backend {
            Backend::Twin => {
                let mut robot = SimBackend::from_scenario(
                    scenario,
                    &loaded.description,
                    self.seed(),
                    self.noise(),
                )?;
                (
                    run_session(loaded, &mut robot, None, sinks)?,
                    NoiseLabel::of_twin(self.noise()),
                    Some(Box::new(robot.errors().clone())),
                )
            }
            Backend::Hardware { devices, truth_log } => {
                let mut robot = connect(devices)?;
                (
                    run_session(loaded, &mut robot, truth_log.as_deref(), sinks)?,
                    NoiseLabel::of_device(truth_log.is_some()),
                    None,
                )
            }
        };
        // The counts are the evaluation's, the wall time is known once it is done.
        let header = RunHeader {
            scenario: scenario.name.clone(),
            scenario_file: self.scenario_file().to_owned(),
            seed: self.seed(),
            noise,
            profile: scenario.profile.name,
            robot_errors,
            calibration: loaded.calibration,
            sim_time_s: record.end.as_secs_f64(),
            wall_time_s: 0.0,
            scans: 0,
            points: 0,
            arm_contacts: record.arm_contacts.clone(),
            planned_views: record.planned_views.clone(),
        };
        let mut evaluation = Evaluation::of_run(
            scenario,
            &record.lines,
            &record.world_from_map(loaded),
            header,
        )?;
        evaluation.header_mut().wall_time_s = wall.elapsed().as_secs_f64();
        Ok((record, evaluation))
    }
}
