//! A sweep's manifest (`manifest.json`, schema `cll-sweep/1`): the scenario, the shared options,
//! the grid, and each point's settings, batch file and scenario hash.

use std::collections::HashMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Axis;
use crate::error::{Error, InputError, Result};
use crate::scenario::{Overrides, Setting};

/// The manifest's name in a sweep folder.
pub(crate) const MANIFEST: &str = "manifest.json";
/// Schema id of a manifest.
pub(crate) const SWEEP_SCHEMA: &str = "cll-sweep/1";
/// Bytes a manifest may hold: what is read back is what may be written.
pub(crate) const MANIFEST_CAP: u64 = crate::fsio::MANIFEST_CAP;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Manifest {
    /// Always [`SWEEP_SCHEMA`].
    pub(crate) schema: String,
    /// The scenario as the user named it (a built-in name or a path).
    pub(crate) scenario: String,
    /// Runs of every point.
    pub(crate) runs: u64,
    /// The base seed of every point's batch.
    pub(crate) base_seed: u64,
    /// The options every point shares (settings of its own come after them).
    pub(crate) overrides: Overrides,
    pub(crate) grid: Vec<Axis>,
    /// Points beside the grid (`--point`), each crossed with the axes it does not set.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(crate) beside: Vec<Vec<Setting>>,
    /// Every point: the grid's, first axis slowest, then those beside it.
    pub(crate) points: Vec<Point>,
}

/// One grid point.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Point {
    /// Its batch file in the folder (shards write `<stem>.shard-I-of-N.jsonl` beside it).
    pub(crate) file: String,
    /// Its settings, one per axis.
    pub(crate) set: Vec<Setting>,
    /// The hash of its scenario (every record of the point carries it).
    pub(crate) scenario_hash: String,
}

impl Manifest {
    /// Reads a manifest; errors name the file and the field.
    pub(crate) fn read(path: &Path) -> Result<Self> {
        let file = path.display().to_string();
        let text = crate::fsio::read_text(path, crate::fsio::Kind::Manifest)?;
        let mut de = serde_json::Deserializer::from_str(&text);
        let manifest: Self = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let location = match e.path().to_string() {
                p if p == "." => "file".to_string(),
                p => p,
            };
            InputError::one(&file, location, e.into_inner().to_string())
        })?;
        if manifest.schema != SWEEP_SCHEMA {
            return Err(
                InputError::one(&file, "schema", format!("is {:?}, not {SWEEP_SCHEMA:?}", manifest.schema)).into()
            );
        }
        if manifest.points.is_empty() || manifest.points.len() > super::MAX_POINTS {
            return Err(InputError::one(&file, "points", format!("must list 1 to {} points", super::MAX_POINTS)).into());
        }
        super::check_runs(manifest.runs).map_err(|why| InputError::one(&file, "runs", why.0))?;
        // One file per point: two points on one file would interleave their runs.
        let mut files: HashMap<String, usize> = HashMap::with_capacity(manifest.points.len());
        for (k, point) in manifest.points.iter().enumerate() {
            if !plain_file_name(&point.file) {
                return Err(InputError::one(
                    &file,
                    format!("points[{k}].file"),
                    "must be a plain file name in the folder: letters, digits, '-', '_' and '.', ending in .jsonl, not starting with '.', without \".shard-\" (a shard file's name), at most 255 bytes",
                )
                .into());
            }
            // Some file systems do not tell case apart.
            if let Some(first) = files.insert(point.file.to_ascii_lowercase(), k) {
                return Err(InputError::one(
                    &file,
                    format!("points[{k}].file"),
                    format!(
                        "names the same file as points[{first}].file ({:?}); every point needs a file of its own",
                        manifest.points[first].file
                    ),
                )
                .into());
            }
        }
        Ok(manifest)
    }

    /// The manifest as it will be written, refused if it is larger than [`MANIFEST_CAP`] (it
    /// could not be read back).
    pub(crate) fn checked_text(&self) -> Result<String> {
        let text = self.to_text()?;
        if text.len() as u64 > MANIFEST_CAP {
            return Err(Error::Usage(format!(
                "the sweep's manifest would hold {:.1} MB, more than the {} MB a manifest may have (docs/limits.md); give fewer points or shorter values",
                text.len() as f64 / f64::from(1 << 20),
                MANIFEST_CAP >> 20
            )));
        }
        Ok(text)
    }

    /// The manifest as written: indented JSON with a final newline.
    pub(crate) fn to_text(&self) -> Result<String> {
        let mut text = serde_json::to_string_pretty(self).map_err(Error::encode("cannot encode the manifest"))?;
        text.push('\n');
        Ok(text)
    }

    /// Writes the manifest to `path` unless it is there already; one there that is not this
    /// sweep's is refused (two sweeps never share a folder).
    pub(crate) fn write_new(&self, path: &Path) -> Result<()> {
        let same_or_refuse = |path: &Path| -> Result<()> {
            if Self::read(path)? == *self {
                return Ok(());
            }
            Err(Error::Usage(format!(
                "{}: belongs to another sweep (scenario, grid, runs or options differ); choose another --out",
                crate::text::clean(&path.display().to_string())
            )))
        };
        if path.exists() {
            return same_or_refuse(path);
        }
        match crate::fsio::write_file(path, self.checked_text()?.as_bytes(), crate::fsio::Replace::No) {
            // Another shard wrote it meanwhile.
            Err(Error::Usage(_)) if path.exists() => same_or_refuse(path),
            other => other,
        }
    }
}

/// A point's file name as a sweep writes it (`point-K.jsonl`), or one like it: nothing that
/// leaves the folder, hides, is a shard file's name, or carries a character a terminal or a
/// script would read.
fn plain_file_name(name: &str) -> bool {
    name.len() <= 255
        && name.ends_with(".jsonl")
        && !name.starts_with('.')
        && !name.contains(".shard-")
        && name.bytes().all(|b| b.is_ascii_alphanumeric() || b"-_.".contains(&b))
}
