//! A scenario's `[planner]` table: the region the planner is to measure, its time budget,
//! and the arm poses and map it works with. Every field but the region and the budget has
//! a default, stated on it.

use serde::{Deserialize, Serialize};

use super::coverage_map::CoverageMap;
use super::error::PlannerError;
use super::facing::FacingPoint;
use super::measurement_quality::MeasurementQuality;
use super::region::Region;
use super::robot_body::RobotBody;
use super::sweep_choice::SweepConfig;
use super::view_choice::ViewCost;
use super::view_loop::ViewBudget;
use crate::ConfigError;
use crate::description::RobotDescription;
use crate::kinematics::{ArmModel, PlanarPose};
use crate::sensing::{ArmFeedback, SettleConfig, StepRange};

/// Which plan a standing run carries out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanKind {
    /// The sweeps the scenario writes out (`[[sensing.sweep]]`, the paper's).
    #[default]
    Paper,
    /// Views the robot chooses itself from its scans, as `[planner]` says.
    Auto,
}

/// The laser poses in base_link the planner chooses among: every combination of the three
/// ranges. A table may leave out any range, and any of a range's `from`, `to` and `step`:
/// what it leaves out keeps the default's (`--set planner.targets.pitch_deg.to=135`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "TargetGridTable")]
pub struct TargetGrid {
    /// The scan origin's x in base_link, mm. Default 140..440 in 75 mm steps (the
    /// shoulder is at 140 mm).
    pub x_mm: StepRange,
    /// The scan origin's height above the body's upper surface, mm. Default 50..350 in
    /// 75 mm steps.
    pub above_top_mm: StepRange,
    /// The laser's pitch in base_link, positive nose down, deg. Default 0..90 in 7.5 deg
    /// steps (measured on the valley: with 15 deg steps the strips between neighbouring
    /// views stay unseen, docs/planner.md).
    pub pitch_deg: StepRange,
}

impl Default for TargetGrid {
    fn default() -> Self {
        let range = |from, to, step| StepRange { from, to, step };
        Self {
            x_mm: range(140.0, 440.0, 75.0),
            above_top_mm: range(50.0, 350.0, 75.0),
            pitch_deg: range(0.0, 90.0, 7.5),
        }
    }
}

/// A `targets` table as written: any range or value of one may be left out.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct TargetGridTable {
    x_mm: PartialRange,
    above_top_mm: PartialRange,
    pitch_deg: PartialRange,
}

/// A range as written, each value optional.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct PartialRange {
    from: Option<f64>,
    to: Option<f64>,
    step: Option<f64>,
}

impl PartialRange {
    /// The range with what this one leaves out taken from `default`.
    fn over(self, default: StepRange) -> StepRange {
        StepRange {
            from: self.from.unwrap_or(default.from),
            to: self.to.unwrap_or(default.to),
            step: self.step.unwrap_or(default.step),
        }
    }
}

impl From<TargetGridTable> for TargetGrid {
    fn from(table: TargetGridTable) -> Self {
        let default = Self::default();
        Self {
            x_mm: table.x_mm.over(default.x_mm),
            above_top_mm: table.above_top_mm.over(default.above_top_mm),
            pitch_deg: table.pitch_deg.over(default.pitch_deg),
        }
    }
}

impl TargetGrid {
    /// The poses, with the body's upper surface at `top_m` in base_link.
    pub fn poses(&self, top_m: f64) -> Result<Vec<PlanarPose>, ConfigError> {
        let xs = self.x_mm.values().map_err(|err| err.in_table("x_mm"))?;
        let heights = self
            .above_top_mm
            .values()
            .map_err(|err| err.in_table("above_top_mm"))?;
        let pitches = self
            .pitch_deg
            .angles_rad()
            .map_err(|err| err.in_table("pitch_deg"))?;
        let mut poses = Vec::with_capacity(xs.len() * heights.len() * pitches.len());
        for &x_mm in &xs {
            for &above_mm in &heights {
                for &pitch_rad in &pitches {
                    poses.push(PlanarPose::new(
                        x_mm * 1e-3,
                        top_m + above_mm * 1e-3,
                        pitch_rad,
                    ));
                }
            }
        }
        Ok(poses)
    }
}

fn default_min_gain_per_s() -> f64 {
    1.0
}
fn default_map_margin_m() -> f64 {
    0.4
}
fn default_voxel_m() -> f64 {
    0.02
}
fn default_step_stride() -> u16 {
    8
}
fn default_clearance_m() -> f64 {
    0.03
}

