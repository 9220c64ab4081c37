//! The crate's error type: one enum over the typed errors of its modules.

use crate::description::DescriptionError;
use crate::devices::DeviceError;
use crate::evaluation::EvaluationError;
use crate::kinematics::IkError;

/// Any error of the robot-side code.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The robot description (URDF) could not be read or is not one this code can use.
    #[error(transparent)]
    Description(#[from] DescriptionError),
    /// An arm target the inverse kinematics cannot reach.
    #[error(transparent)]
    Ik(#[from] IkError),
    /// A sensing run could not be carried out.
    #[error(transparent)]
    Sensing(#[from] crate::sensing::SensingError),
    /// A device (simulated or real) failed.
    #[error(transparent)]
    Device(#[from] DeviceError),
    /// A point-cloud evaluation (plane fit, reference point, stairs) failed.
    #[error(transparent)]
    Evaluation(#[from] EvaluationError),
    /// A mapping step (model interpolation, bracket choice, ICP registration) failed.
    #[error(transparent)]
    Mapping(#[from] crate::mapping::MappingError),
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
