//! The batch record (`"record": "cll-batch/1"`): one finished run of a batch, one JSON line.
//! One type serves every direction: `cll batch` writes it, and `cll report`, `--resume` and the
//! lab read it back through [`read`].
//!
//! A line is the run's [`Outcome`] with the record's own fields beside it, written with its keys
//! in sorted order at every level (the canonical form of `serde_json::Value`), so equal records
//! are equal bytes.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::curve::CompactCurve;
use super::outcome::Outcome;
use crate::error::{Error, InputError, Result};
use crate::lab::Lab;
use crate::named::Named;
use crate::scenario::{LearnerKind, MemoryKind, Profile};

/// Schema id of a batch line.
pub const RECORD_SCHEMA: &str = "cll-batch/1";

/// Where a record came from: enough to rerun it alone (`cll run SCENARIO --seed <seed>` with the
/// same choices) and to tell batches apart.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    pub crate_version: String,
    pub scenario: String,
    pub scenario_hash: String,
    pub learner: LearnerKind,
    pub memory: MemoryKind,
    pub profile: Profile,
    /// The batch's base seed; the run's own seed is `run_seed(base_seed, run)`.
    pub base_seed: u64,
    pub seed: u64,
    pub runs: u64,
    /// The choices the batch applied over the scenario file's own (its base seed apart).
    #[serde(default)]
    pub overrides: crate::scenario::Overrides,
}

/// One batch line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchRecord {
    /// Always [`RECORD_SCHEMA`].
    pub record: String,
    /// The run's index in its batch (0-based).
    pub run: u64,
    pub provenance: Provenance,
    #[serde(flatten)]
    pub outcome: Outcome,
    /// Long-term memory size (summed over agents) at each layer end.
    pub ltm_entries_per_layer: Vec<usize>,
    /// Every subtask's score after every episode.
    pub curve: CompactCurve,
}

impl BatchRecord {
    /// The record of a finished run, the `index`-th of a batch of `runs` from `base_seed`.
    pub fn of(lab: &Lab, index: u64, runs: u64, base_seed: u64) -> Self {
        let outcome = Outcome::of(lab);
        let snap = lab.snapshot();
        let subtasks: Vec<(&str, f64)> = snap.info.subtasks.iter().map(|t| (t.id, t.max)).collect();
        let provenance = Provenance {
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario: outcome.scenario.clone(),
            scenario_hash: outcome.scenario_hash.clone(),
            learner: outcome.learner,
            memory: outcome.memory,
            profile: outcome.profile,
            base_seed,
            seed: outcome.seed,
            runs,
            overrides: lab.setup().overrides.clone().seed(None),
        };
        Self {
            record: RECORD_SCHEMA.to_string(),
            run: index,
            provenance,
            outcome,
            ltm_entries_per_layer: lab.layer_ends().iter().map(|e| e.ltm_entries.iter().sum()).collect(),
            curve: CompactCurve::encode(lab.curve(), &subtasks),
        }
    }

    /// The record as one line (without the newline), keys sorted.
    pub fn to_line(&self) -> Result<String> {
        let encode = |e: serde_json::Error| Error::Failed(format!("encoding run {}: {e}", self.run));
        let value = serde_json::to_value(self).map_err(encode)?;
        serde_json::to_string(&value).map_err(encode)
    }

    /// A line of a batch file; the message says what is wrong.
    pub fn from_line(line: &str) -> std::result::Result<Self, String> {
        let record: Self = serde_json::from_str(line).map_err(|e| e.to_string())?;
        if record.record != RECORD_SCHEMA {
            return Err(format!("`record` is {:?}, not {RECORD_SCHEMA:?}", record.record));
        }
        Ok(record)
    }

    /// The command that replays this run alone.
    pub fn rerun_command(&self) -> String {
        let p = &self.provenance;
        format!(
            "cll run {} --seed {} --learner {} --memory {} --profile {}",
            p.scenario,
            p.seed,
            p.learner.name(),
            p.memory.name(),
            p.profile.name()
        )
    }
}

/// The records of one batch file, in file order.
#[derive(Clone, Debug, Default)]
pub struct RecordFile {
    /// Each record with its 1-based line number.
    pub records: Vec<(usize, BatchRecord)>,
    /// Bytes of the file that hold whole records (what `--resume` keeps).
    pub whole_bytes: u64,
    /// The last line had no newline but was a whole record.
    pub unterminated: bool,
}

/// Reads a batch file. A last line cut off while being written (no newline, not a record) is
/// left out; any other line that is not a record is an error naming the file and the line.
pub fn read(path: &Path) -> Result<RecordFile> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(Error::io(&file))?;
    let mut out = RecordFile::default();
    let mut offset = 0u64;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        offset += line.len() as u64;
        let complete = line.ends_with('\n');
        match BatchRecord::from_line(line.trim_end_matches(['\n', '\r'])) {
            Ok(record) => {
                out.records.push((i + 1, record));
                out.whole_bytes = offset;
                out.unterminated = !complete;
            }
            Err(_) if !complete => break,
            Err(e) => {
                let message = format!("not a {RECORD_SCHEMA} record: {e}");
                return Err(InputError::one(&file, format!("line {}", i + 1), message).into());
            }
        }
    }
    Ok(out)
}

/// Run `run` of the batch file at `path`, ready to open again exactly: the record and its
/// scenario (the record's scenario, choices and run seed). A scenario whose hash is not the
/// record's (the file changed since) is refused with both hashes.
pub fn reopen(path: &Path, run: u64) -> Result<(crate::scenario::ValidScenario, BatchRecord)> {
    let file = path.display().to_string();
    let records = read(path)?.records;
    let Some((_, record)) = records.iter().find(|(_, r)| r.run == run) else {
        let mut held: Vec<u64> = records.iter().map(|(_, r)| r.run).collect();
        held.sort_unstable();
        let runs: Vec<String> = held.iter().map(u64::to_string).collect();
        let held = if runs.len() > 12 {
            format!("{} runs, {} to {}", runs.len(), runs[0], runs[runs.len() - 1])
        } else {
            runs.join(", ")
        };
        return Err(Error::Usage(format!("{file}: holds no run {run} (it holds {held})")));
    };
    let p = &record.provenance;
    let overrides = p.overrides.clone().seed(p.seed).learner(p.learner).memory(p.memory).profile(p.profile);
    let scenario = crate::scenario::open(&p.scenario, &overrides)?;
    if scenario.hash() != p.scenario_hash {
        return Err(Error::Usage(format!(
            "{file}: run {run}: its scenario {:?} has changed since the batch (hash then {}, now {})",
            p.scenario,
            p.scenario_hash,
            scenario.hash()
        )));
    }
    Ok((scenario, record.clone()))
}

/// A record and where it was read.
#[derive(Clone, Debug)]
pub struct Sourced {
    pub file: String,
    /// 1-based line.
    pub line: usize,
    pub record: BatchRecord,
}

/// Reads every record of the files, in file order ([`read`]).
pub fn read_records(paths: &[String]) -> Result<Vec<Sourced>> {
    let mut out = Vec::new();
    for path in paths {
        let records = read(Path::new(path))?.records;
        out.extend(records.into_iter().map(|(line, record)| Sourced { file: path.clone(), line, record }));
    }
    if out.is_empty() {
        return Err(Error::Usage("no records in the files given".into()));
    }
    Ok(out)
}
