//! The emulated 3-axis accelerometer on the body's main board: the specific force at
//! imu_link (from the world's tracked acceleration) plus a MEMS sensor's white noise and a
//! constant per-axis bias, both seeded. Its configuration is `[sensors.accelerometer]`.

use crawler_robot::devices::AccelSample;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::Deserialize;

use crate::error::{Result, SimError};
use crate::noise_mode::NoiseMode;
use crate::world::SimWorld;

/// The URDF link of the accelerometer: its origin is the sensing point, its axes the
/// sensor's axes.
pub const IMU_LINK: &str = "imu_link";

/// ChaCha stream of the accelerometer's bias and noise (the range finder uses stream 1).
const NOISE_STREAM: u64 = 2;

/// The accelerometer's error model. Every field is optional.
///
/// The defaults are those of an analog MEMS accelerometer of the ADXL335 class (the kind
/// a hobby-grade body board of the paper's era carries) read through its output filter.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AccelerometerConfig {
    /// Standard deviation of the white noise on each axis of each sample, m/s^2. Default
    /// 0.026: the ADXL335's noise density of 300 ug/sqrt(Hz) over the noise bandwidth of
    /// a 50 Hz single-pole output filter (pi/2 * 50 Hz = 78.5 Hz): 300e-6 * 9.81 *
    /// sqrt(78.5) = 0.026 m/s^2, a tilt noise of 0.15 deg.
    pub noise_sigma_mps2: f64,
    /// Standard deviation of the constant bias of each axis, drawn once per seed, m/s^2.
    /// Default 0.03: what is left after the usual one-time zero-g calibration is mostly
    /// temperature drift (ADXL335: +-1 mg/degC), a few mg (3 mg = 0.03 m/s^2, a tilt error
    /// of 0.17 deg) over the temperature change of a run.
    pub bias_sigma_mps2: f64,
    /// Cutoff of the single-pole output filter the readings pass through, Hz. Default 50:
    /// the ADXL335's bandwidth with a 0.1 uF capacitor on each output (its datasheet's
    /// 1 / (2 pi 32 kOhm C)), the usual choice for tilt sensing. The twin's readings then
    /// follow the body's motion as the part does, and not the solver's step-to-step jitter.
    pub bandwidth_hz: f64,
}

impl Default for AccelerometerConfig {
    fn default() -> Self {
        Self {
            noise_sigma_mps2: 0.026,
            bias_sigma_mps2: 0.03,
            bandwidth_hz: 50.0,
        }
    }
}

impl AccelerometerConfig {
    /// `Ok`, or the dotted field (under `prefix`) and what is wrong with it.
    pub(crate) fn validate(&self, prefix: &str) -> std::result::Result<(), (String, String)> {
        for (field, value) in [
            ("noise_sigma_mps2", self.noise_sigma_mps2),
            ("bias_sigma_mps2", self.bias_sigma_mps2),
        ] {
            if !(0.0..=10.0).contains(&value) {
                return Err((
                    format!("{prefix}.{field}"),
                    format!("{value} is outside the allowed range [0, 10]"),
                ));
            }
        }
        if !(self.bandwidth_hz > 0.0 && self.bandwidth_hz <= 1e4) {
            return Err((
                format!("{prefix}.bandwidth_hz"),
                format!(
                    "{} is outside the allowed range (0, 10000]",
                    self.bandwidth_hz
                ),
            ));
        }
        Ok(())
    }
}

/// One emulated accelerometer.
#[derive(Debug, Clone)]
pub struct AccelerometerEmulator {
    noise_sigma_mps2: f64,
    bias_mps2: Vector3<f64>,
    /// The noise stream; `None` in [`NoiseMode::None`].
    noise: Option<ChaCha8Rng>,
    /// The sensing axes in imu_link (the part's misalignment on its board and body).
    imu_from_sensor: nalgebra::UnitQuaternion<f64>,
}

