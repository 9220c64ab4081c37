//! Error profiles: how far the twin errs like the real robot. `ideal` is the exact twin
//! (the pipeline checked against itself); `real` adds the errors of the paper's robot,
//! each seeded, each switchable, every value taken from a source cited on its field and
//! never fitted to the paper's Tables I and II (those are what the profile is judged by).
//!
//! [`ErrorProfile`] is the scenario's `[profile]` section; [`ErrorProfile::draw`] turns it
//! and a seed into one robot's errors ([`RobotErrors`]), which the world, the servos, the
//! range finder and the accelerometer then carry.

mod draw;
mod lrf_errors;
pub mod measured_04lx;
mod params;
mod perturb;

use crawler_robot::ConfigError;
use serde::{Deserialize, Serialize};

pub use draw::{KinematicErrors, RobotErrors, ServoErrors};
pub use lrf_errors::LrfErrors;
pub use params::{AccelerometerErrorParams, KinematicParams, LrfErrorParams, ServoParams};
pub use perturb::perturb_description;

/// Which profile a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileName {
    /// The exact twin: no error source on unless switched on one by one.
    #[default]
    Ideal,
    /// The paper's robot: every error source on unless switched off.
    Real,
}

impl ProfileName {
    /// `ideal` or `real`.
    pub fn key(self) -> &'static str {
        match self {
            Self::Ideal => "ideal",
            Self::Real => "real",
        }
    }
}

impl std::fmt::Display for ProfileName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl std::str::FromStr for ProfileName {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "ideal" => Ok(Self::Ideal),
            "real" => Ok(Self::Real),
            _ => Err(format!("profile '{text}' must be 'ideal' or 'real'")),
        }
    }
}

/// One error source of the real robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorSource {
    /// The host has no servo angle feedback: eq. (1) uses the commanded angles, and the
    /// arm is waited for by time, not by reading it.
    CommandedAngles,
    /// Each servo stops anywhere within its dead band of the command.
    ServoDeadband,
    /// Play between each servo's output and its link, taken up by the gravity load.
    ServoBacklash,
    /// Each servo's neutral off its nominal angle.
    ServoZeroOffsets,
    /// This robot's link lengths, joint zeros and sensor mount off the description.
    KinematicErrors,
    /// The URG-04LX's warm-up drift: an offset of every range that settles with time
    /// since power-on.
    WarmupDrift,
    /// Beams straddling a depth edge read a range between the two surfaces.
    MixedPixels,
    /// The accelerometer's axes off base_link's.
    AccelerometerMisalignment,
    /// This URG-04LX unit's constant range offset.
    UnitOffset,
    /// The head-on reading's error changing with distance.
    DistanceBias,
    /// Readings shortened (and at 80 deg beyond 0.9 m lengthened, then lost) by the
    /// incidence angle, as measured.
    IncidenceBias,
}

impl ErrorSource {
    /// Every source, in order.
    /// Every source, in order. A source's place here is its draw's random stream, so new
    /// sources go at the end and the others keep their values.
    pub const ALL: [Self; 11] = [
        Self::CommandedAngles,
        Self::ServoDeadband,
        Self::ServoBacklash,
        Self::ServoZeroOffsets,
        Self::KinematicErrors,
        Self::WarmupDrift,
        Self::MixedPixels,
        Self::AccelerometerMisalignment,
        Self::UnitOffset,
        Self::DistanceBias,
        Self::IncidenceBias,
    ];

    /// The scenario key of the source's switch.
    pub fn key(self) -> &'static str {
        match self {
            Self::CommandedAngles => "commanded_angles",
            Self::ServoDeadband => "servo_deadband",
            Self::ServoBacklash => "servo_backlash",
            Self::ServoZeroOffsets => "servo_zero_offsets",
            Self::KinematicErrors => "kinematic_errors",
            Self::WarmupDrift => "warmup_drift",
            Self::MixedPixels => "mixed_pixels",
            Self::AccelerometerMisalignment => "accelerometer_misalignment",
            Self::UnitOffset => "unit_offset",
            Self::DistanceBias => "distance_bias",
            Self::IncidenceBias => "incidence_bias",
        }
    }
}

