//! From recorded scans to the cloud and the report: shared by `twin run` and `twin replay`,
//! so a replay gives the very same numbers.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::Context;
use crawler_robot::cloud::{PointCloud, write_ply};
use crawler_robot::sensing::scan_points;
use crawler_sim::scenario::Scenario;
use nalgebra::{Point3, Vector3};

use super::evaluate::evaluate_references;
use super::report::{Report, RunHeader, Summary};
use super::scan_log::ScanLine;
use super::stairs::evaluate_stairs;
use super::truth::MapTruth;

/// What a run was, beside its scans.
#[derive(Debug, Clone)]
pub struct RunMeta {
    pub scenario_file: String,
    pub seed: u64,
    pub noise: &'static str,
    pub sim_time_s: f64,
}

/// The cloud and the report of a run.
#[derive(Debug)]
pub struct Analysis {
    pub cloud: PointCloud,
    pub report: Report,
}

/// Builds the cloud from `lines` by eq. (1) and evaluates it against the ground truth the
/// lines carry. Lines without truth (a run on the real robot, or through the virtual
/// hardware) are evaluated as if the robot stood where the scenario places it: its
/// nominal start pose stands in for the true one.
pub fn analyse(
    scenario: &Scenario,
    lines: &[ScanLine],
    meta: &RunMeta,
    wall_time_s: f64,
) -> anyhow::Result<Analysis> {
    let mut cloud = PointCloud::new();
    let mut error_beams = 0;
    let mut measured_origins = Vector3::zeros();
    let mut true_origins = Vector3::zeros();
    let mut truth_start = None;
    for line in lines {
        let scan = line.to_recorded()?;
        let (points, stats) = scan_points(
            &scan.scan,
            scan.index,
            &scan.map_from_base,
            &scan.base_from_laser,
        );
        cloud.extend(points);
        error_beams += stats.error_codes;
        measured_origins += scan.map_from_laser().translation.vector;
        match line.truth {
            Some(truth) => {
                truth_start.get_or_insert(truth.world_from_base.to_isometry());
                true_origins += truth.world_from_laser.to_isometry().translation.vector;
            }
            None => {
                let nominal = MapTruth::from_start(&nominal_start(scenario)).world_from_map;
                truth_start.get_or_insert(nominal_start(scenario));
                true_origins += (nominal * scan.map_from_laser()).translation.vector;
            }
        }
    }
    let count = lines.len().max(1) as f64;
    let measured_origin = Point3::from(measured_origins / count);
    let true_origin = Point3::from(true_origins / count);
    let truth = MapTruth::from_start(&truth_start.unwrap_or_else(nalgebra::Isometry3::identity));

    let references = evaluate_references(scenario, &truth, &cloud, &true_origin, &measured_origin)?;
    let stairs = scenario
        .stairs
        .as_ref()
        .map(|spec| evaluate_stairs(scenario, spec, &truth, &cloud))
        .transpose()?;
    let summary = Summary::new(&references.rows, references.excluded.len());
    let mut header = RunHeader::new(&scenario.name, meta, lines.len(), cloud.len());
    header.wall_time_s = wall_time_s;
    let report = Report {
        header,
        error_beams,
        reference_points: references.rows,
        excluded_reference_points: references.excluded,
        summary,
        stairs,
    };
    Ok(Analysis { cloud, report })
}

/// base_link where the scenario places the robot (before it settles).
pub fn nominal_start(scenario: &Scenario) -> nalgebra::Isometry3<f64> {
    let [x, y, z] = scenario.robot.position_m;
    let [roll, pitch, yaw] = scenario.robot.rpy_deg.map(f64::to_radians);
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(x, y, z),
        nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

impl Analysis {
    /// Writes `report.json` and `cloud.ply` into `out`.
    pub fn write(&self, out: &Path) -> anyhow::Result<()> {
        let report_path = out.join("report.json");
        let file = File::create(&report_path)
            .with_context(|| format!("creating {}", report_path.display()))?;
        serde_json::to_writer_pretty(BufWriter::new(file), &self.report)
            .with_context(|| format!("writing {}", report_path.display()))?;
        let cloud_path = out.join("cloud.ply");
        let file = File::create(&cloud_path)
            .with_context(|| format!("creating {}", cloud_path.display()))?;
        write_ply(&self.cloud, BufWriter::new(file))
            .with_context(|| format!("writing {}", cloud_path.display()))?;
        Ok(())
    }
}
