//! The emulated 3-axis accelerometer on the body's main board: the specific force at
//! imu_link (from the world's tracked acceleration) plus a MEMS sensor's white noise and a
//! constant per-axis bias, both seeded. Its configuration is `[sensors.accelerometer]`
//! ([`AccelerometerConfig`], scenario data).

use crawler_robot::devices::AccelSample;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::{Result, SimError};
use crate::noise_mode::NoiseMode;
pub use crate::scenario::AccelerometerConfig;
pub use crate::world::IMU_LINK;
use crate::world::SimWorld;

/// ChaCha stream of the accelerometer's bias and noise (the range finder uses stream 1).
const NOISE_STREAM: u64 = 2;
/// ChaCha stream of the monitoring copy's noise ([`AccelerometerEmulator::monitor`]).
const MONITOR_STREAM: u64 = 3;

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

    /// The same unit (bias, axes, noise level) drawing its noise from a stream of its own
    /// seeded by `seed`: what the outputs sample the accelerometer with between the
    /// controller's reads, so that watching a run never changes the readings it acts on.
    pub fn monitor(&self, seed: u64) -> Self {
        let noise = self.noise.as_ref().map(|_| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(MONITOR_STREAM);
            rng
        });
        Self {
            noise,
            ..self.clone()
        }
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
        let err = config
            .validate()
            .map_err(|err| err.in_table("sensors.accelerometer"))
            .expect_err("negative");
        assert_eq!(err.field, "sensors.accelerometer.bias_sigma_mps2");
        assert!(err.to_string().contains("-0.1"), "{err}");
        assert_eq!(err.value, "-0.1");
    }
}
