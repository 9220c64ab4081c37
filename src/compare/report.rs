//! What `twin compare` found, per rig: `compare.json` and the printed table.

use std::fmt::Write as _;

use serde::Serialize;

use super::rig::Rig;
use super::scans::TakenScans;
use super::stand::Stand;
use crate::evaluation::Coverage;
use crate::formats::NoiseLabel;
use crate::formats::report::{PlannedViews, SensingReport, StairsResult};

/// The whole comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file, as given.
    pub scenario_file: String,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Which readings were measured.
    pub noise: NoiseLabel,
    /// Spacing of the grid each face is sampled on, m.
    pub grid_m: f64,
    /// A grid point is covered by a measured point within this, m.
    pub radius_m: f64,
    /// Side of the density cells, m.
    pub density_cell_m: f64,
    /// The fraction of the standoff face a rig must cover to see it.
    pub seen_fraction: f64,
    /// The judged region of the world, [min, max], m.
    pub region_m: [[f64; 3]; 2],
    /// The face the standoff is about; `None` without `[compare.standoff]`.
    pub standoff_face: Option<String>,
    /// The face whose plane is the border; `None` without `[compare.standoff]`.
    pub border: Option<String>,
    /// Each rig, in the order asked.
    pub rigs: Vec<RigResult>,
}

/// One reference point as a rig measured it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceOutcome {
    /// The point's name.
    pub name: String,
    /// Whether the rig's cloud gave it (every face it lies on fitted).
    pub measured: bool,
    /// Its 3D error, mm, when measured.
    pub position_error_mm: Option<f64>,
    /// The paper's error ratio, %, when measured.
    pub error_ratio_pct: Option<f64>,
    /// Why not, when not measured.
    pub reason: Option<String>,
}

/// One stand of the standoff search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StandoffStep {
    /// How far behind the scenario's start, mm.
    pub backing_mm: f64,
    /// From the border to the robot's front, mm.
    pub border_distance_mm: f64,
    /// Fraction of the standoff face covered.
    pub covered: f64,
    /// Planned scans not taken (out of reach, or a link would be inside the scene).
    pub blocked_scans: usize,
}

/// One rig's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigResult {
    /// The rig.
    pub rig: Rig,
    /// Where its motion comes from.
    pub source: &'static str,
    /// Scans taken at the scenario's stand.
    pub scans: usize,
    /// Planned scans not taken there (out of reach, or a link would be inside the scene).
    pub blocked_scans: usize,
    /// Robot time of its scans, stop-scan-go, s.
    pub scan_time_s: f64,
    /// Valid points.
    pub points: usize,
    /// From the border to the robot's front at the scenario's stand, mm; `None` without a
    /// border.
    pub border_distance_mm: Option<f64>,
    /// Coverage and density of the region's faces.
    pub coverage: Coverage,
    /// The scenario's reference points.
    pub reference_points: Vec<ReferenceOutcome>,
    /// The stairs, when the scenario has them: for the arm with both kinds of sweep, its
    /// vertical sweep's (the paper's), as `twin run` reports them.
    pub stairs: Option<StairsResult>,
    /// The arm's tilt sweep's stairs, when it has both kinds of sweep.
    pub stairs_tilt_sweep: Option<StairsResult>,
    /// The largest border distance at which the rig still sees the standoff face, mm;
    /// `None` if it never does.
    pub standoff_mm: Option<f64>,
    /// Whether it still saw it at the farthest stand tried (the standoff is at least this).
    pub standoff_at_search_limit: bool,
    /// Every stand of the search, nearest first (none without a standoff).
    pub standoff_trace: Vec<StandoffStep>,
    /// Whether it took part in the standoff search (the planned arm does not: it plans
    /// afresh at each stand; no rig does without `[compare.standoff]`).
    pub standoff_searched: bool,
    /// The region's coverage as its scans went: after each, its end (s of the rig's time)
    /// and the fraction of the exposed grid covered.
    pub coverage_by_time: Vec<[f64; 2]>,
    /// Why the planned arm stopped taking views; absent for the other rigs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ended: Option<String>,
    /// The planned arm's views (as a planned run's `report.json` has them, its map's
    /// figures in the judged region); absent for the other rigs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planned_views: Option<PlannedViews>,
}

impl RigResult {
    /// The region's coverage after `time_s` of the rig's time (what its scans ended by
    /// then covered).
    pub fn covered_by(&self, time_s: f64) -> f64 {
        self.coverage_by_time
            .iter()
            .take_while(|[end_s, _]| *end_s <= time_s + 1e-9)
            .last()
            .map_or(0.0, |[_, covered]| *covered)
    }
}

