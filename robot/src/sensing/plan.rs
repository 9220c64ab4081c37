//! Sensing plans as scenario data: which sweeps, at which arm targets, and how long to
//! wait for the arm and the tilt estimate.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// Most values one range may give.
const MAX_VALUES: usize = 10_000;

/// An inclusive range of values (angles in deg, lengths in mm, as the field's name says):
/// `from`, `from + step`, ... up to `to` (the last value is `to` itself when the span is a
/// whole number of steps).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepRange {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Spacing; positive (the direction follows `from` -> `to`).
    pub step: f64,
}

impl StepRange {
    /// The values, in the range's own unit; an error naming the field of the range (`from`,
    /// `to`, `step`) that makes it unusable.
    pub fn values(&self) -> Result<Vec<f64>, ConfigError> {
        for (field, value) in [("from", self.from), ("to", self.to)] {
            if !value.is_finite() {
                return Err(ConfigError::new(field, value, "a finite value"));
            }
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(ConfigError::new(
                "step",
                self.step,
                "a finite positive spacing",
            ));
        }
        let span = self.to - self.from;
        let count = (span.abs() / self.step + 1e-9).floor() as usize + 1;
        if count > MAX_VALUES {
            return Err(ConfigError::new(
                "step",
                self.step,
                format!(
                    "a spacing giving at most {MAX_VALUES} values from {} to {} (it gives \
                     {count})",
                    self.from, self.to
                ),
            ));
        }
        let direction = span.signum();
        Ok((0..count)
            .map(|index| self.from + direction * self.step * index as f64)
            .collect())
    }

    /// The values of a range in degrees, rad.
    pub fn angles_rad(&self) -> Result<Vec<f64>, ConfigError> {
        Ok(self.values()?.into_iter().map(f64::to_radians).collect())
    }
}

/// One sweep of the sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Sweep {
    /// The paper's vertical sweep: the sensor held flat (its pitch compensated from the
    /// measured body tilt) and lifted straight up in the world through a list of heights
    /// above the body's upper surface at one x in base_link; one scan per height.
    Vertical {
        /// Where on the upper surface the sweep starts: x in base_link, m.
        x_m: f64,
        /// Scan-origin heights above that point of the upper surface, along the world's
        /// vertical, mm (the paper speaks mm).
        heights_above_top_mm: Vec<f64>,
    },
    /// The paper's tilt sweep: the sensor held at one point in base_link and pitched
    /// through a range of angles; one scan per angle.
    Tilt {
        /// Sensor x in base_link, m.
        x_m: f64,
        /// Sensor z in base_link, m.
        z_m: f64,
        /// Sensor pitch in base_link (positive nose-down), deg.
        pitch_deg: StepRange,
    },
}

impl Sweep {
    /// The scans this sweep takes: one per height or angle (none for an angle range that
    /// cannot be used, which validation refuses).
    pub fn scan_count(&self) -> usize {
        match self {
            Self::Vertical {
                heights_above_top_mm,
                ..
            } => heights_above_top_mm.len(),
            Self::Tilt { pitch_deg, .. } => pitch_deg.values().map_or(0, |values| values.len()),
        }
    }
}

/// When the arm counts as settled before a scan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SettleConfig {
    /// Every joint within this of its target, deg. Default 2 (the servos' gravity sag
    /// stays under 1 deg; the measured angles, not the targets, go into eq. (1)).
    pub position_tolerance_deg: f64,
    /// Every joint slower than this, deg/s. Default 0.5.
    pub speed_tolerance_degps: f64,
    /// For this long, s. Default 0.1.
    pub hold_s: f64,
    /// Polling interval, s. Default 0.02.
    pub poll_s: f64,
    /// Give up (the arm is blocked, a servo failed) after this long, s. Default 5.
    pub timeout_s: f64,
    /// Without angle feedback ([`ArmFeedback::Commanded`](super::ArmFeedback)): how long
    /// to wait after a move's nominal time (the largest angle change at its servo's rated
    /// speed) for the arm to come to rest, s. Default 0.5 (a host setting: the twin's arm
    /// settles within 0.3 s of its move).
    pub open_loop_wait_s: f64,
    /// Without angle feedback: every joint comes to its target from below (a move that
    /// would reach it downwards first goes this far below it), so that each servo stops
    /// on the same side of its dead band and its gears bear on the same flank for every
    /// target, and a calibration's joint zeros take both up, deg; 0 approaches every target
    /// from wherever the arm was. Default 2 (over the dead band's half, 0.45 deg, and the
    /// play, 0.62 deg, of the profile's servos), the unidirectional positioning of machine
    /// tools against backlash.
    pub approach_overshoot_deg: f64,
}

impl Default for SettleConfig {
    fn default() -> Self {
        Self {
            position_tolerance_deg: 2.0,
            speed_tolerance_degps: 0.5,
            hold_s: 0.1,
            poll_s: 0.02,
            timeout_s: 5.0,
            open_loop_wait_s: 0.5,
            approach_overshoot_deg: 2.0,
        }
    }
}

/// How the body tilt is estimated before each sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TiltConfig {
    /// Accelerometer samples averaged. Default 50.
    pub samples: usize,
    /// Time between samples, s. Default 0.01 (100 Hz, 0.5 s in all).
    pub interval_s: f64,
}

impl Default for TiltConfig {
    fn default() -> Self {
        Self {
            samples: 50,
            interval_s: 0.01,
        }
    }
}

/// A whole sensing experiment: sweeps in order, and the waits around them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SensingPlan {
    /// The sweeps, carried out in order.
    #[serde(default, rename = "sweep")]
    pub sweeps: Vec<Sweep>,
    /// When the arm counts as settled.
    #[serde(default)]
    pub settle: SettleConfig,
    /// How the tilt is estimated.
    #[serde(default)]
    pub tilt: TiltConfig,
}

