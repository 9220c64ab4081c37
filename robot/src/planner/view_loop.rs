//! The planner's loop: take the best next view while it is worth its time, until the
//! budget is spent.

use std::time::Duration;

use nalgebra::Isometry3;

use super::coverage_map::{Beam, CoverageCounts, CoverageMap};
use super::facing::facing_poses;
use super::robot_body::ArmContact;
use super::sweep_choice::{ActionKind, ScoredAction, SweepPricing};
use super::view_choice::{ScoredView, ViewCost, ViewSearch};
use crate::kinematics::ArmJoints;

/// Least blocking columns per second a clearing view must be expected to see.
const MIN_CLEARING_PER_S: f64 = 0.5;

/// How many times the best safe view's gain per second a view blocked by unseen space must
/// offer for a clearing view to be taken before the safe one (a planner setting, measured
/// with `twin compare`, docs/compare.md: on the cave every view worth much lies beyond the
/// roof's edge, where no beam has yet been; at 2 the upward stairs lost coverage to
/// clearing views).
const CLEARING_WORTH: f64 = 4.0;

/// When the planner stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewBudget {
    /// The time the views may take together (each view's move, settle and scan).
    pub budget: Duration,
    /// The least expected gain per second a view must offer, measured surfaces a second.
    pub min_gain_per_s: f64,
    /// What a view costs.
    pub cost: ViewCost,
    /// Every this many steps of a scan is cast when views are scored.
    pub step_stride: u16,
}

/// A view the planner took: what it expected and what the scan added.
#[derive(Debug, Clone, PartialEq)]
pub struct TakenView {
    /// The view as scored (in a sweep, its move from the sweep's scan before it, and its
    /// part of the sweep's gain).
    pub view: ScoredView,
    /// The mode of the action it is a scan of.
    pub kind: ActionKind,
    /// Which action, counted from 0: a sweep's scans share it.
    pub action: usize,
    /// The measured quality it added in the region of interest (new measured voxels' and
    /// better readings of old ones), and to the facing points by their weights, measured
    /// surfaces.
    pub actual_gain: f64,
    /// How well each facing point is read after it (its voxel's best reading's quality),
    /// in the search's order.
    pub facing_quality: Vec<f64>,
    /// The better views passed over because the arm could not get there safely (on an
    /// action's first scan).
    pub unsafe_skipped: usize,
    /// Taken to see space the arm works in that no beam had seen down to, because every
    /// view worth measuring lay where the arm could not yet go (its gain is still what it
    /// measured in the region).
    pub clearing: bool,
    /// The region of interest after it, as the map has it.
    pub counts: CoverageCounts,
}

/// Why the planner stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewsEnded {
    /// The best view left offered less than the threshold.
    GainTooLow {
        /// Its expected gain per second.
        best_gain_per_s: f64,
    },
    /// The next view would have passed the budget.
    BudgetSpent,
    /// No target is reachable, or none safely.
    NothingReachable,
}

impl std::fmt::Display for ViewsEnded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::GainTooLow { best_gain_per_s } => write!(
                f,
                "the best view left offered {best_gain_per_s:.2} measured surfaces/s, under \
                 the threshold"
            ),
            Self::BudgetSpent => f.write_str("the next view would have passed the time budget"),
            Self::NothingReachable => f.write_str("no view left that the arm reaches safely"),
        }
    }
}