impl RigResult {
    /// The result of `rig` from its scans at the scenario's stand, and its first step of
    /// the standoff search if there is one.
    pub fn new(
        rig: Rig,
        taken: &TakenScans,
        stand: &Stand,
        coverage: Coverage,
        report: &SensingReport,
        first: Option<StandoffStep>,
    ) -> Self {
        let measured = report.reference_points.iter().map(|r| ReferenceOutcome {
            name: r.row.name.clone(),
            measured: true,
            position_error_mm: Some(r.row.position_error_mm),
            error_ratio_pct: r.row.distances.error_ratio_pct,
            reason: None,
        });
        let excluded = report
            .excluded_reference_points
            .iter()
            .map(|e| ReferenceOutcome {
                name: e.name.clone(),
                measured: false,
                position_error_mm: None,
                error_ratio_pct: None,
                reason: Some(e.reason.clone()),
            });
        let mut reference_points: Vec<_> = measured.chain(excluded).collect();
        reference_points.sort_by(|a, b| a.name.cmp(&b.name));
        Self {
            rig,
            source: rig.source(),
            scans: taken.lines.len(),
            blocked_scans: taken.blocked,
            scan_time_s: taken.time_s,
            points: report.header.points,
            border_distance_mm: stand.border_distance_m.map(|m| m * 1e3),
            coverage,
            reference_points,
            stairs: report.stairs.clone(),
            stairs_tilt_sweep: report.stairs_tilt_sweep.clone(),
            standoff_mm: None,
            standoff_at_search_limit: false,
            standoff_searched: first.is_some(),
            standoff_trace: first.into_iter().collect(),
            coverage_by_time: Vec::new(),
            ended: taken
                .planned_views
                .as_ref()
                .map(|views| views.ended.clone()),
            planned_views: taken.planned_views.clone(),
        }
    }

    /// Reads the standoff off the trace.
    pub fn settle_standoff(&mut self) {
        let seen = |step: &&StandoffStep| step.covered >= super::SEEN_FRACTION;
        self.standoff_mm = self
            .standoff_trace
            .iter()
            .filter(seen)
            .map(|step| step.border_distance_mm)
            .reduce(f64::max);
        self.standoff_at_search_limit = self.standoff_trace.last().is_some_and(|s| seen(&s));
    }

    /// The stairs as measured (the better of the arm's two sweeps): `rises r/n, runs k/n`
    /// and the largest error; `None` without stairs.
    fn stairs_cell(&self) -> Option<String> {
        let count = |stairs: &StairsResult| {
            let rises = stairs.steps.iter().filter(|s| s.rise_mm.is_some()).count();
            let runs = stairs.steps.iter().filter(|s| s.run_mm.is_some()).count();
            (rises, runs)
        };
        let best = [&self.stairs, &self.stairs_tilt_sweep]
            .into_iter()
            .flatten()
            .max_by_key(|stairs| {
                let (rises, runs) = count(stairs);
                rises + runs
            })?;
        let (rises, runs) = count(best);
        let worst = best
            .max_abs_error_mm
            .map_or_else(String::new, |e| format!(" (max {e:.1} mm)"));
        Some(format!(
            "rises {rises}/{n}, runs {runs}/{n}{worst}",
            n = best.steps.len()
        ))
    }

    fn references_cell(&self) -> String {
        let measured: Vec<_> = self
            .reference_points
            .iter()
            .filter(|r| r.measured)
            .collect();
        let worst = measured
            .iter()
            .filter_map(|r| r.position_error_mm)
            .fold(None, |acc: Option<f64>, e| {
                Some(acc.map_or(e, |a| a.max(e)))
            });
        match worst {
            Some(worst) => format!(
                "{}/{} (max {worst:.1} mm)",
                measured.len(),
                self.reference_points.len()
            ),
            None => format!("0/{}", self.reference_points.len()),
        }
    }
}

impl Comparison {
    /// Writes `dir/compare.json` (creating `dir`) and returns its path.
    pub fn write(&self, dir: &std::path::Path) -> crate::Result<std::path::PathBuf> {
        let path = dir.join("compare.json");
        std::fs::create_dir_all(dir).map_err(crate::Error::io("creating", dir))?;
        let text = serde_json::to_string_pretty(self)
            .map_err(|err| crate::Error::format(path.display(), err))?;
        std::fs::write(&path, text + "\n").map_err(crate::Error::io("writing", &path))?;
        Ok(path)
    }

