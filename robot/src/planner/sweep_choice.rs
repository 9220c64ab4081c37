//! The arm's sensing modes as the planner's actions: besides a single scan, the paper's
//! tilt sweep (the sensor pitched about its scan origin, sec. IV) and its vertical lift
//! (the scan origin moved up or down at a fixed pitch), each built through one of the best
//! single views and scored as a whole, by what its scans together would add per second.

use std::time::Duration;

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::coverage_map::CoverageMap;
use super::facing::FacingPoint;
use super::view_choice::{ScoredView, ViewCost, ViewSearch};
use super::view_gain::PlanarView;
use crate::ConfigError;
use crate::kinematics::{ArmJoints, PlanarPose};

/// Which of the arm's modes an action is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionKind {
    /// One scan from one pose (at pitch 0, the paper's level scan at a height).
    View,
    /// Scans stepping the pitch about a fixed scan origin.
    TiltSweep,
    /// Scans stepping the scan origin's height at a fixed pitch.
    Lift,
    /// Scans whose planes pass through a facing point: one, or a lift whose pitch follows
    /// the point.
    Facing,
}

impl std::fmt::Display for ActionKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::View => "view",
            Self::TiltSweep => "tilt sweep",
            Self::Lift => "lift",
            Self::Facing => "facing",
        })
    }
}

/// The sweeps the planner may build (`[planner.sweeps]`): through each of the best few
/// single views, a tilt sweep and a lift each way from it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepConfig {
    /// Through how many of the best single views sweeps are built each time; 0 leaves the
    /// planner to single scans. Default 8.
    pub expand: usize,
    /// How far a tilt sweep pitches from the view, deg. Default 15.
    pub tilt_span_deg: f64,
    /// Its step, deg. Default 2.5 (at 0.5 m, 22 mm between scan lines: about a voxel).
    pub tilt_step_deg: f64,
    /// How far a fine tilt sweep pitches from the view, deg; 0 builds none. Default 5.
    pub fine_tilt_span_deg: f64,
    /// Its step, deg. Default 0.5: on a surface met far off and at a grazing angle (the
    /// upward stairs' treads from 1.2 m at 67 deg), the tilt sweep's lines land 130 mm
    /// apart, the fine one's 27 mm, about a voxel; which is worth its time the gain
    /// decides.
    pub fine_tilt_step_deg: f64,
    /// How far a lift moves the scan origin from the view, mm. Default 100.
    pub lift_span_mm: f64,
    /// Its step, mm. Default 25.
    pub lift_step_mm: f64,
}

impl Default for SweepConfig {
    fn default() -> Self {
        Self {
            expand: 8,
            tilt_span_deg: 15.0,
            tilt_step_deg: 2.5,
            fine_tilt_span_deg: 5.0,
            fine_tilt_step_deg: 0.5,
            lift_span_mm: 100.0,
            lift_step_mm: 25.0,
        }
    }
}

impl SweepConfig {
    /// Single scans only.
    pub const NONE: Self = Self {
        expand: 0,
        tilt_span_deg: 0.0,
        tilt_step_deg: 1.0,
        fine_tilt_span_deg: 0.0,
        fine_tilt_step_deg: 1.0,
        lift_span_mm: 0.0,
        lift_step_mm: 1.0,
    };

