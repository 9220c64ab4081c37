//! `twin replay`: a run's cloud and report recomputed from its folder alone (the header of
//! `report.json` and `scans.jsonl`), no robot involved: the same evaluation as the run, so
//! the same numbers. The scans can also be played into run sinks (a recording, a bag) as
//! the run's own sinks saw them, each at its time.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crawler_robot::time::Timestamp;

use crawler_sim::scenario::Scenario;
use nalgebra::Isometry3;

use super::RunDir;
use crate::error::{Error, Result};
use crate::evaluation::Evaluation;
use crate::experiment::{RunEnd, RunSink, Sinks};
use crate::formats::{RunHeader, RunReport, ScanLine, read_scan_log};
use crate::session::{Loaded, RunKind, RunObserver, RunRecord, RunStart, run_kind};

/// Opens the sinks of a replay of `loaded`'s run.
pub type ReplaySinks<'a> = &'a dyn Fn(&Loaded) -> Result<Vec<Box<dyn RunSink>>>;

/// Reads the run folder `dir` and writes `dir/replay/{report.json, cloud.ply}` (and, for a
/// mapping run, the trajectories); returns the report and that folder.
pub fn replay(dir: &Path) -> Result<(RunReport, PathBuf)> {
    replay_into(dir, None)
}

/// [`replay`], with the scans also played into the sinks `sinks` opens (with the
/// scenario and the robot the run names): each scan at its time, the robot drawn where
/// it estimated itself, then the evaluation, as at the end of a run.
pub fn replay_into(dir: &Path, sinks: Option<ReplaySinks<'_>>) -> Result<(RunReport, PathBuf)> {
    let wall = Instant::now();
    let report_path = dir.join("report.json");
    let mut header = RunHeader::read(&report_path)?;
    let scenario = Scenario::read_file(&header.scenario_file)?;
    let scans_path = dir.join("scans.jsonl");
    let lines = read_scan_log(
        BufReader::new(File::open(&scans_path).map_err(Error::io("opening", &scans_path))?),
        &scans_path.display().to_string(),
    )?;
    // A log cut at a line's end parses whole: only the report's count shows what is gone.
    if lines.len() != header.scans {
        return Err(Error::format(
            scans_path.display(),
            format!(
                "holds {} scans where the run's report.json counts {}: the log was cut short, \
                 or belongs to another run",
                lines.len(),
                header.scans
            ),
        ));
    }
    let out = RunDir::create(&dir.join("replay"))?;
    header.wall_time_s = 0.0;
    // The run went on past its last scan (the arm parked, the tracks stopped) to the end
    // its report gives.
    let last_scan = lines.last().map(ScanLine::first_beam).unwrap_or_default();
    let end = Duration::try_from_secs_f64(header.sim_time_s)
        .map(Timestamp::from_duration)
        .unwrap_or_default()
        .max(last_scan);
    // A mapping run's map frame is the run's, kept in its report; a sensing run's
    // evaluation places each scan by its own truth and uses none.
    let world_from_map = if scenario.mapping.is_none() {
        Isometry3::identity()
    } else {
        match RunReport::read(&report_path)? {
            RunReport::Mapping(report) => report.map_origin_in_world.to_isometry(),
            RunReport::Sensing(_) => {
                return Err(Error::format(
                    report_path.display(),
                    "the scenario is a mapping run, the report a sensing run's",
                ));
            }
        }
    };
    let played = sinks
        .map(|open| play(scenario.clone(), &lines, &world_from_map, open))
        .transpose()?;
    let evaluated = Evaluation::of_run(&scenario, &lines, &world_from_map, header).and_then(
        |mut evaluation| {
            evaluation.header_mut().wall_time_s = wall.elapsed().as_secs_f64();
            out.write(&evaluation)?;
            Ok(evaluation)
        },
    );
    let evaluation = match evaluated {
        Ok(evaluation) => evaluation,
        Err(err) => {
            if let Some(played) = played {
                played.sinks.failed(&err);
            }
            return Err(err);
        }
    };
    let report = evaluation.report();
    if let Some(Played {
        loaded,
        kind,
        sinks,
    }) = played
    {
        let record = RunRecord {
            kind,
            end,
            lines,
            true_start: None,
            warnings: Vec::new(),
            link_summary: None,
            arm_contacts: None,
            planned_views: None,
            traverse: None,
        };
        sinks.finish(&RunEnd {
            loaded: &loaded,
            record: &record,
            evaluation: &evaluation,
            report: &report,
        })?;
    }
    Ok((report, out.path().to_owned()))
}

/// A run played into its sinks, to be finished with its evaluation.
struct Played {
    loaded: Loaded,
    kind: RunKind,
    sinks: Sinks,
}

/// Opens the sinks of `scenario`'s run and plays `lines` into them, as the robot's own
/// (it reported no true pose).
fn play(
    scenario: Scenario,
    lines: &[ScanLine],
    world_from_map: &Isometry3<f64>,
    open: ReplaySinks<'_>,
) -> Result<Played> {
    let loaded = Loaded::new(scenario)?;
    let kind = run_kind(&loaded)?;
    let mut sinks = Sinks(open(&loaded)?);
    sinks.started(&RunStart {
        scenario: &loaded.scenario,
        world_from_map: *world_from_map,
        has_truth: false,
    });
    for line in lines {
        match line.to_recorded() {
            Ok(scan) => sinks.scan(&scan),
            Err(err) => {
                sinks.failed(&err);
                return Err(err);
            }
        }
    }
    Ok(Played {
        loaded,
        kind,
        sinks,
    })
}
