//! The mapping module's errors as one enum, and their conversion to the crate's
//! [`Error`](crate::Error).

use super::{BracketError, IcpError, InterpolationError};

/// Any error of the mapping functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MappingError {
    /// A registration failed.
    #[error(transparent)]
    Icp(#[from] IcpError),
    /// An interpolated model could not be built.
    #[error(transparent)]
    Interpolation(#[from] InterpolationError),
    /// The model scans could not be chosen.
    #[error(transparent)]
    Bracket(#[from] BracketError),
}

/// Lets `?` lift each mapping error straight into the crate's error.
macro_rules! into_crate_error {
    ($($error:ty),*) => {$(
        impl From<$error> for crate::Error {
            fn from(err: $error) -> Self {
                Self::Mapping(MappingError::from(err))
            }
        }
    )*};
}

into_crate_error!(IcpError, InterpolationError, BracketError);
