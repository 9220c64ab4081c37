//! The views a planned run (`plan = "auto"`) chose, each with what the planner expected of
//! it and what its scan added, as the robot's own coverage map measures them.

use crawler_robot::planner::{ActionKind, Region, TakenView, ViewsEnded};
use serde::{Deserialize, Serialize};

/// A planned run's views and why it stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedViews {
    /// The region of interest, map frame, m.
    pub region: Region,
    /// Why the planner stopped.
    pub ended: String,
    /// Each view in order; view `i` is scan `i`.
    pub views: Vec<PlannedView>,
}

/// One view as chosen and as taken.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedView {
    /// The scan origin's x in base_link, mm.
    pub x_mm: f64,
    /// The scan origin's z in base_link, mm.
    pub z_mm: f64,
    /// The laser's pitch in base_link, nose down, deg.
    pub pitch_deg: f64,
    /// The mode of the action it is a scan of (`view`, `tilt_sweep`, `lift`, `facing`).
    #[serde(default = "single_view")]
    pub kind: ActionKind,
    /// Which action, from 0: a sweep's scans share it.
    #[serde(default)]
    pub action: usize,
    /// What the planner expected it to add (in a sweep, its part of the sweep's),
    /// measured surfaces.
    pub expected_gain: f64,
    /// What its scan added, measured surfaces.
    pub actual_gain: f64,
    /// What it was expected to cost (move, settle, scan; in a sweep, from the scan before),
    /// s.
    pub cost_s: f64,
    /// Better views passed over because the arm could not get there safely.
    pub unsafe_skipped: usize,
    /// Taken to see space the arm must pass through, not for the region.
    #[serde(default)]
    pub clearing: bool,
    /// The region's measured voxels after it.
    pub measured_voxels: usize,
    /// Their summed quality after it, measured surfaces.
    pub quality_sum: f64,
    /// Of what it was expected to add, the part on the facing points, measured surfaces.
    #[serde(default)]
    pub expected_facing_gain: f64,
    /// How well each of `[[planner.facing]]`'s points is read after it (its best reading's
    /// quality, 0..1), in the table's order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub facing_quality: Vec<f64>,
}

fn single_view() -> ActionKind {
    ActionKind::View
}

impl PlannedViews {
    /// The report of `views` of `region`, ended by `ended`.
    pub fn new(region: Region, views: &[TakenView], ended: &ViewsEnded) -> Self {
        Self {
            region,
            ended: ended.to_string(),
            views: views
                .iter()
                .map(|taken| PlannedView {
                    x_mm: taken.view.target.x_m * 1e3,
                    z_mm: taken.view.target.z_m * 1e3,
                    pitch_deg: taken.view.target.pitch_rad.to_degrees(),
                    kind: taken.kind,
                    action: taken.action,
                    expected_gain: taken.view.gain.total(),
                    actual_gain: taken.actual_gain,
                    cost_s: taken.view.cost.as_secs_f64(),
                    unsafe_skipped: taken.unsafe_skipped,
                    clearing: taken.clearing,
                    measured_voxels: taken.counts.measured,
                    quality_sum: taken.counts.quality_sum,
                    expected_facing_gain: taken.view.gain.facing_gain,
                    facing_quality: taken.facing_quality.clone(),
                })
                .collect(),
        }
    }
}
