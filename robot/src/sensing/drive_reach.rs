//! Which heights of a drive's up-and-down wave the arm holds, and on which elbow branch.

use std::fmt;

use super::drive_plan::DrivePlan;
use super::error::SensingError;
use crate::kinematics::{ArmJoints, ArmModel, ElbowBranch, IkError};

/// The wave is checked every this many millimetres at most.
const CHECK_STEP_MM: f64 = 1.0;
/// At most this many checks however tall the wave.
const MAX_CHECKS: usize = 10_000;
/// The drive keeps the preferred elbow branch while that holds at least this fraction of
/// the wave's height: a few millimetres held at the bottom of the wave are not worth the
/// whole drive on the mirror image.
pub const PREFERRED_HELD_FRACTION: f64 = 0.9;

/// The arm's reach over a drive: one elbow branch for the whole wave, and the heights it
/// holds the sensor at on it.
///
/// A setpoint stream that swings over to the mirror image wherever the preferred branch
/// meets a limit (a calibration's joint zeros can put the lowest heights past the elbow's)
/// sends the arm through half a turn and back at every low point of the wave, and the
/// scans near one are swept mid-swing; a whole drive on the other branch loads the servos
/// the other way from the static sweeps a calibration is fitted on. So the drive keeps the
/// preferred branch, [`ElbowBranch::Up`], and holds the heights beyond its reach at the
/// nearest it reaches; the other branch only when it holds much more of the wave.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveReach {
    /// The branch every setpoint of the drive is solved on.
    pub branch: ElbowBranch,
    /// The lowest and highest height above the upper surface the arm goes to, m.
    pub held_m: (f64, f64),
    /// The wave's heights out of reach on the branch, if any.
    pub out_of_reach: Option<OutOfReach>,
}

/// Heights of a drive's wave the arm cannot hold the sensor flat at.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfReach {
    /// The wave's lowest and highest height, m.
    pub wave_m: (f64, f64),
    /// The heights held instead, m.
    pub held_m: (f64, f64),
    /// The branch.
    pub branch: ElbowBranch,
    /// Why the wave's extreme beyond the held heights cannot be reached.
    pub reason: IkError,
}

impl fmt::Display for OutOfReach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mm = |(low, high): (f64, f64)| format!("{:.1}..{:.1} mm", low * 1e3, high * 1e3);
        write!(
            f,
            "the drive's heights {} above the upper surface are not all in reach on the elbow's \
             {} branch: the sensor went {} instead ({})",
            mm(self.wave_m),
            match self.branch {
                ElbowBranch::Up => "up",
                ElbowBranch::Down => "down",
            },
            mm(self.held_m),
            self.reason
        )
    }
}

impl DriveReach {
    /// The reach of `arm` over `plan`'s wave for a body pitched by `pitch_rad`: on the
    /// preferred branch where that holds at least [`PREFERRED_HELD_FRACTION`] of the wave,
    /// else on whichever holds more; a wave out of reach on both branches is an error
    /// naming its lowest height.
    pub fn of(arm: &ArmModel, plan: &DrivePlan, pitch_rad: f64) -> Result<Self, SensingError> {
        let preferred = ElbowBranch::default();
        let wave_m = (plan.high_above_top_mm - plan.low_above_top_mm) * 1e-3;
        let held = |reach: &Self| reach.held_m.1 - reach.held_m.0;
        let on_preferred = Self::on(arm, plan, pitch_rad, preferred);
        let chosen = match on_preferred {
            Ok(reach) if held(&reach) >= PREFERRED_HELD_FRACTION * wave_m => Ok(reach),
            on_preferred => match (
                on_preferred,
                Self::on(arm, plan, pitch_rad, preferred.other()),
            ) {
                (Ok(first), Ok(other)) if held(&other) > held(&first) => Ok(other),
                (Ok(first), _) => Ok(first),
                (Err(_), Ok(other)) => Ok(other),
                (Err(miss), Err(_)) => Err(miss),
            },
        };
        chosen.map_err(|source| SensingError::DriveOutOfReach {
            target: format!(
                "every height of its wave, {:.0}..{:.0} mm",
                plan.low_above_top_mm, plan.high_above_top_mm
            ),
            source,
        })
    }

