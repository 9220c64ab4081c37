//! The twin behind the robot's device traits: what the controller drives on the simulator.

use std::time::Duration;

use crawler_robot::devices::{ArmServos, Clock, DeviceError, TrackDrive, TrackSpeeds, TrackTravel};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::time::Timestamp;

use crate::error::SimError;
use crate::world::SimWorld;

/// The simulated robot as the host code sees it. Waiting on its clock steps the physics.
#[derive(Debug)]
pub struct SimBackend {
    world: SimWorld,
}

impl SimBackend {
    /// Wraps a built world.
    pub fn new(world: SimWorld) -> Self {
        Self { world }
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
            if !(target_rad >= limits.lower_rad && target_rad <= limits.upper_rad) {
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

    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError> {
        let angles = self.world.joint_angles();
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
