//! What can be wrong with a scenario file.

use std::path::PathBuf;

use crawler_robot::ConfigError;

/// A scenario that could not be read or is not usable. Each names the file, and the line
/// or field.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read the scenario", path.display())]
    Io {
        /// The scenario path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        err: std::io::Error,
    },
    /// Not valid TOML, or a field that is unknown, missing or of the wrong type. The message
    /// gives the line, column and field.
    #[error("{}: {message}", path.display())]
    Toml {
        /// The scenario path.
        path: PathBuf,
        /// The TOML parser's message, with line and column.
        message: String,
    },
    /// The robot description the scenario names does not exist.
    #[error(
        "{}: field robot.urdf: '{urdf}' (resolved to '{}') does not exist; the path is relative to \
         the scenario's folder",
        path.display(),
        resolved.display()
    )]
    MissingUrdf {
        /// The scenario path.
        path: PathBuf,
        /// The path as written.
        urdf: String,
        /// The path resolved against the scenario's folder.
        resolved: PathBuf,
    },
    /// A scene file (mesh, height-map image) that is missing, unreadable or unusable.
    #[error("{}: field {field}", path.display())]
    SceneFile {
        /// The scenario path.
        path: PathBuf,
        /// The dotted field that names the file.
        field: String,
        /// What is wrong with the file.
        #[source]
        err: super::SceneFileError,
    },
    /// A value outside what the simulator accepts: `<file>: field <field> = <value>:
    /// expected <what>`.
    #[error("{}: field {error}", path.display())]
    Invalid {
        /// The scenario path.
        path: PathBuf,
        /// The field, its value and what it must be (part of this message, not a source).
        error: ConfigError,
    },
}
