//! Writing so that a reader (a merge, a resumed campaign, another shard) never sees half a
//! file or half a run: into a temporary name beside the target, then renamed over it.

use std::path::Path;

use crawler_twin::{Error, Result};

/// Writes `bytes` to `path` through a temporary file in the same folder.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&temporary, bytes).map_err(Error::io("writing", &temporary))?;
    std::fs::rename(&temporary, path).map_err(Error::io("renaming into place", path))
}