/// How a planned run looks: `plan = "auto"` runs it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerConfig {
    /// The box whose surfaces are to be measured, in the map frame: base_link where the
    /// robot stands, levelled by its measured tilt, m.
    pub region: Region,
    /// The time the views may take together (each move, settle and scan), s.
    pub budget_s: f64,
    /// Stop when the best view left offers less than this, measured surfaces (voxels at
    /// full quality) per second. Default 1.
    #[serde(default = "default_min_gain_per_s")]
    pub min_gain_per_s: f64,
    /// How far the map reaches beyond the region and the arm's targets, m: what the beams
    /// pass on their way, and what the arm must keep clear of. Default 0.4.
    #[serde(default = "default_map_margin_m")]
    pub map_margin_m: f64,
    /// The map's voxel edge, m. Default 0.02.
    #[serde(default = "default_voxel_m")]
    pub voxel_m: f64,
    /// The laser poses the planner chooses among.
    #[serde(default)]
    pub targets: TargetGrid,
    /// Every this many steps of a scan is cast when views are scored. Default 8 (one beam
    /// in 2.8 deg: at 0.5 m, one every 25 mm, about a voxel).
    #[serde(default = "default_step_stride")]
    pub step_stride: u16,
    /// How near any arm link may come to a measured surface, m. Default 0.03 (over the
    /// 2 deg approach overshoot at the arm's full reach, 17 mm, and the URG-04LX's range
    /// accuracy, 10 mm).
    #[serde(default = "default_clearance_m")]
    pub clearance_m: f64,
    /// The sweeps it may build through its best views (`[planner.sweeps]`).
    #[serde(default)]
    pub sweeps: SweepConfig,
    /// Points to read as well as the arm can (`[[planner.facing]]`), each worth its
    /// weight beside the region's surfaces. Default none.
    #[serde(default)]
    pub facing: Vec<FacingPoint>,
}

/// What a planned run works with, made from a `[planner]` table for one robot.
#[derive(Debug, Clone)]
pub struct PlannerSetup {
    /// The laser poses in base_link it chooses among.
    pub targets: Vec<PlanarPose>,
    /// The empty coverage map of the region and the targets, grown by the margin.
    pub map: CoverageMap,
    /// The robot's body, which the arm keeps clear of.
    pub body: RobotBody,
}

impl PlannerConfig {
    /// The targets, the empty map and the body for the robot of `description` and `arm`,
    /// the region of interest `region` (the table's own, or one a caller judges on); an
    /// error names the table's field that cannot be used.
    pub fn setup(
        &self,
        description: &RobotDescription,
        arm: &ArmModel,
        region: &Region,
    ) -> Result<PlannerSetup, PlannerError> {
        let targets = self
            .targets
            .poses(arm.body_top_height_m())
            .map_err(|err| err.in_table("planner.targets"))?;
        let map_region = PlannerConfig {
            region: *region,
            ..self.clone()
        }
        .map_region(&targets);
        let map = CoverageMap::new(map_region, self.voxel_m, MeasurementQuality::default())?;
        Ok(PlannerSetup {
            targets,
            map,
            body: RobotBody::new(description, arm, self.clearance_m),
        })
    }

    /// Checks every value; the error names the field as the scenario writes it
    /// (`planner.budget_s`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.region
            .validate()
            .map_err(|err| err.in_table("planner.region"))?;
        ConfigError::check_all_positive(&[
            ("planner.budget_s", self.budget_s),
            ("planner.voxel_m", self.voxel_m),
        ])?;
        ConfigError::check_non_negative("planner.min_gain_per_s", self.min_gain_per_s)?;
        ConfigError::check_non_negative("planner.map_margin_m", self.map_margin_m)?;
        ConfigError::check_non_negative("planner.clearance_m", self.clearance_m)?;
        if self.step_stride == 0 {
            return Err(ConfigError::new(
                "planner.step_stride",
                self.step_stride,
                "at least 1",
            ));
        }
        self.targets
            .poses(0.0)
            .map_err(|err| err.in_table("planner.targets"))?;
        for (index, point) in self.facing.iter().enumerate() {
            point.validate(index)?;
        }
        self.sweeps.validate()
    }

    /// When the planner stops, and what a view costs under the controller's `settle`
    /// with the arm's `feedback`.
    pub fn budget(&self, settle: &SettleConfig, feedback: ArmFeedback) -> ViewBudget {
        ViewBudget {
            budget: std::time::Duration::from_secs_f64(self.budget_s),
            min_gain_per_s: self.min_gain_per_s,
            cost: ViewCost::for_controller(settle, feedback),
            step_stride: self.step_stride,
        }
    }

    /// The map's box: the region, the facing points and the targets' scan origins, grown
    /// by the margin.
    pub fn map_region(&self, targets: &[PlanarPose]) -> Region {
        let mut min_m = self.region.min_m;
        let mut max_m = self.region.max_m;
        for point in &self.facing {
            for axis in 0..3 {
                min_m[axis] = min_m[axis].min(point.point_m[axis]);
                max_m[axis] = max_m[axis].max(point.point_m[axis]);
            }
        }
        for target in targets {
            for (axis, value) in [(0, target.x_m), (2, target.z_m)] {
                min_m[axis] = min_m[axis].min(value);
                max_m[axis] = max_m[axis].max(value);
            }
        }
        Region {
            min_m: min_m.map(|v| v - self.map_margin_m),
            max_m: max_m.map(|v| v + self.map_margin_m),
        }
    }
}
