//! What one run of a campaign left: `DIR/runs/<id>/result.json`, written last into the
//! run's folder before the folder is renamed into place, so a folder that exists is a
//! finished run (done or failed) and a resumed campaign or a merge never sees half of one.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crawler_twin::{Error, Result};

/// A finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// The run's id.
    pub id: String,
    /// Its cell.
    pub cell: String,
    /// `done`, or `failed` with the error.
    pub status: RunStatus,
    /// Its figures (none for a failed run).
    pub figures: BTreeMap<String, f64>,
    /// The paper's value of each figure that has one (results written before these were
    /// kept read as none).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub paper: BTreeMap<String, f64>,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RunStatus {
    /// It ran; its outputs are in its folder.
    Done,
    /// It stopped with this error.
    Failed {
        /// The error and its causes.
        error: String,
    },
}

impl RunResult {
    /// Reads `run_dir/result.json`; `None` if the folder holds none.
    pub fn read(run_dir: &Path) -> Result<Option<Self>> {
        let path = run_dir.join("result.json");
        match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str(&text)
                .map(Some)
                .map_err(|err| Error::format(path.display(), err)),
            Err(err) if err.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(err) => Err(Error::io("reading", &path)(err)),
        }
    }

    /// Writes `run_dir/result.json`.
    pub fn write(&self, run_dir: &Path) -> Result<()> {
        let path = run_dir.join("result.json");
        let text =
            serde_json::to_string_pretty(self).map_err(|err| Error::format(path.display(), err))?;
        std::fs::write(&path, text).map_err(Error::io("writing", &path))
    }
}