impl AccelerometerEmulator {
    /// An accelerometer with `config`'s noise, and its bias and noise drawn from a stream
    /// seeded by `seed`; exact with [`NoiseMode::None`].
    pub fn new(config: &AccelerometerConfig, seed: u64, noise: NoiseMode) -> Self {
        match noise {
            NoiseMode::None => Self {
                noise_sigma_mps2: 0.0,
                bias_mps2: Vector3::zeros(),
                noise: None,
                imu_from_sensor: nalgebra::UnitQuaternion::identity(),
            },
            NoiseMode::Default => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(NOISE_STREAM);
                let bias_mps2 = Vector3::from_fn(|_, _| {
                    config.bias_sigma_mps2 * rng.sample::<f64, _>(StandardNormal)
                });
                Self {
                    noise_sigma_mps2: config.noise_sigma_mps2,
                    bias_mps2,
                    noise: Some(rng),
                    imu_from_sensor: nalgebra::UnitQuaternion::identity(),
                }
            }
        }
    }

    /// The same accelerometer with its axes turned by roll, pitch, yaw (rad) from imu_link's:
    /// it reports the specific force along its own axes.
    pub fn with_misalignment(mut self, rpy_rad: [f64; 3]) -> Self {
        let [roll, pitch, yaw] = rpy_rad;
        self.imu_from_sensor = nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        self
    }

    /// The bias this unit was given, m/s^2 per axis of imu_link.
    pub fn bias_mps2(&self) -> Vector3<f64> {
        self.bias_mps2
    }

    /// A sample now: the specific force at imu_link in imu_link through the output
    /// filter, plus bias and noise.
    /// Fails if the robot has no imu_link or the simulation is no longer finite.
    pub fn sample(&mut self, world: &SimWorld) -> Result<AccelSample> {
        let exact_mps2 = world
            .imu_specific_force_mps2()
            .ok_or_else(missing_imu_link)?;
        if !exact_mps2.iter().all(|v| v.is_finite()) {
            return Err(SimError::Unstable {
                time_s: world.time().as_secs_f64(),
                detail: format!("the specific force at {IMU_LINK} {exact_mps2:?} is not finite"),
            });
        }
        let noise_mps2 = match &mut self.noise {
            Some(rng) => Vector3::from_fn(|_, _| {
                self.noise_sigma_mps2 * rng.sample::<f64, _>(StandardNormal)
            }),
            None => Vector3::zeros(),
        };
        let along_axes_mps2 = self.imu_from_sensor.inverse_transform_vector(&exact_mps2);
        Ok(AccelSample {
            stamp: world.time(),
            specific_force_mps2: along_axes_mps2 + self.bias_mps2 + noise_mps2,
        })
    }
}

/// The error for a robot without an imu_link.
pub(crate) fn missing_imu_link() -> SimError {
    SimError::Model {
        source_name: "robot description".into(),
        detail: format!(
            "the emulated accelerometer sits at the link '{IMU_LINK}', and the robot has none"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bias_is_drawn_once_per_seed_and_absent_without_noise() {
        let config = AccelerometerConfig::default();
        let a = AccelerometerEmulator::new(&config, 1, NoiseMode::Default).bias_mps2();
        let again = AccelerometerEmulator::new(&config, 1, NoiseMode::Default).bias_mps2();
        let other = AccelerometerEmulator::new(&config, 2, NoiseMode::Default).bias_mps2();
        let none = AccelerometerEmulator::new(&config, 1, NoiseMode::None).bias_mps2();
        println!("bias seed 1 {a:?}, seed 2 {other:?}");
        assert_eq!(a, again);
        assert_ne!(a, other);
        assert_eq!(none, Vector3::zeros());
        assert!(
            a.iter().all(|b| b.abs() < 4.0 * config.bias_sigma_mps2),
            "{a:?}"
        );
    }

    #[test]
    fn a_negative_sigma_is_named() {
        let config = AccelerometerConfig {
            bias_sigma_mps2: -0.1,
            ..AccelerometerConfig::default()
        };
        let (field, detail) = config
            .validate("sensors.accelerometer")
            .expect_err("negative");
        assert_eq!(field, "sensors.accelerometer.bias_sigma_mps2");
        assert!(detail.contains("-0.1"), "{detail}");
    }
}