/// The scenario's `[profile]`: the profile, a switch per source (absent: the profile's
/// default, on for `real` and off for `ideal`), and the values of each source.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ErrorProfile {
    /// `ideal` (default) or `real`.
    pub name: ProfileName,
    /// The robot whose errors are drawn, when it is not the run's: with it, runs of other
    /// seeds are the same robot (its calibration, offsets and tolerances) with other noise,
    /// as a lab's many runs of its one robot are. Default: the run's seed, a robot per seed.
    pub robot_seed: Option<u64>,
    /// Switch of [`ErrorSource::CommandedAngles`].
    pub commanded_angles: Option<bool>,
    /// Switch of [`ErrorSource::ServoDeadband`].
    pub servo_deadband: Option<bool>,
    /// Switch of [`ErrorSource::ServoBacklash`].
    pub servo_backlash: Option<bool>,
    /// Switch of [`ErrorSource::ServoZeroOffsets`].
    pub servo_zero_offsets: Option<bool>,
    /// Switch of [`ErrorSource::KinematicErrors`].
    pub kinematic_errors: Option<bool>,
    /// Switch of [`ErrorSource::WarmupDrift`].
    pub warmup_drift: Option<bool>,
    /// Switch of [`ErrorSource::MixedPixels`].
    pub mixed_pixels: Option<bool>,
    /// Switch of [`ErrorSource::AccelerometerMisalignment`].
    pub accelerometer_misalignment: Option<bool>,
    /// Switch of [`ErrorSource::UnitOffset`].
    pub unit_offset: Option<bool>,
    /// Switch of [`ErrorSource::DistanceBias`].
    pub distance_bias: Option<bool>,
    /// Switch of [`ErrorSource::IncidenceBias`].
    pub incidence_bias: Option<bool>,
    /// The servos' values.
    pub servo: ServoParams,
    /// The kinematic tolerances.
    pub kinematics: KinematicParams,
    /// The range finder's values.
    pub lrf: LrfErrorParams,
    /// The accelerometer's values.
    pub accelerometer: AccelerometerErrorParams,
}

impl ErrorProfile {
    /// Whether `source` is on: its switch if given, else the profile's default.
    pub fn is_on(&self, source: ErrorSource) -> bool {
        let switch = match source {
            ErrorSource::CommandedAngles => self.commanded_angles,
            ErrorSource::ServoDeadband => self.servo_deadband,
            ErrorSource::ServoBacklash => self.servo_backlash,
            ErrorSource::ServoZeroOffsets => self.servo_zero_offsets,
            ErrorSource::KinematicErrors => self.kinematic_errors,
            ErrorSource::WarmupDrift => self.warmup_drift,
            ErrorSource::MixedPixels => self.mixed_pixels,
            ErrorSource::AccelerometerMisalignment => self.accelerometer_misalignment,
            ErrorSource::UnitOffset => self.unit_offset,
            ErrorSource::DistanceBias => self.distance_bias,
            ErrorSource::IncidenceBias => self.incidence_bias,
        };
        switch.unwrap_or(self.name == ProfileName::Real)
    }

    /// The sources that are on, in [`ErrorSource::ALL`] order.
    pub fn sources_on(&self) -> Vec<ErrorSource> {
        ErrorSource::ALL
            .into_iter()
            .filter(|s| self.is_on(*s))
            .collect()
    }

    /// `Ok`, or the error naming the dotted field (`profile.lrf.warmup_settle_min`).
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        let in_table = |table: &'static str| move |err: ConfigError| err.in_table(table);
        self.servo.validate().map_err(in_table("profile.servo"))?;
        self.kinematics
            .validate()
            .map_err(in_table("profile.kinematics"))?;
        self.lrf.validate().map_err(in_table("profile.lrf"))?;
        self.accelerometer
            .validate()
            .map_err(in_table("profile.accelerometer"))
    }
}

#[cfg(test)]
mod tests;