    /// The reach on `branch`: the longest stretch of the wave's heights it reaches (the
    /// lowest of equal ones), or why it reaches not even the lowest height.
    fn on(
        arm: &ArmModel,
        plan: &DrivePlan,
        pitch_rad: f64,
        branch: ElbowBranch,
    ) -> Result<Self, IkError> {
        let (low_mm, high_mm) = (plan.low_above_top_mm, plan.high_above_top_mm);
        let checks = (((high_mm - low_mm) / CHECK_STEP_MM).ceil() as usize).clamp(1, MAX_CHECKS);
        let heights_m: Vec<f64> = (0..=checks)
            .map(|check| (low_mm + (high_mm - low_mm) * check as f64 / checks as f64) * 1e-3)
            .collect();
        let solutions: Vec<Result<ArmJoints, IkError>> = heights_m
            .iter()
            .map(|height_m| {
                arm.solve_on(
                    arm.flat_at_height(*height_m, plan.sensor_x_m, pitch_rad),
                    branch,
                )
            })
            .collect();
        let reached: Vec<bool> = solutions.iter().map(Result::is_ok).collect();
        let Some((first, last)) = longest_run(&reached) else {
            return Err(solutions[0]
                .clone()
                .err()
                .unwrap_or(IkError::NonFiniteTarget {
                    x_m: plan.sensor_x_m,
                    z_m: low_mm * 1e-3,
                    pitch_deg: pitch_rad.to_degrees(),
                }));
        };
        let held_m = (heights_m[first], heights_m[last]);
        // The lowest height missed below the held ones, else the highest above them.
        let missed = solutions[..first]
            .first()
            .or(solutions[last + 1..].last())
            .and_then(|solution| solution.clone().err());
        Ok(Self {
            branch,
            held_m,
            out_of_reach: missed.map(|reason| OutOfReach {
                wave_m: (low_mm * 1e-3, high_mm * 1e-3),
                held_m,
                branch,
                reason,
            }),
        })
    }

    /// The joints for the plan's height `height_m` (held within reach) on the drive's
    /// branch, for a body pitched by `pitch_rad`.
    pub fn solve(
        &self,
        arm: &ArmModel,
        plan: &DrivePlan,
        height_m: f64,
        pitch_rad: f64,
    ) -> Result<ArmJoints, IkError> {
        let held_m = height_m.clamp(self.held_m.0, self.held_m.1);
        arm.solve_on(
            arm.flat_at_height(held_m, plan.sensor_x_m, pitch_rad),
            self.branch,
        )
    }
}

