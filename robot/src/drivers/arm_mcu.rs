//! The arm MCU: three servo angles set and read, in millidegrees on the wire.

use super::base_mcu::{backend, wrong};
use super::mcu_link::McuLink;
use crate::devices::{ArmServos, DeviceError};
use crate::kinematics::ArmJoints;
use crate::link::Transport;
use crate::mcu::{Request, Response};

/// The arm MCU over `T`.
#[derive(Debug)]
pub struct ArmMcu<T: Transport> {
    link: McuLink<T>,
}

impl<T: Transport> ArmMcu<T> {
    /// The arm MCU on `link`.
    pub fn new(link: McuLink<T>) -> Self {
        Self { link }
    }

    /// The link, for its statistics.
    pub fn link(&self) -> &McuLink<T> {
        &self.link
    }
}

fn to_mdeg(rad: f64) -> i32 {
    (rad.to_degrees() * 1000.0).round() as i32
}

impl<T: Transport> ArmServos for ArmMcu<T> {
    fn set_joint_targets(&mut self, targets: ArmJoints) -> Result<(), DeviceError> {
        let angles = targets.to_array();
        if !angles
            .iter()
            .all(|a| a.is_finite() && a.abs() <= std::f64::consts::PI)
        {
            return Err(DeviceError::Rejected {
                device: "arm",
                detail: format!("joint targets {targets:?} must be finite, within +-180 deg"),
            });
        }
        let request = Request::SetServos {
            mdeg: angles.map(to_mdeg),
        };
        match self.link.request(&request).map_err(backend)? {
            Response::Ack => Ok(()),
            reply => Err(wrong(&self.link, &request, reply)),
        }
    }

    fn joint_angles(&mut self) -> Result<ArmJoints, DeviceError> {
        match self.link.request(&Request::ReadServos).map_err(backend)? {
            Response::Servos { mdeg, .. } => {
                let [shoulder_rad, elbow_rad, wrist_rad] =
                    mdeg.map(|v| (f64::from(v) / 1000.0).to_radians());
                Ok(ArmJoints {
                    shoulder_rad,
                    elbow_rad,
                    wrist_rad,
                })
            }
            reply => Err(wrong(&self.link, &Request::ReadServos, reply)),
        }
    }
}
