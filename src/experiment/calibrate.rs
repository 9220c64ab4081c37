//! `twin calibrate`: this robot's kinematic errors fitted from a sensing run of a known
//! scene (its folder: `report.json` names the scenario, `scans.jsonl` holds the scans), so
//! that its points lie on the scene's faces; the calibration written beside the run, and
//! the run evaluated again with it, as eq. (1) will compute with it.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use crawler_robot::calibration::{
    CalibrationConfig, CalibrationFit, CalibrationScan, corrected_tilt, fit_calibration,
};
use crawler_robot::description::RobotDescription;
use crawler_robot::kinematics::ArmJoints;
use crawler_sim::scenario::Scenario;

use crate::error::{Error, Result};
use crate::evaluation::evaluate_sensing;
use crate::formats::report::SensingReport;
use crate::formats::{RunHeader, ScanLine, StoredPose, read_scan_log};
use crate::truth::{MapTruth, nominal_start};

/// What a calibration gave.
#[derive(Debug, Clone)]
pub struct CalibrationOutcome {
    /// The fit.
    pub fit: CalibrationFit,
    /// The run's report as it was.
    pub before: SensingReport,
    /// The run's report with eq. (1) computed with the calibration.
    pub after: SensingReport,
    /// Where the calibration was written.
    pub file: PathBuf,
}

/// `lines` with eq. (1)'s transforms recomputed under the fitted calibration.
fn recomputed(
    lines: &[ScanLine],
    description: &RobotDescription,
    fit: &CalibrationFit,
) -> Result<Vec<ScanLine>> {
    let arm = fit.calibration.arm(description)?;
    let imu_from_sensor = fit.calibration.imu_from_sensor();
    lines
        .iter()
        .map(|line| {
            let mut line = line.clone();
            let joints = ArmJoints::from_array(line.joints_rad);
            line.base_from_laser = StoredPose::from_isometry(&arm.base_from_laser(joints));
            let tilt = corrected_tilt(&line.tilt, &imu_from_sensor);
            let map_from_base = line.map_from_base.to_isometry();
            // Keep the odometry part (none in a sensing run), replace the tilt.
            let corrected = nalgebra::Isometry3::from_parts(
                map_from_base.translation,
                tilt.map_from_base().rotation,
            );
            line.tilt = tilt;
            line.map_from_base = StoredPose::from_isometry(&corrected);
            line.range_offset_m = fit.calibration.range_offset_m;
            Ok(line)
        })
        .collect()
}

/// Fits the kinematic calibration of the robot that took `lines`, a sensing run of the
/// known scene of `scenario` (placed at its nominal start), so its points lie on the
/// scene's faces. The one fit `twin calibrate` and a calibrated study make.
pub fn fit_run_calibration(
    scenario: &Scenario,
    description: &RobotDescription,
    lines: &[ScanLine],
) -> Result<CalibrationFit> {
    if scenario.mapping.is_some() {
        return Err(Error::format(
            scenario.source.display(),
            "a calibration needs a sensing run of a known scene, not a mapping run",
        ));
    }
    let scans = lines
        .iter()
        .map(|line| {
            Ok(CalibrationScan {
                scan: line.to_recorded()?.scan,
                joints: ArmJoints::from_array(line.joints_rad),
                tilt: line.tilt,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let faces = MapTruth::from_start(&nominal_start(scenario)).scene_faces(scenario)?;
    Ok(fit_calibration(
        description,
        &scans,
        &faces,
        &CalibrationConfig::default(),
    )?)
}

/// Fits the calibration of the robot that ran the sensing run in `dir`, writes it to
/// `dir/calibration.toml`, and evaluates the run again with it.
pub fn calibrate(dir: &Path) -> Result<CalibrationOutcome> {
    let report_path = dir.join("report.json");
    let header = RunHeader::read(&report_path)?;
    let scenario = Scenario::read_file(&header.scenario_file)?;
    let description = RobotDescription::read_file(scenario.urdf_path())?;
    let scans_path = dir.join("scans.jsonl");
    let lines = read_scan_log(
        BufReader::new(File::open(&scans_path).map_err(Error::io("opening", &scans_path))?),
        &scans_path.display().to_string(),
    )?;
    let fit = fit_run_calibration(&scenario, &description, &lines)?;
    let file = dir.join("calibration.toml");
    fit.calibration.write(
        &file,
        &format!(
            "The kinematic calibration of the robot of {}, fitted from {} scans of {} ({} \
             points): RMS point-to-plane distance {:.2} mm -> {:.2} mm.\nLoad it with `twin \
             run --calibration {}`.",
            dir.display(),
            lines.len(),
            scenario.name,
            fit.points,
            fit.rms_before_mm,
            fit.rms_after_mm,
            file.display()
        ),
    )?;
    let before = evaluate_sensing(&scenario, &lines, header.clone())?.report;
    let mut calibrated_header = header;
    calibrated_header.calibration = Some(fit.calibration);
    let after = evaluate_sensing(
        &scenario,
        &recomputed(&lines, &description, &fit)?,
        calibrated_header,
    )?
    .report;
    Ok(CalibrationOutcome {
        fit,
        before,
        after,
        file,
    })
}