    /// Checks every value; the error names the field as the scenario writes it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_all_positive(&[
            ("planner.sweeps.tilt_step_deg", self.tilt_step_deg),
            ("planner.sweeps.fine_tilt_step_deg", self.fine_tilt_step_deg),
            ("planner.sweeps.lift_step_mm", self.lift_step_mm),
        ])?;
        ConfigError::check_non_negative("planner.sweeps.tilt_span_deg", self.tilt_span_deg)?;
        ConfigError::check_non_negative(
            "planner.sweeps.fine_tilt_span_deg",
            self.fine_tilt_span_deg,
        )?;
        ConfigError::check_non_negative("planner.sweeps.lift_span_mm", self.lift_span_mm)?;
        Ok(())
    }

    /// The poses of the sweeps through `target`, each in its order from `target`: tilting
    /// up and down, finely and coarsely, lifting up and down; each stops before its first
    /// pose past its span, and one of no step is left out.
    fn sweeps_through(&self, target: PlanarPose) -> Vec<(ActionKind, Vec<PlanarPose>)> {
        let tilts = [
            (self.tilt_span_deg, self.tilt_step_deg),
            (self.fine_tilt_span_deg, self.fine_tilt_step_deg),
        ];
        let lift_steps = steps_within(self.lift_span_mm, self.lift_step_mm);
        let mut sweeps = Vec::with_capacity(6);
        for sign in [1.0, -1.0] {
            for (span_deg, step_deg) in tilts {
                let steps = steps_within(span_deg, step_deg);
                if steps == 0 {
                    continue;
                }
                let tilt = (0..=steps)
                    .map(|i| {
                        let pitch_rad =
                            target.pitch_rad + sign * (i as f64 * step_deg).to_radians();
                        PlanarPose::new(target.x_m, target.z_m, pitch_rad)
                    })
                    .collect();
                sweeps.push((ActionKind::TiltSweep, tilt));
            }
            let lift = (0..=lift_steps)
                .map(|i| {
                    let z_m = target.z_m + sign * i as f64 * self.lift_step_mm * 1e-3;
                    PlanarPose::new(target.x_m, z_m, target.pitch_rad)
                })
                .collect();
            sweeps.push((ActionKind::Lift, lift));
        }
        sweeps
    }

    /// The lifts through `target` (base_link) that keep facing `point`: each scan origin
    /// stepped up or down from the target's, pitched so its plane passes through the point.
    fn facing_lifts(
        &self,
        target: PlanarPose,
        point: &FacingPoint,
        map_from_base: &Isometry3<f64>,
    ) -> Vec<(ActionKind, Vec<PlanarPose>)> {
        let steps = steps_within(self.lift_span_mm, self.lift_step_mm);
        [1.0, -1.0]
            .into_iter()
            .map(|sign| {
                let poses = (0..=steps)
                    .map_while(|i| {
                        let z_m = target.z_m + sign * i as f64 * self.lift_step_mm * 1e-3;
                        point.pose_from(target.x_m, z_m, map_from_base)
                    })
                    .collect();
                (ActionKind::Facing, poses)
            })
            .collect()
    }
}

/// How many steps of `step` fit within `span` (a span that is a whole number of steps
/// included).
fn steps_within(span: f64, step: f64) -> usize {
    (span / step + 1e-9).floor() as usize
}

/// What a sweep's scans cost and how they are cast, and the time left for them.
#[derive(Debug, Clone, Copy)]
pub struct SweepPricing<'a> {
    /// What a scan costs.
    pub cost: &'a ViewCost,
    /// Every this many steps of a scan is cast.
    pub step_stride: u16,
    /// The budget left.
    pub time_left: Duration,
}

/// A sensing action scored: its scans in order, each with its pose, its move's cost from
/// the one before and the part of the action's gain it adds.
#[derive(Debug, Clone, PartialEq)]
pub struct ScoredAction {
    /// Which mode.
    pub kind: ActionKind,
    /// Its scans.
    pub views: Vec<ScoredView>,
}

impl ScoredAction {
    /// One scan: a facing one where it is expected to read a facing point better.
    pub fn single(view: ScoredView) -> Self {
        let kind = if view.gain.facing_gain > 0.0 {
            ActionKind::Facing
        } else {
            ActionKind::View
        };
        Self {
            kind,
            views: vec![view],
        }
    }

    /// What its scans together are expected to add.
    pub fn gain(&self) -> f64 {
        self.views.iter().map(|view| view.gain.total()).sum()
    }

    /// What its scans together cost.
    pub fn cost(&self) -> Duration {
        self.views.iter().map(|view| view.cost).sum()
    }

    /// Expected gain per second.
    pub fn rate(&self) -> f64 {
        self.gain() / self.cost().as_secs_f64().max(1e-9)
    }
}

