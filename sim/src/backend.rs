//! The twin behind the robot's device traits: what the controller drives on the simulator.
//! The world provides tracks, arm and clock; the emulated URG-04LX and accelerometer are
//! built here from the same scenario, with their noise seeded, so a run repeats bit for bit.

use std::time::Duration;

use crawler_robot::devices::{
    AccelSample, Accelerometer, ArmServos, Clock, DeviceError, LaserScan, RangeFinder, TrackDrive,
    TrackSpeeds, TrackTravel,
};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::time::Timestamp;

use crate::accelerometer::{AccelerometerEmulator, IMU_LINK, missing_imu_link};
use crate::error::SimError;
use crate::lrf::{LASER_LINK, LrfEmulator, ScanTruth, missing_laser_link};
use crate::noise_mode::NoiseMode;
use crate::profile::RobotErrors;
use crate::scenario::Scenario;
use crate::world::SimWorld;

/// The simulated robot as the host code sees it. Waiting on its clock, or scanning, steps
/// the physics.
#[derive(Debug)]
pub struct SimBackend {
    world: SimWorld,
    lrf: LrfEmulator,
    accelerometer: AccelerometerEmulator,
    /// The accelerometer as the outputs sample it, on a noise stream of its own.
    monitor: AccelerometerEmulator,
    /// Ground truth of every scan taken through [`RangeFinder::scan`], in order.
    scan_truths: Vec<ScanTruth>,
    /// What this robot errs by (none for the ideal twin).
    errors: RobotErrors,
}

impl SimBackend {
    /// The robot of `world` (built from `scenario`) with its sensors: the URG-04LX sees
    /// `scenario`'s scene and both sensors use `scenario.sensors`; their noise is drawn
    /// from streams seeded by `seed`, or left out with [`NoiseMode::None`]. Fails if the
    /// robot has no `laser` or `imu_link` link.
    pub fn new(
        world: SimWorld,
        scenario: &Scenario,
        seed: u64,
        noise: NoiseMode,
    ) -> Result<Self, SimError> {
        Self::with_errors(world, scenario, seed, noise, &RobotErrors::none())
    }

    /// The same robot with its sensors erring by `errors` (range offset, sensor mount,
    /// mixed pixels, accelerometer misalignment); `world` should have been built with the
    /// same errors ([`SimWorld::with_errors`]).
    pub fn with_errors(
        world: SimWorld,
        scenario: &Scenario,
        seed: u64,
        noise: NoiseMode,
        errors: &RobotErrors,
    ) -> Result<Self, SimError> {
        if world.world_from_link(LASER_LINK).is_none() {
            return Err(missing_laser_link());
        }
        if world.world_from_link(IMU_LINK).is_none() {
            return Err(missing_imu_link());
        }
        let accelerometer =
            AccelerometerEmulator::new(&scenario.sensors.accelerometer, seed, noise)
                .with_misalignment(errors.accelerometer_misalignment_rad);
        Ok(Self {
            lrf: LrfEmulator::with_errors(
                &scenario.scene,
                &scenario.sensors.lrf,
                seed,
                noise,
                errors,
            ),
            monitor: accelerometer.monitor(seed),
            accelerometer,
            world,
            scan_truths: Vec::new(),
            errors: errors.clone(),
        })
    }

    /// The twin of `scenario` with the robot of `description`: its error profile drawn for
    /// `seed` ([`ErrorProfile::draw`](crate::profile::ErrorProfile::draw)), the world
    /// built and the sensors erring by it, their noise seeded by `seed`. The one way a run
    /// builds its twin.
    pub fn from_scenario(
        scenario: &Scenario,
        description: &crawler_robot::description::RobotDescription,
        seed: u64,
        noise: NoiseMode,
    ) -> Result<Self, SimError> {
        let errors = scenario.profile.draw(seed);
        let world = SimWorld::with_errors(scenario, description, &errors)?;
        Self::with_errors(world, scenario, seed, noise, &errors)
    }

    /// What this robot errs by: the ground truth of its error profile.
    pub fn errors(&self) -> &RobotErrors {
        &self.errors
    }

    /// The emulated URG-04LX (its scene, model and `cast_scan_at` for fixed poses).
    pub fn lrf(&self) -> &LrfEmulator {
        &self.lrf
    }