impl CoverageMap {
    /// Takes views of the search's region: each time the best action by expected gain per
    /// second, while it offers at least the budget's threshold and fits the time left: a
    /// single scan from the best target not yet taken that the arm reaches from where it
    /// is without touching its body or coming nearer than the clearance to a measured
    /// surface, or a sweep through one of the best of them (its moves as safe; a sweep
    /// stops early where what its own scans measured makes its next move unsafe). `take` moves the arm there, scans and
    /// gives the scan's beams with its laser frame in the map, which the map takes in, and
    /// the time the view took (the budget counts what views took, not what they were
    /// expected to); `taken` sees each view with the map after it.
    pub fn take_views<E>(
        &mut self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        budget: &ViewBudget,
        mut take: impl FnMut(&ScoredView) -> Result<(Isometry3<f64>, Vec<Beam>, Duration), E>,
        mut taken: impl FnMut(&TakenView, &CoverageMap),
    ) -> Result<(Vec<TakenView>, ViewsEnded), E> {
        let body = search.body.fixed_points(0.5 * self.voxel_m());
        self.mark_robot_body(body.iter().map(|point| search.map_from_base * point));
        let mut views = Vec::new();
        let mut spent = Duration::ZERO;
        let mut at = from;
        // A pose once scanned from is not taken again: its scan would repeat the last one
        // (to within the sensor's noise, which the map does not average).
        let mut remaining = search.targets.to_vec();
        remaining.extend(facing_poses(
            search.facing,
            search.targets,
            &search.map_from_base,
        ));
        // The pose the arm starts at is a view too, for the price of a scan, until the arm
        // first leaves it.
        let mut here = Some(from);
        loop {
            let left = ViewSearch {
                targets: &remaining,
                ..*search
            };
            let mut scored = self.score_views(&left, at, &budget.cost, budget.step_stride);
            if let Some(joints) = here.take() {
                let target = search.arm.laser_planar(joints);
                let view =
                    self.score_at(search, at, target, joints, &budget.cost, budget.step_stride);
                let place = scored.partition_point(|other| other.rate() >= view.rate());
                scored.insert(place, view);
            }
            let mut unsafe_skipped = 0;
            let mut blocking = Vec::new();
            let mut best_blocked_rate: Option<f64> = None;
            let mut best = None;
            for view in &scored {
                if view.rate() < budget.min_gain_per_s {
                    break;
                }
                match self.move_contact(search, at, view.joints) {
                    Some(ArmContact::Unseen { point_m, .. }) => {
                        unsafe_skipped += 1;
                        blocking.push(point_m);
                        best_blocked_rate.get_or_insert(view.rate());
                    }
                    Some(_) => unsafe_skipped += 1,
                    None => {
                        best = Some((*view, false));
                        break;
                    }
                }
            }
            // Unseen space blocks views worth far more than the best safe one: seeing it
            // first is worth more than the safe view.
            let blocked_far_better = match (&best, best_blocked_rate) {
                (Some((view, _)), Some(blocked)) => blocked > CLEARING_WORTH * view.rate(),
                _ => false,
            };
            if (best.is_none() || blocked_far_better)
                && !blocking.is_empty()
                && let Some(view) =
                    self.clearing_view(search, at, &scored, &blocking, budget.step_stride)
            {
                best = Some((view, true));
            }
            // `scored` is best first: the views worth their time lead it.
            let worth = scored.partition_point(|view| view.rate() >= budget.min_gain_per_s);
            let sweep = self
                .best_sweep(
                    search,
                    at,
                    &scored[..worth],
                    &SweepPricing {
                        cost: &budget.cost,
                        step_stride: budget.step_stride,
                        time_left: budget.budget.saturating_sub(spent),
                    },
                )
                .filter(|sweep| sweep.rate() >= budget.min_gain_per_s);
            let action = match (best, sweep) {
                (Some((view, false)), Some(sweep)) if sweep.rate() > view.rate() => {
                    Some((sweep, false))
                }
                (Some((view, clearing)), _) => Some((ScoredAction::single(view), clearing)),
                (None, Some(sweep)) => Some((sweep, false)),
                (None, None) => None,
            };
            let Some((action, clearing)) = action else {
                let ended = match scored.get(unsafe_skipped) {
                    Some(view) => ViewsEnded::GainTooLow {
                        best_gain_per_s: view.rate(),
                    },
                    None => ViewsEnded::NothingReachable,
                };
                return Ok((views, ended));
            };
            let index = views.last().map_or(0, |last: &TakenView| last.action + 1);
            for (step, best) in action.views.iter().enumerate() {
                // The sweep's own scans may have measured what its next move would near.
                if step > 0 && self.move_contact(search, at, best.joints).is_some() {
                    break;
                }
                if spent + best.cost > budget.budget {
                    return Ok((views, ViewsEnded::BudgetSpent));
                }
                let before =
                    self.counts_in(search.interest).quality_sum + self.facing_value(search.facing);
                let (map_from_laser, beams, took) = take(best)?;
                self.insert(&map_from_laser, beams);
                spent += took;
                at = best.joints;
                remaining.retain(|target| *target != best.target);
                let counts = self.counts_in(search.interest);
                let facing_quality = search
                    .facing
                    .iter()
                    .map(|point| self.facing_quality(point))
                    .collect();
                let view = TakenView {
                    view: *best,
                    kind: action.kind,
                    action: index,
                    actual_gain: counts.quality_sum + self.facing_value(search.facing) - before,
                    facing_quality,
                    unsafe_skipped: if step == 0 { unsafe_skipped } else { 0 },
                    clearing,
                    counts,
                };
                taken(&view, self);
                views.push(view);
            }
        }
    }

    /// The view that sees most of the unseen space `blocking` the arm's moves to better
    /// views, per second, among `scored` that the arm reaches safely from `from`; `None`
    /// if none is expected to see any.
    fn clearing_view(
        &self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        scored: &[ScoredView],
        blocking: &[nalgebra::Point3<f64>],
        step_stride: u16,
    ) -> Option<ScoredView> {
        let mut clearing: Vec<(f64, ScoredView)> = scored
            .iter()
            .map(|view| {
                let planar = search.planar_view(view.joints, step_stride);
                let columns = self.unseen_reach(&planar, blocking);
                (columns / view.cost.as_secs_f64().max(1e-9), *view)
            })
            .filter(|(rate, _)| *rate > MIN_CLEARING_PER_S)
            .collect();
        clearing.sort_by(|a, b| b.0.total_cmp(&a.0));
        clearing
            .into_iter()
            .map(|(_, view)| view)
            .find(|view| self.move_contact(search, from, view.joints).is_none())
    }

    /// What the arm would touch moving from `from` to `to`, as the map knows the scene.
    pub(super) fn move_contact(
        &self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        to: ArmJoints,
    ) -> Option<ArmContact> {
        search
            .body
            .contact_on_move(search.arm, from, to, self, &search.map_from_base)
    }
}
