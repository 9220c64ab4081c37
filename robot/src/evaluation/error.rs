//! The evaluation module's errors as one enum, and their conversion to the crate's
//! [`Error`](crate::Error).

use super::{ConfigError, FaceError, FitError, ReferenceError, RowError, StairsError};

/// Any error of the evaluation functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvaluationError {
    /// A plane fit failed.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// A face description is invalid.
    #[error(transparent)]
    Face(#[from] FaceError),
    /// A configuration field is out of range.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A reference point could not be measured.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// Stairs could not be measured.
    #[error(transparent)]
    Stairs(#[from] StairsError),
    /// A table row has a non-finite input.
    #[error(transparent)]
    Row(#[from] RowError),
}

/// Lets `?` lift each evaluation error straight into the crate's error.
macro_rules! into_crate_error {
    ($($error:ty),*) => {$(
        impl From<$error> for crate::Error {
            fn from(err: $error) -> Self {
                Self::Evaluation(EvaluationError::from(err))
            }
        }
    )*};
}

into_crate_error!(
    FitError,
    FaceError,
    ConfigError,
    ReferenceError,
    StairsError,
    RowError
);
