//! The planner's loop: take the best next view while it is worth its time, until the
//! budget is spent.

use std::time::Duration;

use nalgebra::Isometry3;

use super::coverage_map::{Beam, CoverageMap};
use super::region::Region;
use super::view_choice::{ScoredView, ViewCost};
use crate::kinematics::{ArmJoints, ArmModel, PlanarPose};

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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TakenView {
    /// The view as scored.
    pub view: ScoredView,
    /// The measured quality it added in the region of interest (new measured voxels' and
    /// better readings of old ones), measured surfaces.
    pub actual_gain: f64,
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
    /// No target is reachable.
    NothingReachable,
}

impl CoverageMap {
    /// Takes views of `interest` for the robot at `map_from_base`, its arm at `from`: each
    /// time the best of `targets` by expected gain per second, while it offers at least the
    /// budget's threshold and fits the time left; `take` moves the arm there, scans and
    /// gives the scan's beams with its laser frame in the map, which the map takes in.
    #[allow(clippy::too_many_arguments)]
    pub fn take_views<E>(
        &mut self,
        interest: &Region,
        arm: &ArmModel,
        map_from_base: &Isometry3<f64>,
        from: ArmJoints,
        targets: &[PlanarPose],
        budget: &ViewBudget,
        mut take: impl FnMut(&ScoredView) -> Result<(Isometry3<f64>, Vec<Beam>), E>,
    ) -> Result<(Vec<TakenView>, ViewsEnded), E> {
        let mut taken = Vec::new();
        let mut spent = Duration::ZERO;
        let mut at = from;
        loop {
            let scored = self.score_views(
                interest,
                arm,
                map_from_base,
                at,
                targets,
                &budget.cost,
                budget.step_stride,
            );
            let Some(best) = scored.first().copied() else {
                return Ok((taken, ViewsEnded::NothingReachable));
            };
            if best.rate() < budget.min_gain_per_s {
                return Ok((
                    taken,
                    ViewsEnded::GainTooLow {
                        best_gain_per_s: best.rate(),
                    },
                ));
            }
            if spent + best.cost > budget.budget {
                return Ok((taken, ViewsEnded::BudgetSpent));
            }
            let before = self.counts_in(interest).quality_sum;
            let (map_from_laser, beams) = take(&best)?;
            self.insert(&map_from_laser, beams);
            spent += best.cost;
            at = best.joints;
            taken.push(TakenView {
                view: best,
                actual_gain: self.counts_in(interest).quality_sum - before,
            });
        }
    }
}