    /// The comparison as a printed table: one row per rig, then each face's coverage.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let standoff = self.standoff_face.as_ref().map_or_else(
            || "no standoff (no border)".to_owned(),
            |face| {
                format!(
                    "standoff: farthest border distance seeing {face} ({:.0} % of it)",
                    self.seen_fraction * 100.0
                )
            },
        );
        let _ = writeln!(
            out,
            "{}: coverage on a {:.0} mm grid (a point within {:.0} mm), density in {:.0} mm \
             cells, {standoff}",
            self.scenario,
            self.grid_m * 1e3,
            self.radius_m * 1e3,
            self.density_cell_m * 1e3,
        );
        let _ = writeln!(
            out,
            "{:<8} {:>5} {:>7} {:>7} {:>8} {:>14} {:>7} {:>8} {:>18} {:>12}",
            "rig",
            "scans",
            "time s",
            "points",
            "covered",
            "density p50/max",
            "CV",
            "target",
            "references",
            "standoff mm"
        );
        for rig in &self.rigs {
            let scene = &rig.coverage.scene;
            let (density, cv) = scene.density.map_or(("-".to_owned(), "-".to_owned()), |d| {
                (
                    format!("{:.0}/{:.0}", d.median_per_m2, d.max_per_m2),
                    format!("{:.2}", d.cv),
                )
            });
            let target = self.standoff_face.as_ref().map_or_else(
                || "-".to_owned(),
                |target| {
                    let covered = rig
                        .coverage
                        .faces
                        .iter()
                        .find(|f| &f.face == target)
                        .map_or(0.0, |f| f.covered);
                    format!("{:.1}%", covered * 100.0)
                },
            );
            let standoff = match (rig.standoff_mm, rig.standoff_at_search_limit) {
                _ if !rig.standoff_searched => "-".to_owned(),
                (Some(mm), false) => format!("{mm:.0}"),
                (Some(mm), true) => format!(">={mm:.0}"),
                (None, _) => "never".to_owned(),
            };
            let _ = writeln!(
                out,
                "{:<8} {:>5} {:>7.1} {:>7} {:>7.1}% {:>14} {:>7} {:>8} {:>18} {:>12}",
                rig.rig.name(),
                rig.scans,
                rig.scan_time_s,
                rig.points,
                scene.covered * 100.0,
                density,
                cv,
                target,
                rig.references_cell(),
                standoff
            );
        }
        if let Some(planned) = self.rigs.iter().find(|rig| rig.rig == Rig::Planned) {
            if let Some(ended) = &planned.ended {
                let _ = writeln!(
                    out,
                    "\nplanned: stopped after {:.1} s: {ended}",
                    planned.scan_time_s
                );
            }
            let _ = writeln!(
                out,
                "\nat equal time: the region covered by each rig's time, and by the planned \
                 arm at it, %:"
            );
            for rig in self.rigs.iter().filter(|rig| rig.rig != Rig::Planned) {
                let _ = writeln!(
                    out,
                    "{:<8} {:>6.1} s {:>7.1}%   planned {:>7.1}%",
                    rig.rig.name(),
                    rig.scan_time_s,
                    rig.coverage.scene.covered * 100.0,
                    planned.covered_by(rig.scan_time_s) * 100.0
                );
            }
        }
        if self.rigs.iter().any(|rig| rig.stairs.is_some()) {
            let _ = writeln!(out, "\nstairs measured:");
            for rig in &self.rigs {
                let cell = rig.stairs_cell().unwrap_or_else(|| "-".to_owned());
                let _ = writeln!(out, "{:<8} {cell}", rig.rig.name());
            }
        }
        let _ = writeln!(out, "\ncovered per face, %:");
        let _ = write!(out, "{:<18} {:>8}", "face", "area m2");
        for rig in &self.rigs {
            let _ = write!(out, " {:>8}", rig.rig.name());
        }
        let _ = writeln!(out);
        if let Some(first) = self.rigs.first() {
            for (index, face) in first.coverage.faces.iter().enumerate() {
                let _ = write!(out, "{:<18} {:>8.3}", face.face, face.area_m2);
                for rig in &self.rigs {
                    let covered = rig.coverage.faces.get(index).map_or(0.0, |f| f.covered);
                    let _ = write!(out, " {:>8.1}", covered * 100.0);
                }
                let _ = writeln!(out);
            }
        }
        out
    }
}