    /// The emulated URG-04LX, to reset its counter.
    pub fn lrf_mut(&mut self) -> &mut LrfEmulator {
        &mut self.lrf
    }

    /// Ground truth of every scan taken so far through [`RangeFinder::scan`], in the order
    /// taken: the robot's and the sensor's poses when the first beam was taken.
    pub fn scan_truths(&self) -> &[ScanTruth] {
        &self.scan_truths
    }

    /// An accelerometer sample for the outputs, from the same unit on a noise stream of its
    /// own: never changes what the controller's own reads return.
    pub fn monitor_acceleration(&mut self) -> Result<AccelSample, DeviceError> {
        self.monitor
            .sample(&self.world)
            .map_err(|err| Self::backend_error("accelerometer", err))
    }

    /// The emulated accelerometer (its bias, for ground truth).
    pub fn accelerometer(&self) -> &AccelerometerEmulator {
        &self.accelerometer
    }

    /// The world, for ground truth.
    pub fn world(&self) -> &SimWorld {
        &self.world
    }

    /// The world, to change it outside the device traits (tests, scenario set-up).
    pub fn world_mut(&mut self) -> &mut SimWorld {
        &mut self.world
    }

    fn backend_error(device: &'static str, err: SimError) -> DeviceError {
        DeviceError::Backend {
            device,
            source: Box::new(err),
        }
    }
}

impl TrackDrive for SimBackend {
    fn set_track_speeds(&mut self, speeds: TrackSpeeds) -> Result<(), DeviceError> {
        if !(speeds.left_mps.is_finite() && speeds.right_mps.is_finite()) {
            return Err(DeviceError::Rejected {
                device: "track drive",
                detail: format!("track speeds {speeds:?} must be finite"),
            });
        }
        self.world.set_track_speeds(speeds);
        Ok(())
    }

    fn track_travel(&mut self) -> Result<TrackTravel, DeviceError> {
        let [left_m, right_m] = self.world.tracks().travel_m();
        Ok(TrackTravel {
            stamp: self.world.time(),
            left_m,
            right_m,
        })
    }
}

impl ArmServos for SimBackend {
    fn set_joint_targets(&mut self, targets: ArmJoints) -> Result<(), DeviceError> {
        for (servo, target_rad) in self.world.servos().iter().zip(targets.to_array()) {
            let limits = servo.limits();
            if !limits.admits(target_rad) {
                return Err(DeviceError::Rejected {
                    device: "arm",
                    detail: format!(
                        "joint '{}' target {:.2} deg is outside its limits {:.2}..{:.2} deg",
                        servo.joint_name(),
                        target_rad.to_degrees(),
                        limits.lower_rad.to_degrees(),
                        limits.upper_rad.to_degrees()
                    ),
                });
            }
        }
        self.world.set_joint_targets(targets);
        Ok(())
    }

    /// The servos' own readings: the joint angle less each servo's zero offset (a servo
    /// whose neutral is off reads its command when it rests there).
    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError> {
        let physical = self.world.joint_angles().to_array();
        let angles = ArmJoints::from_array(
            [0, 1, 2].map(|i| physical[i] - self.errors.servos[i].zero_offset_rad),
        );
        if angles.to_array().iter().all(|a| a.is_finite()) {
            Ok(angles)
        } else {
            Err(Self::backend_error(
                "arm",
                SimError::Unstable {
                    time_s: self.world.time().as_secs_f64(),
                    detail: format!("joint angles {angles:?} are not finite"),
                },
            ))
        }
    }
}

impl Clock for SimBackend {
    fn now(&self) -> Timestamp {
        self.world.time()
    }

    fn wait(&mut self, span: Duration) -> Result<(), DeviceError> {
        self.world
            .advance(span)
            .map_err(|err| Self::backend_error("twin", err))
    }
}

impl RangeFinder for SimBackend {
    fn scan(&mut self) -> Result<LaserScan, DeviceError> {
        let (scan, truth) = self
            .lrf
            .scan(&mut self.world)
            .map_err(|err| Self::backend_error("range finder", err))?;
        self.scan_truths.push(truth);
        Ok(scan)
    }
}

impl Accelerometer for SimBackend {
    fn read_acceleration(&mut self) -> Result<AccelSample, DeviceError> {
        self.accelerometer
            .sample(&self.world)
            .map_err(|err| Self::backend_error("accelerometer", err))
    }
}
