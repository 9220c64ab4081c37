//! One robot's errors, drawn from a profile and a seed: what the twin's servos, geometry,
//! range finder and accelerometer carry for a run. Each source draws from its own ChaCha
//! stream, so switching one source on or off leaves the others' values as they were.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{ErrorProfile, ErrorSource, LrfErrors, ProfileName};

/// First ChaCha stream of the profile's draws (1 and 2 are the sensors' noise).
const FIRST_STREAM: u64 = 16;

/// One servo's errors.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ServoErrors {
    /// Where its neutral really is, against the nominal, rad.
    pub zero_offset_rad: f64,
    /// Full width of its dead band, rad.
    pub deadband_rad: f64,
    /// Full width of the play between its output and its link, rad.
    pub backlash_rad: f64,
}

/// This robot's geometry against its description.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct KinematicErrors {
    /// The shoulder bracket's height (shoulder joint origin z) over the nominal, m.
    pub shoulder_height_m: f64,
    /// The upper arm's and the forearm's length over the nominal, m.
    pub link_length_m: [f64; 2],
    /// Each arm joint's zero (its origin's pitch), shoulder, elbow, wrist, rad.
    pub joint_zero_rad: [f64; 3],
    /// The scan origin's offset on its bracket, in the laser frame, m.
    pub sensor_mount_m: [f64; 3],
    /// The scan frame's rotation on its bracket (roll, pitch, yaw about the laser axes),
    /// rad.
    pub sensor_mount_rad: [f64; 3],
}

/// Everything one twin robot errs by, as drawn: the run's ground truth of its errors.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RobotErrors {
    /// The profile drawn from.
    pub profile: ProfileName,
    /// The sources that are on.
    pub sources: Vec<ErrorSource>,
    /// Shoulder, elbow, wrist.
    pub servos: [ServoErrors; 3],
    /// The arm's geometry.
    pub kinematics: KinematicErrors,
    /// The range finder's systematic range errors.
    pub lrf: LrfErrors,
    /// Full divergence of the beam for mixed pixels, rad; `None`: one ray per beam.
    pub mixed_pixel_divergence_rad: Option<f64>,
    /// The accelerometer's axes against base_link (roll, pitch, yaw), rad.
    pub accelerometer_misalignment_rad: [f64; 3],
}

impl RobotErrors {
    /// No errors at all: the ideal twin.
    pub fn none() -> Self {
        Self::default()
    }
}

/// A uniform draw in `[-limit, limit]`.
fn within(rng: &mut ChaCha8Rng, limit: f64) -> f64 {
    if limit > 0.0 {
        rng.random_range(-limit..=limit)
    } else {
        0.0
    }
}

impl ErrorProfile {
    /// This profile's errors for the robot of `seed` (of `robot_seed` when it is given).
    pub fn draw(&self, seed: u64) -> RobotErrors {
        let seed = self.robot_seed.unwrap_or(seed);
        let stream = |source: ErrorSource| {
            let index = ErrorSource::ALL
                .iter()
                .position(|s| *s == source)
                .unwrap_or(0) as u64;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(FIRST_STREAM + index);
            rng
        };
        let on = |source| self.is_on(source);
        let mut errors = RobotErrors {
            profile: self.name,
            sources: self.sources_on(),
            ..RobotErrors::none()
        };
        let servo = &self.servo;
        let mut zero = stream(ErrorSource::ServoZeroOffsets);
        for s in &mut errors.servos {
            if on(ErrorSource::ServoDeadband) {
                s.deadband_rad = servo.deadband_deg.to_radians();
            }
            if on(ErrorSource::ServoBacklash) {
                s.backlash_rad = servo.backlash_deg.to_radians();
            }
            if on(ErrorSource::ServoZeroOffsets) {
                s.zero_offset_rad = within(&mut zero, servo.zero_offset_limit_deg.to_radians());
            }
        }
        if on(ErrorSource::KinematicErrors) {
            let k = &self.kinematics;
            let mut rng = stream(ErrorSource::KinematicErrors);
            let length_m = k.link_length_mm * 1e-3;
            errors.kinematics = KinematicErrors {
                shoulder_height_m: within(&mut rng, k.shoulder_height_mm * 1e-3),
                link_length_m: [within(&mut rng, length_m), within(&mut rng, length_m)],
                joint_zero_rad: [(); 3].map(|_| within(&mut rng, k.joint_zero_deg.to_radians())),
                sensor_mount_m: [(); 3].map(|_| within(&mut rng, k.sensor_mount_mm * 1e-3)),
                sensor_mount_rad: [(); 3]
                    .map(|_| within(&mut rng, k.sensor_mount_deg.to_radians())),
            };
        }
        let lrf = &self.lrf;
        if on(ErrorSource::WarmupDrift) {
            let mut rng = stream(ErrorSource::WarmupDrift);
            errors.lrf.warmup_offset_at_power_on_m =
                within(&mut rng, 0.5 * lrf.warmup_drift_pp_mm * 1e-3);
            errors.lrf.warmup_time_constant_s = lrf.warmup_settle_min * 60.0 / 3.0;
            errors.lrf.warmup_elapsed_at_start_s = lrf.warmup_elapsed_min * 60.0;
        }
        if on(ErrorSource::UnitOffset) {
            let mut rng = stream(ErrorSource::UnitOffset);
            errors.lrf.unit_offset_m = within(&mut rng, lrf.unit_offset_limit_mm * 1e-3);
        }
        errors.lrf.distance_bias = on(ErrorSource::DistanceBias);
        errors.lrf.incidence_bias = on(ErrorSource::IncidenceBias);
        if on(ErrorSource::MixedPixels) {
            errors.mixed_pixel_divergence_rad = Some(self.lrf.spot_divergence_mrad * 1e-3);
        }
        if on(ErrorSource::AccelerometerMisalignment) {
            let mut rng = stream(ErrorSource::AccelerometerMisalignment);
            let limit = self.accelerometer.misalignment_deg.to_radians();
            errors.accelerometer_misalignment_rad = [(); 3].map(|_| within(&mut rng, limit));
        }
        errors
    }
}