/// The first and last index of the longest run of `true`, the earliest of equal ones.
fn longest_run(flags: &[bool]) -> Option<(usize, usize)> {
    let mut best: Option<(usize, usize)> = None;
    let mut start = None;
    for (index, &flag) in flags.iter().chain(&[false]).enumerate() {
        match (flag, start) {
            (true, None) => start = Some(index),
            (false, Some(first)) => {
                if best.is_none_or(|(a, b)| index - first > b + 1 - a) {
                    best = Some((first, index - 1));
                }
                start = None;
            }
            _ => {}
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::RobotDescription;
    use crate::kinematics::ArmCalibration;

    const CRAWLER: &str = include_str!("../../../urdf/crawler.urdf");

    /// The corridor's wave: 50..340 mm above the upper surface, the sensor 140 mm ahead.
    fn corridor_wave() -> DrivePlan {
        DrivePlan::corridor_wave()
    }

    /// The crawler's arm with its elbow's zero `elbow_zero_deg` off and its URDF edited
    /// by `edit` (from, to).
    fn arm(elbow_zero_deg: f64, edit: Option<(&str, &str)>) -> ArmModel {
        let text = edit.map_or(CRAWLER.to_owned(), |(from, to)| {
            assert_eq!(CRAWLER.matches(from).count(), 1, "{from}");
            CRAWLER.replace(from, to)
        });
        let description =
            RobotDescription::from_str(&text, "crawler.urdf").unwrap_or_else(|err| panic!("{err}"));
        ArmCalibration {
            joint_zero_rad: [0.0, elbow_zero_deg.to_radians(), 0.0],
            ..ArmCalibration::default()
        }
        .arm(&description)
        .unwrap_or_else(|err| panic!("{err}"))
    }

    #[test]
    fn the_described_arm_holds_the_whole_wave_on_the_elbow_up_branch() {
        let reach = DriveReach::of(&arm(0.0, None), &corridor_wave(), 0.0)
            .unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(reach.branch, ElbowBranch::Up);
        assert_eq!(reach.held_m, (0.05, 0.34));
        assert_eq!(reach.out_of_reach, None);
    }

    #[test]
    fn an_elbow_zero_that_puts_the_low_end_past_the_limit_holds_it_on_the_same_branch() {
        // A calibration's elbow zero of -1.2 deg (as fitted on the valley's sweeps for
        // seed 1) asks 1.2 deg more of the folded elbow at the lowest heights: the wave's
        // bottom is past the elbow's 170 deg on the up branch and within reach on the
        // down one, and the drive still keeps to the up branch.
        let arm = arm(-1.2, None);
        let plan = corridor_wave();
        let reach = DriveReach::of(&arm, &plan, 0.0).unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(reach.branch, ElbowBranch::Up);
        let (low_m, high_m) = reach.held_m;
        assert!(
            low_m > 0.05 && low_m < 0.06 && high_m == 0.34,
            "held {low_m}..{high_m} m"
        );
        let held = reach
            .out_of_reach
            .clone()
            .expect("the low end is out of reach");
        let message = held.to_string();
        println!("{message}");
        assert!(
            message.contains("50.0..340.0 mm") && message.contains("elbow_pitch"),
            "{message}"
        );
        for height_m in [0.0, 0.05, low_m, 0.2, 0.34, 0.5] {
            let joints = reach
                .solve(&arm, &plan, height_m, 0.0)
                .unwrap_or_else(|err| panic!("{height_m} m: {err}"));
            assert!(joints.elbow_rad > 0.0, "{height_m} m: {joints:?}");
            let held_m = height_m.clamp(low_m, high_m);
            let z_m = arm.base_from_laser(joints).translation.z - arm.body_top_height_m();
            assert!((z_m - held_m).abs() < 1e-9, "{height_m} m held at {z_m} m");
        }
        assert!(
            arm.solve_flat_at_height(0.05, 0.14, 0.0)
                .is_ok_and(|j| j.elbow_rad < 0.0)
        );
    }

    #[test]
    fn a_wave_the_up_branch_misses_entirely_goes_on_the_down_branch() {
        // The elbow may not bend forward at all: only the mirror image is left.
        let arm = arm(
            0.0,
            Some((
                r#"<limit lower="-2.9671" upper="2.9671""#,
                r#"<limit lower="-2.9671" upper="0.0""#,
            )),
        );
        let reach =
            DriveReach::of(&arm, &corridor_wave(), 0.0).unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(reach.branch, ElbowBranch::Down);
        assert_eq!(reach.out_of_reach, None);
    }

    #[test]
    fn a_wave_out_of_reach_on_both_branches_is_an_error_naming_it() {
        let plan = DrivePlan {
            low_above_top_mm: 600.0,
            high_above_top_mm: 700.0,
            ..corridor_wave()
        };
        let err = DriveReach::of(&arm(0.0, None), &plan, 0.0)
            .err()
            .map(|err| err.to_string())
            .unwrap_or_default();
        assert!(
            err.contains("mapping.drive") && err.contains("600..700 mm"),
            "{err}"
        );
    }
}
