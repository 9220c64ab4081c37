//! `twin replay`: a run's cloud and report recomputed from its folder alone (the header of
//! `report.json` and `scans.jsonl`), no robot involved: the same evaluation as the run, so
//! the same numbers.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crawler_sim::scenario::Scenario;
use nalgebra::Isometry3;

use super::RunDir;
use crate::error::{Error, Result};
use crate::evaluation::Evaluation;
use crate::formats::{RunHeader, RunReport, read_scan_log};

/// Reads the run folder `dir` and writes `dir/replay/{report.json, cloud.ply}` (and, for a
/// mapping run, the trajectories); returns the report and that folder.
pub fn replay(dir: &Path) -> Result<(RunReport, PathBuf)> {
    let wall = Instant::now();
    let report_path = dir.join("report.json");
    let mut header = RunHeader::read(&report_path)?;
    let scenario = Scenario::read_file(&header.scenario_file)?;
    let scans_path = dir.join("scans.jsonl");
    let lines = read_scan_log(
        BufReader::new(File::open(&scans_path).map_err(Error::io("opening", &scans_path))?),
        &scans_path.display().to_string(),
    )?;
    let out = RunDir::create(&dir.join("replay"))?;
    header.wall_time_s = 0.0;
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
    let mut evaluation = Evaluation::of_run(&scenario, &lines, &world_from_map, header)?;
    evaluation.header_mut().wall_time_s = wall.elapsed().as_secs_f64();
    out.write(&evaluation)?;
    let report = evaluation.report();
    Ok((report, out.path().to_owned()))
}
