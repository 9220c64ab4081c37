//! Opening a recording: a `.rrd` file written as the run goes, a viewer spawned for it, or
//! both; a clear error naming what to install when the viewer is missing.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::rr;
use super::{RecordOptions, Recording};
use crawler_twin::{Error, Result};

/// The rerun version this program records with; a viewer must be the same version.
pub const VIEWER_VERSION: &str = "0.36.3";

/// The application id recordings are filed under in the viewer.
pub(super) const APPLICATION_ID: &str = "crawler-twin";

impl Recording {
    /// Opens the recording `options` ask for, named `name` (the scenario): nothing, a file,
    /// a spawned viewer, or both.
    pub fn open(options: &RecordOptions, name: &str) -> Result<Self> {
        if !options.enabled() {
            return Ok(Self::disabled());
        }
        let builder = rr::RecordingStreamBuilder::new(APPLICATION_ID)
            .recording_name(name)
            .enabled(true);
        let stream = match (&options.rrd, options.spawn) {
            (Some(path), false) => {
                create_parent(path)?;
                builder.save(path).map_err(|err| {
                    Error::Recording(format!("creating the recording {}: {err}", path.display()))
                })?
            }
            (rrd, true) => {
                let viewer = find_viewer()?;
                let spawned = rr::spawn(&rr::SpawnOptions {
                    executable_path: Some(viewer.display().to_string()),
                    ..Default::default()
                })
                .map_err(|err| {
                    Error::Recording(format!(
                        "starting the rerun viewer {}: {err}",
                        viewer.display()
                    ))
                })?;
                let uri = format!("rerun+http://127.0.0.1:{}/proxy", spawned.port);
                let grpc = rr::sink::GrpcSink::new(uri.parse().map_err(|err| {
                    Error::Recording(format!("the viewer's address {uri}: {err}"))
                })?);
                match rrd {
                    None => builder.set_sinks((grpc,)).map_err(sink_error)?,
                    Some(path) => {
                        create_parent(path)?;
                        let file = rr::sink::FileSink::new(path).map_err(|err| {
                            Error::Recording(format!(
                                "creating the recording {}: {err}",
                                path.display()
                            ))
                        })?;
                        builder.set_sinks((file, grpc)).map_err(sink_error)?
                    }
                }
            }
            (None, false) => return Ok(Self::disabled()),
        };
        Ok(Self::with_stream(Some(stream), options.spawn))
    }
}

fn sink_error(err: impl std::fmt::Display) -> Error {
    Error::Recording(format!("opening the recording's sinks: {err}"))
}

fn create_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => {
            std::fs::create_dir_all(parent).map_err(Error::io("creating", parent))
        }
        _ => Ok(()),
    }
}

/// The `rerun` program on PATH, checked to be the version recordings are written with.
fn find_viewer() -> Result<PathBuf> {
    let install = format!(
        "install the matching viewer with `pip install rerun-sdk=={VIEWER_VERSION}` (or \
         `cargo binstall rerun-cli@{VIEWER_VERSION}`), or record to a file with --rrd FILE \
         and open it later with `rerun FILE`"
    );
    let found = std::env::var_os("PATH")
        .into_iter()
        .flat_map(|paths| std::env::split_paths(&paths).collect::<Vec<_>>())
        .map(|dir| dir.join("rerun"))
        .find(|candidate| candidate.is_file());
    let Some(viewer) = found else {
        return Err(Error::Recording(format!(
            "--spawn needs the rerun viewer, and there is no `rerun` on PATH: {install}"
        )));
    };
    let output = Command::new(&viewer)
        .arg("--version")
        .output()
        .map_err(|err| {
            Error::Recording(format!(
                "running {} --version: {err}: {install}",
                viewer.display()
            ))
        })?;
    let version = String::from_utf8_lossy(&output.stdout);
    if !version
        .split_whitespace()
        .any(|word| word == VIEWER_VERSION)
    {
        return Err(Error::Recording(format!(
            "{} is rerun '{}', but recordings are written with rerun {VIEWER_VERSION}: {install}",
            viewer.display(),
            version.trim()
        )));
    }
    Ok(viewer)
}
