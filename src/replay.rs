//! `twin replay`: the cloud and the report of a run, recomputed from its scans alone.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use anyhow::Context;
use crawler_sim::scenario::Scenario;

use crate::run::scan_log::{self, StoredPose};
use crate::run::{RunMeta, analyse};

/// Reads `dir/report.json` (for the scenario, seed and noise) and `dir/scans.jsonl`, and
/// writes `dir/replay/{report.json, cloud.ply}`.
pub fn run(dir: &Path) -> anyhow::Result<()> {
    let report_path = dir.join("report.json");
    let report: serde_json::Value = serde_json::from_reader(BufReader::new(
        File::open(&report_path).with_context(|| format!("opening {}", report_path.display()))?,
    ))
    .with_context(|| format!("{}: not a run report", report_path.display()))?;
    let field = |name: &str| {
        report
            .get(name)
            .with_context(|| format!("{}: no field '{name}'", report_path.display()))
    };
    let scenario_file = field("scenario_file")?
        .as_str()
        .with_context(|| format!("{}: scenario_file is not a string", report_path.display()))?
        .to_owned();
    let seed = field("seed")?.as_u64().unwrap_or_default();
    let noise = match field("noise")?.as_str() {
        Some("none") => "none",
        _ => "default",
    };
    let sim_time_s = field("sim_time_s")?.as_f64().unwrap_or_default();
    let scenario = Scenario::read_file(&scenario_file)?;
    let scans_path = dir.join("scans.jsonl");
    let lines = scan_log::read(
        BufReader::new(
            File::open(&scans_path).with_context(|| format!("opening {}", scans_path.display()))?,
        ),
        &scans_path.display().to_string(),
    )?;
    let wall = std::time::Instant::now();
    let meta = RunMeta {
        scenario_file,
        seed,
        noise,
        sim_time_s,
    };
    let out = dir.join("replay");
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    if let Some(spec) = &scenario.mapping {
        let origin: StoredPose = serde_json::from_value(field("map_origin_in_world")?.clone())
            .with_context(|| format!("{}: map_origin_in_world", report_path.display()))?;
        let mut report = crate::mapping_run::analyse(
            &scenario,
            spec,
            &lines,
            &origin.to_isometry(),
            &meta,
            &out,
            &crate::recording::Recording::disabled(),
        )?;
        report.header.wall_time_s = wall.elapsed().as_secs_f64();
        crate::mapping_run::write_report(&report, &out)?;
        out!("{}", crate::mapping_run::table(&report));
        outln!(
            "wrote {}/{{report.json, cloud.ply, trajectory_*.tum}}",
            out.display()
        );
        return Ok(());
    }
    let analysis = analyse(&scenario, &lines, &meta, 0.0)?;
    let mut analysis = analysis;
    analysis.report.header.wall_time_s = wall.elapsed().as_secs_f64();
    analysis.write(&out)?;
    out!("{}", analysis.report.table());
    outln!("wrote {}/{{report.json, cloud.ply}}", out.display());
    Ok(())
}
