//! The reports as a person reads them in a terminal: the paper's table beside ours, the
//! stairs' steps, and the mapping methods side by side.

use std::fmt::Write;

use crawler_robot::mapper::MappingMethod;

use super::{MappingReport, SensingReport, StairsResult};

/// A value with `decimals`, or `-` when there is none.
fn show(value: Option<f64>, decimals: usize) -> String {
    value.map_or_else(|| "-".to_owned(), |v| format!("{v:.decimals$}"))
}

impl SensingReport {
    /// The paper-style table and the run's figures.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let h = &self.header;
        let _ = writeln!(
            out,
            "{}: {} scans, {} points, {} error-code beams, {:.1} s simulated (seed {}, noise {})",
            h.scenario, h.scans, h.points, self.error_beams, h.sim_time_s, h.seed, h.noise
        );
        if !self.reference_points.is_empty() {
            let _ = match self.distance_origin_in_base_m {
                Some([x, y, z]) => writeln!(
                    out,
                    "distances from ({x:.4}, {y:.4}, {z:.4}) m in base_link; planes: fitted \
                     faces intersected; cloud: the point read off the cloud; grazing face: \
                     the nearest point on the most obliquely seen face"
                ),
                None => writeln!(
                    out,
                    "distances from the sensor; planes: fitted faces intersected; cloud: the \
                     point read off the cloud; grazing face: the nearest point on the most \
                     obliquely seen face"
                ),
            };
            let _ = writeln!(
                out,
                "point  kind    actual mm  planes mm  error mm  ratio %  3D mm | cloud mm  ratio % | grazing face mm  ratio % | incidence deg | paper: actual  measured  ratio % | paper matches"
            );
            for row in &self.reference_points {
                let paper = row.paper.map_or_else(
                    || "-".to_owned(),
                    |p| {
                        format!(
                            "{:8.1}  {:8.1}  {:7.1}",
                            p.actual_mm, p.measured_mm, p.error_ratio_pct
                        )
                    },
                );
                let d = &row.row.distances;
                let (cloud_mm, cloud_pct) = row.cloud_point.as_ref().map_or((None, None), |c| {
                    (Some(c.distances.measured_mm), c.distances.error_ratio_pct)
                });
                let grazing = row.grazing_face_reading();
                let (grazing_mm, grazing_pct) = grazing.map_or((None, None), |g| {
                    (
                        Some(g.point.distances.measured_mm),
                        g.point.distances.error_ratio_pct,
                    )
                });
                let matches = row
                    .paper_match
                    .as_ref()
                    .map_or_else(|| "-".to_owned(), ToString::to_string);
                let incidence = row
                    .incidence_deg
                    .iter()
                    .map(|a| format!("{a:.0}"))
                    .collect::<Vec<_>>()
                    .join("/");
                let _ = writeln!(
                    out,
                    "{:<6} {:<7} {:9.1}  {:9.1}  {:8.1}  {:>7}  {:5.1} | {:>8}  {:>7} | {:>15}  {:>7} | {:>13} | {paper} | {matches}",
                    row.row.name,
                    row.feature.to_string(),
                    d.actual_mm,
                    d.measured_mm,
                    d.error_mm,
                    show(d.error_ratio_pct, 2),
                    row.row.position_error_mm,
                    show(cloud_mm, 1),
                    show(cloud_pct, 2),
                    show(grazing_mm, 1),
                    show(grazing_pct, 2),
                    incidence
                );
            }
            let s = &self.summary;
            let _ = writeln!(
                out,
                "error ratio: planes max {} %, mean {} %; cloud max {} %, mean {} %; grazing face max {} %, mean {} % (paper: max {} %, mean {} %); largest 3D error {} mm",
                show(s.max_error_ratio_pct, 2),
                show(s.mean_error_ratio_pct, 2),
                show(s.cloud_point_max_error_ratio_pct, 2),
                show(s.cloud_point_mean_error_ratio_pct, 2),
                show(s.grazing_face_max_error_ratio_pct, 2),
                show(s.grazing_face_mean_error_ratio_pct, 2),
                show(s.paper_max_error_ratio_pct, 2),
                show(s.paper_mean_error_ratio_pct, 2),
                show(s.max_position_error_mm, 2)
            );
        }
        for excluded in &self.excluded_reference_points {
            let _ = writeln!(
                out,
                "point {} not measured: {}",
                excluded.name, excluded.reason
            );
        }
        if let Some(stairs) = &self.stairs {
            if self.stairs_tilt_sweep.is_some() {
                out.push_str("stairs from the vertical sweep (the paper's Fig. 4):\n");
            }
            out.push_str(&stairs.table());
        }
        if let Some(stairs) = &self.stairs_tilt_sweep {
            out.push_str("stairs from the tilt sweep:\n");
            out.push_str(&stairs.table());
        }
        if let Some(e) = &self.surface_error {
            let _ = writeln!(
                out,
                "cloud against the true surfaces: {} points, rms {:.1} mm, p95 {:.1} mm, max \
                 {:.1} mm, {:.1} % within 10 mm",
                e.points, e.rms_mm, e.p95_mm, e.max_mm, e.within_10mm_pct
            );
        }
        out
    }
}

