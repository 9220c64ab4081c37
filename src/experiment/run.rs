//! Running an experiment: the one path from a scenario to its report, for the twin and the
//! drivers, sensing and mapping alike: the session drives the robot while the scan log,
//! the recording and the ROS 2 bag observe it, then the evaluation measures the lines it yields and the
//! outputs are written.

use std::time::Instant;

use crawler_sim::SimBackend;

use super::{Backend, Experiment, Outputs, RunOutcome};
use crate::error::{Error, Result};
use crate::evaluation::{evaluate_mapping, evaluate_sensing, laser_gap_warnings};
use crate::formats::{NoiseLabel, RunHeader, RunReport};
use crate::outputs::recording::Framing;
use crate::outputs::{McapObserver, Recording, RecordingObserver, RunDir, ScanLogFile};
use crate::session::{RunKind, RunRecord, connect, run_kind, run_session};

impl Experiment {
    /// Runs the experiment on the twin, writing nothing: the report and the scan lines.
    pub fn run_twin(&self) -> Result<RunOutcome> {
        self.run(&Backend::Twin, &Outputs::default())
    }

    /// Runs the experiment on `backend`, writing `outputs` as it goes. A run that fails
    /// part-way leaves its scan log and recording, the recording ending with the error.
    pub fn run(&self, backend: &Backend, outputs: &Outputs) -> Result<RunOutcome> {
        let wall = Instant::now();
        let loaded = self.loaded();
        let scenario = &loaded.scenario;
        let kind = run_kind(loaded)?;
        if let (
            RunKind::Mapping,
            Backend::Hardware {
                truth_log: None, ..
            },
        ) = (kind, backend)
        {
            return Err(Error::MissingTruth(format!(
                "{}: the mapping report measures trajectories and maps against the ground \
                 truth; on the virtual hardware give --truth with the file of `twin serve \
                 --truth-log`",
                self.scenario_file()
            )));
        }
        let recording = Recording::open(&outputs.record, &scenario.name)?;
        recording.log_scene(scenario);
        let mut warnings = recording.log_robot_model(&loaded.description);
        recording.send_layout(&Framing::of(scenario), kind == RunKind::Mapping);
        let outcome = self.drive_and_report(backend, outputs, &recording, wall, &mut warnings);
        match outcome {
            Ok(outcome) => {
                recording.finish()?;
                Ok(RunOutcome {
                    warnings,
                    ..outcome
                })
            }
            Err(err) => {
                // The recording keeps what the run did, and says how it ended.
                recording.log_report_text(&scenario.name, &format!("the run failed: {err}\n"));
                // The run's error is the one to report; the recording's would hide it.
                let _ = recording.finish();
                Err(err)
            }
        }
    }

    fn drive_and_report(
        &self,
        backend: &Backend,
        outputs: &Outputs,
        recording: &Recording,
        wall: Instant,
        warnings: &mut Vec<String>,
    ) -> Result<RunOutcome> {
        let loaded = self.loaded();
        let scenario = &loaded.scenario;
        let dir = outputs.dir.as_deref().map(RunDir::create).transpose()?;
        let log = dir
            .as_ref()
            .map(|dir| ScanLogFile::create(&dir.file("scans.jsonl")))
            .transpose()?;
        let recorder = RecordingObserver::new(
            recording,
            &loaded.description,
            &loaded.arm,
            loaded.base_from_imu()?,
        );
        let mcap = outputs
            .mcap
            .as_deref()
            .map(|path| {
                McapObserver::create(
                    path,
                    &loaded.description,
                    &loaded.arm,
                    loaded.base_from_imu()?,
                )
            })
            .transpose()?;
        let mut observers = ((log, recorder), mcap);
        let (record, noise, robot_errors): (RunRecord, NoiseLabel, _) = match backend {
            Backend::Twin => {
                let mut robot = SimBackend::from_scenario(
                    scenario,
                    &loaded.description,
                    self.seed(),
                    self.noise(),
                )?;
                (
                    run_session(loaded, &mut robot, None, &mut observers)?,
                    NoiseLabel::of_twin(self.noise()),
                    Some(Box::new(robot.errors().clone())),
                )
            }
            Backend::Hardware { devices, truth_log } => {
                let mut robot = connect(devices)?;
                (
                    run_session(loaded, &mut robot, truth_log.as_deref(), &mut observers)?,
                    NoiseLabel::of_device(truth_log.is_some()),
                    None,
                )
            }
        };
        let ((log, recorder), mut mcap) = observers;
        recorder.finish();
        if let Some(log) = log {
            log.finish(&record.lines)?;
        }
        warnings.extend(record.close_warning.clone());
        warnings.extend(laser_gap_warnings(&record.lines));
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
        };
        let report = match (record.kind, &scenario.mapping) {
            (RunKind::Mapping, Some(spec)) => {
                let mut evaluation = evaluate_mapping(
                    scenario,
                    spec,
                    &record.lines,
                    &record.world_from_map(loaded),
                    header,
                )?;
                evaluation.report.header.wall_time_s = wall.elapsed().as_secs_f64();
                if let Some(dir) = &dir {
                    dir.write_mapping(&evaluation)?;
                }
                recording.log_mapping(&evaluation);
                if let Some(mcap) = mcap.take() {
                    mcap.finish(&record.lines, Some(&evaluation), record.end)?;
                }
                RunReport::Mapping(Box::new(evaluation.report))
            }
            _ => {
                let mut evaluation = evaluate_sensing(scenario, &record.lines, header)?;
                evaluation.report.header.wall_time_s = wall.elapsed().as_secs_f64();
                if let Some(dir) = &dir {
                    dir.write_sensing(&evaluation)?;
                }
                recording.log_references(record.end, &evaluation.report.reference_points);
                if let Some(mcap) = mcap.take() {
                    mcap.finish(&record.lines, None, record.end)?;
                }
                RunReport::Sensing(Box::new(evaluation.report))
            }
        };
        recording.log_report_text(&scenario.name, &report.table());
        Ok(RunOutcome {
            report,
            lines: record.lines,
            link_summary: record.link_summary,
            warnings: Vec::new(),
        })
    }
}