impl SensingPlan {
    /// The scans the whole plan takes, every sweep's together: what a run's progress
    /// counts towards.
    pub fn scan_count(&self) -> usize {
        self.sweeps.iter().map(Sweep::scan_count).sum()
    }

    /// Checks the plan's numbers; the error names the field as the scenario writes it
    /// (`sensing.settle.hold_s`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (index, sweep) in self.sweeps.iter().enumerate() {
            let field = |name: &str| format!("sensing.sweep[{index}].{name}");
            match sweep {
                Sweep::Vertical {
                    x_m,
                    heights_above_top_mm,
                } => {
                    if !x_m.is_finite() {
                        return Err(ConfigError::new(field("x_m"), x_m, "a finite position, m"));
                    }
                    if heights_above_top_mm.is_empty()
                        || heights_above_top_mm.iter().any(|h| !h.is_finite())
                    {
                        return Err(ConfigError::new(
                            field("heights_above_top_mm"),
                            format!("{heights_above_top_mm:?}"),
                            "a non-empty list of finite heights, mm",
                        ));
                    }
                }
                Sweep::Tilt {
                    x_m,
                    z_m,
                    pitch_deg,
                } => {
                    for (name, position_m) in [("x_m", x_m), ("z_m", z_m)] {
                        if !position_m.is_finite() {
                            return Err(ConfigError::new(
                                field(name),
                                position_m,
                                "a finite position, m",
                            ));
                        }
                    }
                    pitch_deg
                        .angles_rad()
                        .map_err(|err| err.in_table(&field("pitch_deg")))?;
                }
            }
        }
        let s = &self.settle;
        for (name, value) in [
            ("position_tolerance_deg", s.position_tolerance_deg),
            ("speed_tolerance_degps", s.speed_tolerance_degps),
            ("hold_s", s.hold_s),
            ("poll_s", s.poll_s),
            ("timeout_s", s.timeout_s),
            ("open_loop_wait_s", s.open_loop_wait_s),
        ] {
            ConfigError::check_positive(&format!("sensing.settle.{name}"), value)?;
        }
        if !(s.approach_overshoot_deg.is_finite()
            && (0.0..=30.0).contains(&s.approach_overshoot_deg))
        {
            return Err(ConfigError::new(
                "sensing.settle.approach_overshoot_deg",
                s.approach_overshoot_deg,
                "an angle within 0..30 deg",
            ));
        }
        if self.tilt.samples == 0 {
            return Err(ConfigError::new(
                "sensing.tilt.samples",
                self.tilt.samples,
                "at least 1 sample",
            ));
        }
        ConfigError::check_positive("sensing.tilt.interval_s", self.tilt.interval_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_counts_a_scan_per_height_and_per_angle() {
        let plan = SensingPlan {
            sweeps: vec![
                Sweep::Vertical {
                    x_m: 0.2,
                    heights_above_top_mm: vec![100.0, 200.0, 300.0],
                },
                Sweep::Tilt {
                    x_m: 0.3,
                    z_m: 0.5,
                    pitch_deg: StepRange {
                        from: 0.0,
                        to: 40.0,
                        step: 5.0,
                    },
                },
            ],
            ..SensingPlan::default()
        };
        let counts: Vec<usize> = plan.sweeps.iter().map(Sweep::scan_count).collect();
        println!("scans per sweep {counts:?}, in all {}", plan.scan_count());
        assert_eq!(counts, [3, 9]);
        assert_eq!(plan.scan_count(), 12);
    }

    #[test]
    fn a_bad_value_is_named_by_its_field_value_and_what_it_must_be() {
        let mut plan = SensingPlan::default();
        plan.settle.hold_s = -1.0;
        let err = plan.validate().expect_err("a negative hold");
        assert_eq!(err.field, "sensing.settle.hold_s");
        assert_eq!(err.value, "-1");
        assert_eq!(err.expected, "a finite value > 0");
        let plan = SensingPlan {
            sweeps: vec![Sweep::Tilt {
                x_m: 0.3,
                z_m: 0.5,
                pitch_deg: StepRange {
                    from: 0.0,
                    to: 90.0,
                    step: 0.0,
                },
            }],
            ..SensingPlan::default()
        };
        let err = plan.validate().expect_err("a zero step");
        assert_eq!(err.field, "sensing.sweep[0].pitch_deg.step");
        assert_eq!(err.value, "0");
        assert!(err.expected.contains("positive"), "{err}");
    }

    #[test]
    fn the_papers_tilt_ranges_have_the_papers_counts() {
        let valley = StepRange {
            from: 0.0,
            to: 90.0,
            step: 1.8,
        }
        .angles_rad()
        .expect("valid");
        assert_eq!(valley.len(), 51);
        assert!(
            (valley[50].to_degrees() - 90.0).abs() < 1e-9,
            "{}",
            valley[50].to_degrees()
        );
        let cave = StepRange {
            from: 0.0,
            to: 70.0,
            step: 1.8,
        }
        .angles_rad()
        .expect("valid");
        assert_eq!(cave.len(), 39, "0..70 in 1.8 deg steps ends at 68.4");
        let down = StepRange {
            from: 215.0,
            to: 145.0,
            step: 1.8,
        }
        .angles_rad()
        .expect("valid");
        assert_eq!(down.len(), 39);
        assert!(down[1] < down[0]);
        assert!(
            StepRange {
                from: 0.0,
                to: 1.0,
                step: 0.0
            }
            .angles_rad()
            .is_err()
        );
    }
}