impl StairsResult {
    /// The steps as a table.
    pub fn table(&self) -> String {
        let cell = |v: Option<f64>| v.map_or("      -".to_owned(), |v| format!("{v:7.1}"));
        let mut out = format!(
            "step  rise mm  error  run mm  error   (true rise {:.0} mm, run {:.0} mm)\n",
            self.true_rise_mm, self.true_run_mm
        );
        for s in &self.steps {
            let _ = writeln!(
                out,
                "{:<4} {} {} {} {}",
                s.step,
                cell(s.rise_mm),
                cell(s.rise_error_mm),
                cell(s.run_mm),
                cell(s.run_error_mm)
            );
        }
        let _ = writeln!(
            out,
            "largest step error {} mm",
            show(self.max_abs_error_mm, 1)
        );
        out
    }
}

impl MappingReport {
    /// The methods side by side, the obstacle faces of the paper's method, and the order.
    pub fn table(&self) -> String {
        let h = &self.header;
        let mut out = format!(
            "{}: {} scans, {:.1} s simulated (seed {}, noise {})\n\
             method            ATE rms mm  final drift mm  map rms mm  map p95 mm  offsets mm  registered  rejected\n",
            h.scenario, h.scans, h.sim_time_s, h.seed, h.noise
        );
        for method in MappingMethod::ALL {
            if let Some(m) = self.mapping.get(&method) {
                let figure = |value: Option<f64>, width: usize| {
                    value.map_or_else(|| format!("{:>width$}", "-"), |v| format!("{v:width$.1}"))
                };
                let truth = m.truth.as_ref();
                let _ = writeln!(
                    out,
                    "{:<17} {}  {}  {}  {}  {}  {:10}  {:8}",
                    method.key(),
                    figure(truth.map(|t| t.ate_rms_mm), 10),
                    figure(truth.map(|t| t.final_drift_mm), 14),
                    figure(truth.map(|t| t.map_rms_mm), 10),
                    figure(truth.map(|t| t.map_p95_mm), 10),
                    figure(m.map_score.scan_offset_rms_mm, 10),
                    m.registered_scans,
                    m.rejected_scans
                );
            }
        }
        let _ = writeln!(
            out,
            "offsets mm: how far apart the scans put the same surface, scored without the truth as on the robot"
        );
        let faces = self
            .mapping
            .get(&MappingMethod::IcpInterpolated)
            .and_then(|m| m.truth.as_ref());
        if let Some(truth) = faces {
            let _ = writeln!(
                out,
                "obstacle faces (icp_interpolated): offset mm / angle deg"
            );
            for face in &truth.obstacle_faces {
                let _ = match (face.offset_mm, face.angle_deg) {
                    (Some(offset), None) => writeln!(
                        out,
                        "  {:<12} {:7.1} / -      ({} points, too few lines across it to orient it)",
                        face.face, offset, face.points
                    ),
                    (Some(offset), Some(angle)) => writeln!(
                        out,
                        "  {:<12} {:7.1} / {:5.2}  ({} points)",
                        face.face, offset, angle, face.points
                    ),
                    _ => writeln!(
                        out,
                        "  {:<12} not measured: {}",
                        face.face,
                        face.missing.as_deref().unwrap_or("?")
                    ),
                };
            }
        }
        if self.mapping.values().all(|m| m.truth.is_none()) {
            let _ = writeln!(
                out,
                "no ground truth: the trajectories and maps are not measured against it"
            );
            return out;
        }
        let order: Vec<&str> = self.ate_order.iter().map(|m| m.key()).collect();
        let _ = writeln!(out, "by ATE, best first: {}", order.join(", "));
        out
    }
}
