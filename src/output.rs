//! Files written whole or not at all: through a temporary file beside the target and a rename,
//! so an interrupted command never leaves a half-written file or destroys the previous one.

use std::path::Path;

use crate::error::{Error, Result};

/// Writes `bytes` to `path` whole or not at all.
pub fn write_whole(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| Error::Io { context: path.display().to_string(), source };
    let tmp = path.with_extension(format!("{}.partial", path.extension().and_then(|e| e.to_str()).unwrap_or("tmp")));
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}
