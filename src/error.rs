//! The experiment library's error: what failed, where, and with what, as one enum.

use std::path::PathBuf;

/// Everything the experiment library can fail with. Each variant names the file, field,
/// link or step that failed, so a message explains itself.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or writing a file failed.
    #[error("{action} {}: {source}", path.display())]
    Io {
        /// What was being done: "creating", "reading", "writing".
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// A file's content is not what its format says (a run's report, scan log, truth log,
    /// DEVICES.toml): the file, the line or field, and what is wrong.
    #[error("{location}: {detail}")]
    Format {
        /// `file`, `file:line` or `file: field`.
        location: String,
        /// What is wrong.
        detail: String,
    },
    /// The scenario file is invalid.
    #[error(transparent)]
    Scenario(#[from] crawler_sim::scenario::ScenarioError),
    /// The robot description is invalid.
    #[error(transparent)]
    Description(#[from] crawler_robot::description::DescriptionError),
    /// The twin could not be built or stepped.
    #[error(transparent)]
    Sim(#[from] crawler_sim::SimError),
    /// The sensing plan or the drive cannot be carried out as given (checked before the
    /// robot moves).
    #[error(transparent)]
    Plan(Box<crawler_robot::sensing::SensingError>),
    /// The run stopped part-way; what it measured is kept.
    #[error(
        "the run stopped at t = {at_s:.3} s{}",
        scans.as_ref().map(|p| format!("; the scans taken so far are in {}", p.display())).unwrap_or_default()
    )]
    RunStopped {
        /// Robot time when it stopped, s.
        at_s: f64,
        /// Where the scans taken so far were written, if anywhere.
        scans: Option<PathBuf>,
        /// Why.
        #[source]
        source: Box<crawler_robot::sensing::SensingError>,
    },
    /// The ground truth needed to evaluate the run is not there.
    #[error("{0}")]
    MissingTruth(String),
    /// The evaluation could not measure the run (a face that is not in the scene, an
    /// unusable fit setting).
    #[error("{what}: {detail}")]
    Evaluation {
        /// What was being measured.
        what: String,
        /// Why it failed.
        detail: String,
    },
    /// A device could not be reached or failed outside a run.
    #[error("{what}: {source}")]
    Device {
        /// Which device and what was being done.
        what: String,
        /// The driver's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A setting given to the library is out of range.
    #[error("{setting}: {detail}")]
    InvalidSetting {
        /// The setting, as the user named it (`--seed`, `sensors.lrf.noise_scale`).
        setting: String,
        /// What is wrong and what is allowed.
        detail: String,
    },
    /// The rerun recording could not be opened or is incomplete.
    #[error("{0}")]
    Recording(String),
    /// A calibration could not be fitted.
    #[error(transparent)]
    Calibration(#[from] crawler_robot::calibration::CalibrationError),
    /// A calibration file could not be read or written.
    #[error(transparent)]
    CalibrationFile(#[from] crawler_robot::kinematics::CalibrationFileError),
}

impl From<crawler_robot::sensing::SensingError> for Error {
    fn from(err: crawler_robot::sensing::SensingError) -> Self {
        Self::Plan(Box::new(err))
    }
}

/// The experiment library's result.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An [`Error::Io`] for `action` on `path`.
    pub fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io {
            action,
            path,
            source,
        }
    }

    /// An [`Error::Format`] at `location`.
    pub fn format(location: impl std::fmt::Display, detail: impl std::fmt::Display) -> Self {
        Self::Format {
            location: location.to_string(),
            detail: detail.to_string(),
        }
    }

    /// An [`Error::InvalidSetting`].
    pub fn setting(setting: impl Into<String>, detail: impl Into<String>) -> Self {
        Self::InvalidSetting {
            setting: setting.into(),
            detail: detail.into(),
        }
    }
}
