//! A campaign's runs, each with a stable id (a hash of its cell and its replicate number,
//! so it does not move when runs are added elsewhere) and its own seed (from the campaign's
//! seed and the id, never from the shard or the worker that runs it). `DIR/manifest.json`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crawler_twin::NoiseMode;
use crawler_twin::{Error, Result};

/// One field set in a cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    /// The dotted scenario path.
    pub field: String,
    /// Its value.
    pub value: toml::Value,
}

/// One run of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunEntry {
    /// Stable id: the cell's hash and the replicate.
    pub id: String,
    /// The cell's canonical name (scenario, settings, noise).
    pub cell: String,
    /// The scenario file.
    pub scenario: PathBuf,
    /// The fields set.
    pub settings: Vec<Setting>,
    /// The sensor noise.
    pub noise: NoiseMode,
    /// Which replicate of the cell.
    pub replicate: u32,
    /// The run's seed.
    pub seed: u64,
}

/// Every run of a campaign, in its fixed order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The campaign's name.
    pub campaign: String,
    /// The campaign's seed.
    pub seed: u64,
    /// The runs.
    pub runs: Vec<RunEntry>,
}

impl Manifest {
    /// Writes `dir/manifest.json` atomically (shards writing it at once leave one whole).
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join("manifest.json");
        let text =
            serde_json::to_string_pretty(self).map_err(|err| Error::format(path.display(), err))?;
        super::atomic::write_file(&path, text.as_bytes())
    }

    /// Reads `dir/manifest.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(Error::io("reading", &path))?;
        serde_json::from_str(&text).map_err(|err| Error::format(path.display(), err))
    }
}
