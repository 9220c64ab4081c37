//! The next view: among arm poses the arm can reach, the one whose expected gain per second
//! (moving the arm there and scanning) is highest.

use std::time::Duration;

use nalgebra::Isometry3;

use super::coverage_map::CoverageMap;
use super::facing::FacingPoint;
use super::region::Region;
use super::robot_body::RobotBody;
use super::sweep_choice::SweepConfig;
use super::view_gain::{PlanarView, ViewGain};
use crate::devices::ScanGeometry;
use crate::kinematics::{ArmJoints, ArmModel, PlanarPose};
use crate::sensing::{ArmFeedback, SettleConfig, approach_from_below};

/// What taking a view costs besides the arm's move at its servos' rated speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewCost {
    /// The arm coming to rest after a move, s (the sensing controller's wait without
    /// feedback, [`SettleConfig::open_loop_wait_s`](crate::sensing::SettleConfig)).
    pub settle_s: f64,
    /// The scan: up to a turn of the mirror to the sweep's start, and the sweep, s.
    pub scan_s: f64,
    /// Without feedback, how far below its target a joint that would come down to it
    /// goes first, rad ([`SettleConfig::approach_overshoot_deg`]): such a move is two
    /// moves, each with its settle. `None` with feedback.
    pub approach_overshoot_rad: Option<f64>,
}

impl Default for ViewCost {
    fn default() -> Self {
        let period_s = ScanGeometry::URG_04LX.scan_period.as_secs_f64();
        Self {
            settle_s: 0.5,
            scan_s: 2.0 * period_s,
            approach_overshoot_rad: None,
        }
    }
}

impl ViewCost {
    /// What a view costs under the sensing controller's `settle` with the arm's
    /// `feedback`: without feedback the fixed wait after a move's nominal time; with it
    /// the hold the angles must keep, and a poll either side of it.
    pub fn for_controller(settle: &SettleConfig, feedback: ArmFeedback) -> Self {
        let (settle_s, approach_overshoot_rad) = match feedback {
            ArmFeedback::Commanded => (
                settle.open_loop_wait_s,
                Some(settle.approach_overshoot_deg.to_radians()),
            ),
            ArmFeedback::Measured => (settle.hold_s + 2.0 * settle.poll_s, None),
        };
        Self {
            settle_s,
            approach_overshoot_rad,
            ..Self::default()
        }
    }

    /// The time to move the arm from `from` to `to` (its slowest joint at its rated
    /// speed, by way of the approach from below without feedback), settle and scan.
    pub fn of(&self, arm: &ArmModel, from: ArmJoints, to: ArmJoints) -> Duration {
        let limits = arm.joint_limits();
        let move_s = |from: ArmJoints, to: ArmJoints| from.move_time_s(to, &limits);
        let via = self
            .approach_overshoot_rad
            .and_then(|overshoot| approach_from_below(Some(from), to, &limits, overshoot));
        let moves_s = match via {
            Some(via) => move_s(from, via) + self.settle_s + move_s(via, to),
            None => move_s(from, to),
        };
        Duration::from_secs_f64(moves_s + self.settle_s + self.scan_s)
    }
}

/// Where the planner looks for views: the region to measure, the robot's arm and body,
/// where the robot stands, the laser poses it may choose among and the sweeps it may build
/// through them.
#[derive(Debug, Clone, Copy)]
pub struct ViewSearch<'a> {
    /// The region whose surfaces are to be measured, map frame.
    pub interest: &'a Region,
    /// The arm's kinematics and reach.
    pub arm: &'a ArmModel,
    /// The body the arm keeps clear of, with the arm's clearance from measured surfaces.
    pub body: &'a RobotBody,
    /// base_link in the map.
    pub map_from_base: Isometry3<f64>,
    /// Laser poses in base_link.
    pub targets: &'a [PlanarPose],
    /// The sweeps it may build through the best of them.
    pub sweeps: SweepConfig,
    /// The points it is to read as well as it can, each worth its weight; the poses
    /// facing them are candidates besides `targets`.
    pub facing: &'a [FacingPoint],
}

/// A view the arm can take, scored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoredView {
    /// The laser's pose in base_link.
    pub target: PlanarPose,
    /// The joints that put it there.
    pub joints: ArmJoints,
    /// What it is expected to add.
    pub gain: ViewGain,
    /// What it costs.
    pub cost: Duration,
}

impl ViewSearch<'_> {
    /// The scan the laser would take with the arm at `joints`, cast at one beam in
    /// `step_stride`.
    pub fn planar_view(&self, joints: ArmJoints, step_stride: u16) -> PlanarView {
        PlanarView {
            map_from_laser: self.map_from_base * self.arm.base_from_laser(joints),
            geometry: ScanGeometry::URG_04LX,
            step_stride,
        }
    }
}

impl ScoredView {
    /// Expected gain per second.
    pub fn rate(&self) -> f64 {
        self.gain.total() / self.cost.as_secs_f64().max(1e-9)
    }
}

impl CoverageMap {
    /// Every reachable one of the search's targets scored for the arm at `from`, by its gain
    /// in the region of interest, best first (by gain per second; ties keep the targets'
    /// order). Whether the arm can get there safely is not checked here (see
    /// [`RobotBody::contact_on_move`]): only the views worth taking are.
    pub fn score_views(
        &self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        cost: &ViewCost,
        step_stride: u16,
    ) -> Vec<ScoredView> {
        let mut scored: Vec<ScoredView> = search
            .targets
            .iter()
            .filter_map(|&target| {
                let joints = search.arm.solve(target).ok()?;
                Some(self.score_at(search, from, target, joints, cost, step_stride))
            })
            .collect();
        scored.sort_by(|a, b| b.rate().total_cmp(&a.rate()));
        scored
    }

    /// The view from `joints` (which put the laser at `target`), for the arm at `from`.
    pub fn score_at(
        &self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        target: PlanarPose,
        joints: ArmJoints,
        cost: &ViewCost,
        step_stride: u16,
    ) -> ScoredView {
        let view = search.planar_view(joints, step_stride);
        let mut gain = self.gain_of(&view, search.interest);
        gain.facing_gain = self.facing_gains(&[view], search.facing)[0];
        ScoredView {
            target,
            joints,
            gain,
            cost: cost.of(search.arm, from, joints),
        }
    }
}