impl CoverageMap {
    /// The best of the sweeps through each of `best` (single views, best first) by gain per
    /// second: each as far as the arm reaches its poses and moves there from `from` and
    /// between them safely, and its scans fit in `time_left`, and only as far as its gain
    /// per second is best; one of fewer than two scans is left out. Of equally good ones,
    /// the first built.
    ///
    /// Checking a move's safety is the costly part (every link against the map, every
    /// 2 deg), so each sweep is first scored on the poses the arm reaches in time, which
    /// bounds its rate from above (a safe part's best prefix is one of the whole's), and
    /// the moves are checked from the best bound down, only up to the prefix that counts,
    /// until no bound left can beat the best sweep found: the same choice as checking
    /// every move of every sweep.
    pub fn best_sweep(
        &self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        best: &[ScoredView],
        pricing: &SweepPricing<'_>,
    ) -> Option<ScoredAction> {
        let mut candidates: Vec<SweepCandidate> = best
            .iter()
            .take(search.sweeps.expand)
            .flat_map(|view| {
                let mut sweeps = search.sweeps.sweeps_through(view.target);
                let planar = search.planar_view(view.joints, pricing.step_stride);
                for point in search.facing {
                    if self.faces(&planar, point) {
                        sweeps.extend(search.sweeps.facing_lifts(
                            view.target,
                            point,
                            &search.map_from_base,
                        ));
                    }
                }
                sweeps
            })
            .enumerate()
            .filter_map(|(built, (kind, poses))| {
                let views = self.score_reached(search, from, &poses, pricing)?;
                let prefix = Prefix::best_of(&views)?;
                Some(SweepCandidate {
                    built,
                    kind,
                    views,
                    prefix,
                })
            })
            .collect();
        candidates.sort_by(|a, b| b.prefix.rate.total_cmp(&a.prefix.rate));
        let mut chosen: Option<SweepCandidate> = None;
        for mut candidate in candidates {
            // Its bound, unchecked, cannot beat the best found: nor can any after it.
            if chosen
                .as_ref()
                .is_some_and(|found| !candidate.ahead_of(found))
            {
                break;
            }
            let mut at = from;
            let safe = candidate.views[..candidate.prefix.len]
                .iter()
                .position(|view| {
                    let contact = self.move_contact(search, at, view.joints).is_some();
                    at = view.joints;
                    contact
                })
                .unwrap_or(candidate.prefix.len);
            if safe < candidate.prefix.len {
                let Some(prefix) = Prefix::best_of(&candidate.views[..safe]) else {
                    continue;
                };
                candidate.prefix = prefix;
            }
            if chosen
                .as_ref()
                .is_none_or(|found| candidate.ahead_of(found))
            {
                chosen = Some(candidate);
            }
        }
        chosen.map(|mut sweep| {
            sweep.views.truncate(sweep.prefix.len);
            ScoredAction {
                kind: sweep.kind,
                views: sweep.views,
            }
        })
    }

    /// The scans of `poses` the arm reaches in turn from `from` within the time left, each
    /// with its move's cost and its part of their gain (the moves not yet checked for
    /// safety); `None` for fewer than two.
    fn score_reached(
        &self,
        search: &ViewSearch<'_>,
        from: ArmJoints,
        poses: &[PlanarPose],
        pricing: &SweepPricing<'_>,
    ) -> Option<Vec<ScoredView>> {
        let SweepPricing {
            cost,
            step_stride,
            time_left,
        } = *pricing;
        let mut steps: Vec<(PlanarPose, ArmJoints, Duration)> = Vec::with_capacity(poses.len());
        let mut at = from;
        let mut spent = Duration::ZERO;
        for &target in poses {
            let Ok(joints) = search.arm.solve(target) else {
                break;
            };
            let step_cost = cost.of(search.arm, at, joints);
            if spent + step_cost > time_left {
                break;
            }
            spent += step_cost;
            steps.push((target, joints, step_cost));
            at = joints;
        }
        if steps.len() < 2 {
            return None;
        }
        let planar: Vec<PlanarView> = steps
            .iter()
            .map(|&(_, joints, _)| search.planar_view(joints, step_stride))
            .collect();
        let gains = self.gains_of_views(&planar, search.interest);
        let facing = self.facing_gains(&planar, search.facing);
        Some(
            steps
                .into_iter()
                .zip(gains.into_iter().zip(facing))
                .map(|((target, joints, cost), (mut gain, facing_gain))| {
                    gain.facing_gain = facing_gain;
                    ScoredView {
                        target,
                        joints,
                        gain,
                        cost,
                    }
                })
                .collect(),
        )
    }
}

/// A sweep being chosen: the order it was built in, its mode, its scans and how much of
/// it to take (an upper bound until its moves are checked).
struct SweepCandidate {
    built: usize,
    kind: ActionKind,
    views: Vec<ScoredView>,
    prefix: Prefix,
}

impl SweepCandidate {
    /// Whether it goes before `other`: more gain per second, or as much and built first.
    fn ahead_of(&self, other: &Self) -> bool {
        self.prefix.rate > other.prefix.rate
            || (self.prefix.rate == other.prefix.rate && self.built < other.built)
    }
}

/// How much of a sweep to take: its first `len` scans, and their gain per second.
#[derive(Debug, Clone, Copy)]
struct Prefix {
    len: usize,
    rate: f64,
}

impl Prefix {
    /// The prefix of at least two of `views` with the most gain per second (a sweep's last
    /// scans may add nothing its first did not); `None` for fewer than two.
    fn best_of(views: &[ScoredView]) -> Option<Self> {
        let (mut gain, mut cost) = (0.0, 0.0);
        let mut best: Option<Self> = None;
        for (index, view) in views.iter().enumerate() {
            gain += view.gain.total();
            cost += view.cost.as_secs_f64();
            let rate = gain / cost.max(1e-9);
            if index >= 1 && best.is_none_or(|found| rate > found.rate) {
                best = Some(Self {
                    len: index + 1,
                    rate,
                });
            }
        }
        best
    }
}
