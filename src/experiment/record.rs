//! The batch record (`"record": "cll-batch/1"`): one finished run of a batch, one JSON line.
//! One type serves every direction: `cll batch` writes it, and `cll report`, `--resume` and the
//! lab read it back through [`read`]. Longer than 400 lines: the one record type with every
//! check its writer and its readers make of it, in one place.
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
use crate::limits::Limits;
use crate::named::Named;
use crate::scenario::Registry;

/// Schema id of a batch line.
pub(crate) const RECORD_SCHEMA: &str = "cll-batch/1";

/// Most runs of a batch (`cll batch --runs`, a sweep point's runs, and the `runs` a record says
/// its batch had).
pub(crate) const MAX_RUNS: u64 = 10_000_000;

/// Where a record came from: enough to rerun it alone (`cll run SCENARIO --seed <seed>` with the
/// same choices) and to tell batches apart.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    pub crate_version: String,
    /// The run's scenario, its own seed, learner, memory and profile (the record's keys are
    /// sorted, so they stand among the others).
    #[serde(flatten)]
    pub run: super::RunHeader,
    /// The batch's base seed; the run's own seed is `run_seed(base_seed, run)`.
    pub(crate) base_seed: u64,
    pub(crate) runs: u64,
    /// The choices the batch applied over the scenario file's own (its base seed apart).
    #[serde(default)]
    pub(crate) overrides: crate::scenario::Overrides,
}

/// One batch line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchRecord {
    /// Always [`RECORD_SCHEMA`].
    pub record: String,
    /// The run's index in its batch (0-based).
    pub(crate) run: u64,
    pub provenance: Provenance,
    #[serde(flatten)]
    pub(crate) outcome: Outcome,
    /// Long-term memory size (summed over agents) at each layer end.
    pub(crate) ltm_entries_per_layer: Vec<usize>,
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
            run: outcome.run.clone(),
            base_seed,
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

    /// A run its batch ran: its number one of the batch's `runs`, its seed the one
    /// `run_seed(base_seed, run)` gives it. What `--resume` keeps and the lab reopens.
    pub(crate) fn is_run_of(&self, base_seed: u64, runs: u64) -> bool {
        self.run < runs && self.provenance.run.seed == crate::rng::run_seed(base_seed, self.run)
    }

    /// The record as one line (without the newline), keys sorted.
    pub fn to_line(&self) -> Result<String> {
        let encode = || Error::encode(format!("encoding run {}", self.run));
        let value = serde_json::to_value(self).map_err(encode())?;
        serde_json::to_string(&value).map_err(encode())
    }

    /// A line of a batch file, checked as the writer writes it under the default limits; the
    /// message names the field.
    pub fn from_line(line: &str) -> std::result::Result<Self, BadRecord> {
        Self::from_line_within(line, &Limits::default())
    }

    /// [`from_line`](Self::from_line), its sizes checked against `limits`.
    pub(crate) fn from_line_within(line: &str, limits: &Limits) -> std::result::Result<Self, BadRecord> {
        let mut de = serde_json::Deserializer::from_str(line);
        let record: Self = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            let inner = inner.split(" at line ").next().unwrap_or(&inner).to_string();
            BadRecord(if path == "." { inner } else { format!("{path}: {inner}") })
        })?;
        de.end().map_err(|e| BadRecord(e.to_string()))?;
        record.check(limits).map_err(BadRecord)?;
        Ok(record)
    }

    /// What a record must be beyond its shape: the schema, sizes within the limits, scores within
    /// their subtasks' ranges.
    fn check(&self, limits: &Limits) -> std::result::Result<(), String> {
        if self.record != RECORD_SCHEMA {
            return Err(format!("record: is {:?}, not {RECORD_SCHEMA:?}", self.record));
        }
        let runs = self.provenance.runs;
        if !(1..=MAX_RUNS).contains(&runs) {
            return Err(format!("provenance.runs: must be between 1 and {}, got {runs}", MAX_RUNS));
        }
        let layers = &self.outcome.layers;
        if layers.is_empty() || layers.len() > crate::scenario::MAX_LAYERS {
            return Err(format!("layers: must list 1 to {} layers, got {}", crate::scenario::MAX_LAYERS, layers.len()));
        }
        let series = &self.curve.series;
        if series.is_empty() || series.len() > 16 {
            return Err(format!("curve.series: must hold 1 to 16 subtasks, got {}", series.len()));
        }
        let episodes = layers.iter().fold(0u64, |sum, l| sum.saturating_add(l.episodes));
        if self.curve.episodes as u64 != episodes {
            return Err(format!("curve.episodes: is {}, but the layers ran {episodes}", self.curve.episodes));
        }
        let bytes = (self.curve.episodes as u64).saturating_mul(series.len() as u64).saturating_mul(8);
        let limit = limits.curve_bytes;
        if bytes > limit {
            return Err(format!(
                "curve.episodes: {} episodes of {} subtasks is over the {} MB of scores a run may record (--max-curve-mb)",
                self.curve.episodes,
                series.len(),
                limit >> 20
            ));
        }
        for (k, s) in series.iter().enumerate() {
            if !(s.max.is_finite() && s.max > 0.0 && s.max <= 1e9) {
                return Err(format!("curve.series[{k}].max: must be above 0 and at most 1e9, got {}", s.max));
            }
        }
        for (k, change) in self.outcome.pairs.between.iter().enumerate() {
            if !(change.from < change.to && change.to < layers.len()) {
                return Err(format!(
                    "outcome.pairs.between[{k}]: from {} to {} must name two layers in order (0 to {})",
                    change.from,
                    change.to,
                    layers.len() - 1
                ));
            }
        }
        for (l, layer) in layers.iter().enumerate() {
            for score in &layer.scores.0 {
                let Some(s) = series.iter().find(|s| s.subtask == score.subtask) else {
                    return Err(format!("layers[{l}].scores.{}: is not a subtask of the curve", score.subtask));
                };
                if !(score.value.is_finite() && score.value >= 0.0 && score.value <= s.max * (1.0 + 1e-9)) {
                    return Err(format!(
                        "layers[{l}].scores.{}: must be between 0 and {}, got {}",
                        score.subtask, s.max, score.value
                    ));
                }
            }
        }
        Ok(())
    }

    /// The command that replays this run alone.
    pub fn rerun_command(&self) -> String {
        let p = &self.provenance;
        let mut command = format!(
            "cll run {} --seed {} --learner {} --memory {} --profile {}",
            crate::text::shell_word(&p.run.scenario),
            p.run.seed,
            p.run.learner.name(),
            p.run.memory.name(),
            p.run.profile.name()
        );
        if let Some(episodes) = p.overrides.episodes {
            command.push_str(&format!(" --episodes {episodes}"));
        }
        for setting in &p.overrides.set {
            command.push_str(&format!(" --set {}", crate::text::shell_word(&setting.to_string())));
        }
        command
    }
}

/// The records of one batch file, in file order.
#[derive(Clone, Debug, Default)]
pub(crate) struct RecordFile {
    /// Each record with its 1-based line number.
    pub(crate) records: Vec<(usize, BatchRecord)>,
    /// Bytes of the file that hold whole records (what `--resume` keeps).
    pub(crate) whole_bytes: u64,
    /// The last line had no newline but was a whole record.
    pub(crate) unterminated: bool,
    /// The line of a record cut off while being written, left out.
    pub(crate) torn_line: Option<usize>,
}

/// How every record line begins (the writer sorts keys, and this is the first).
const RECORD_HEAD: &str = "{\"agent_steps\":";

/// A record cut off while being written: the start of a record line, not yet whole JSON.
fn torn(text: &str) -> bool {
    (text.starts_with(RECORD_HEAD) || RECORD_HEAD.starts_with(text))
        && serde_json::from_str::<serde_json::Value>(text).is_err_and(|e| e.is_eof())
}

/// Reads a batch file. Blank lines are passed over; a last line without its newline is a record
/// if it is one, and left out if it is the start of one cut off while being written; any other
/// line that is not a record is an error naming the file, the line and the field. Sizes are
/// checked against `limits`.
pub(crate) fn read(path: &Path, limits: &Limits) -> Result<RecordFile> {
    let file = path.display().to_string();
    let mut out = RecordFile::default();
    crate::fsio::each_line(path, |line| {
        if line.text.trim().is_empty() {
            out.whole_bytes = line.end;
            return Ok(());
        }
        match BatchRecord::from_line_within(&line.text, limits) {
            Ok(record) => {
                out.records.push((line.number, record));
                out.whole_bytes = line.end;
                out.unterminated = !line.terminated;
                Ok(())
            }
            // Only the last line can lack its newline.
            Err(_) if !line.terminated && torn(&line.text) => {
                out.torn_line = Some(line.number);
                Ok(())
            }
            Err(e) => {
                let message = format!("not a {RECORD_SCHEMA} record: {}", crate::text::clip(&e.0));
                Err(InputError::one(&file, format!("line {}", line.number), message).into())
            }
        }
    })?;
    Ok(out)
}

/// Why a line is not a batch record: the field and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct BadRecord(pub String);

/// Which record of a batch file to open again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// The record of this run number (refused when the file holds it more than once).
    Run(u64),
    /// The record on this 1-based line.
    Line(usize),
}

/// A record of the batch file at `path`, ready to open again exactly: the record and its
/// scenario (the record's scenario, choices and run seed). A record not a run of its batch is
/// refused ([`BatchRecord::is_run_of`]). A scenario file named relative to the folder the batch
/// ran in is looked for there and beside the batch file. A scenario whose hash is not the
/// record's (the file changed since) is refused with both hashes. The default limits apply.
/// The built-in domains' convenience: [`reopen_within`] with [`Registry::builtin`].
pub fn reopen(path: &Path, pick: Pick) -> Result<(crate::scenario::ValidScenario, BatchRecord)> {
    reopen_within(&Registry::builtin(), path, pick, &Limits::default())
}

/// [`reopen`] on `registry`'s domains, the record and its scenario checked against `limits`.
pub fn reopen_within(
    registry: &Registry,
    path: &Path,
    pick: Pick,
    limits: &Limits,
) -> Result<(crate::scenario::ValidScenario, BatchRecord)> {
    let file = crate::text::clean(&path.display().to_string());
    let records = read(path, limits)?.records;
    if records.is_empty() {
        return Err(Error::Usage(format!("{file}: holds no batch record")));
    }
    let (line, record) = match pick {
        Pick::Line(line) => match records.iter().find(|(l, _)| *l == line) {
            Some((_, record)) => (line, record),
            None => {
                let lines: Vec<usize> = records.iter().map(|(l, _)| *l).collect();
                return Err(Error::Usage(format!(
                    "{file}: line {line} holds no record (records are on {})",
                    spans(&lines)
                )));
            }
        },
        Pick::Run(run) => {
            let matching: Vec<&(usize, BatchRecord)> = records.iter().filter(|(_, r)| r.run == run).collect();
            match matching.as_slice() {
                [(line, record)] => (*line, record),
                [] => {
                    let mut held: Vec<usize> = records.iter().map(|(_, r)| r.run as usize).collect();
                    held.sort_unstable();
                    held.dedup();
                    return Err(Error::Usage(format!("{file}: holds no run {run} (it holds runs {})", spans(&held))));
                }
                several => {
                    let lines: Vec<String> = several.iter().map(|(l, _)| l.to_string()).collect();
                    return Err(Error::Usage(format!(
                        "{file}: holds {} records of run {run} (lines {}), from different batches; choose one with --line",
                        several.len(),
                        lines.join(", ")
                    )));
                }
            }
        }
    };
    Ok((scenario_of(registry, path, line, record, limits)?, record.clone()))
}

/// The scenario that reopens `record` (on `line` of the batch file at `path`) exactly, with the
/// checks [`reopen`] makes, opened on `registry`'s domains and validated under `limits`.
pub fn scenario_of(
    registry: &Registry,
    path: &Path,
    line: usize,
    record: &BatchRecord,
    limits: &Limits,
) -> Result<crate::scenario::ValidScenario> {
    let file = crate::text::clean(&path.display().to_string());
    let p = &record.provenance;
    if !record.is_run_of(p.base_seed, p.runs) {
        let ran = p.runs.checked_sub(1).map_or_else(|| "no runs".to_string(), |last| format!("runs 0 to {last}"));
        return Err(Error::Usage(format!(
            "{file}: line {line}: run {} with seed {} is not a run of its batch ({ran} from base seed {}, seeds by rng::run_seed); the lab opens only the runs a batch ran",
            record.run, p.run.seed, p.base_seed
        )));
    }
    let overrides = p
        .overrides
        .clone()
        .seed(p.run.seed)
        .learner(p.run.learner)
        .memory(p.run.memory)
        .profile(p.run.profile)
        .limits(*limits);
    let scenario = registry.open(&scenario_near(registry, &p.run.scenario, path), &overrides)?;
    if scenario.hash() != p.run.scenario_hash {
        return Err(Error::Usage(format!(
            "{file}: run {}: its scenario {} has changed since the batch (hash then {}, now {})",
            record.run,
            crate::text::clean(&format!("{:?}", p.run.scenario)),
            p.run.scenario_hash,
            scenario.hash()
        )));
    }
    Ok(scenario)
}

/// `scenario` as the batch named it: a built-in name or a path that exists from here, else
/// the same relative path beside the batch file (the batch may have run in that folder).
pub(crate) fn scenario_near(registry: &Registry, scenario: &str, batch: &Path) -> String {
    let named = Path::new(scenario);
    if registry.scenario(scenario).is_some() || named.is_absolute() || named.exists() {
        return scenario.to_string();
    }
    match batch.parent().map(|dir| dir.join(named)) {
        Some(beside) if beside.exists() => beside.display().to_string(),
        _ => scenario.to_string(),
    }
}

/// `1, 2, 5 to 9`: sorted numbers with runs of consecutive ones shortened.
fn spans(numbers: &[usize]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < numbers.len() {
        let mut j = i;
        while j + 1 < numbers.len() && numbers[j + 1] == numbers[j] + 1 {
            j += 1;
        }
        parts.push(match j - i {
            0 => numbers[i].to_string(),
            1 => format!("{}, {}", numbers[i], numbers[j]),
            _ => format!("{} to {}", numbers[i], numbers[j]),
        });
        i = j + 1;
    }
    if parts.len() > 12 {
        let rest = parts.len() - 12;
        parts.truncate(12);
        parts.push(format!("and {rest} more"));
    }
    parts.join(", ")
}

/// A record and where it was read.
#[derive(Clone, Debug)]
pub struct Sourced {
    pub file: String,
    /// 1-based line.
    pub line: usize,
    pub record: BatchRecord,
}

/// Reads every record of the files, in file order ([`read`]). The same run of the same batch
/// twice (two batches that wrote one file, a file given twice) is refused with both places, or
/// with `dedupe` kept once (the first), the others said in the warnings returned. The default
/// limits apply.
pub fn read_records(paths: &[String], dedupe: bool) -> Result<(Vec<Sourced>, Vec<String>)> {
    read_records_within(paths, dedupe, &Limits::default())
}

/// [`read_records`], every record's sizes checked against `limits`.
pub(crate) fn read_records_within(
    paths: &[String],
    dedupe: bool,
    limits: &Limits,
) -> Result<(Vec<Sourced>, Vec<String>)> {
    let mut out: Vec<Sourced> = Vec::new();
    let mut warnings = Vec::new();
    let mut seen: std::collections::BTreeMap<String, (String, usize)> = std::collections::BTreeMap::new();
    for path in paths {
        let file = read(Path::new(path), limits)?;
        if let Some(line) = file.torn_line {
            warnings.push(format!(
                "{}:{line}: a record cut off while being written is left out (`cll batch --resume` completes it)",
                crate::text::clean(path)
            ));
        }
        for (line, record) in file.records {
            let key = format!("{:?} run {}", record.provenance, record.run);
            if let Some((file, first)) = seen.get(&key) {
                let place = |f: &str, l: usize| format!("{}:{l}", crate::text::clean(f));
                let what = format!(
                    "{} and {} hold the same run {} of one batch",
                    place(file, *first),
                    place(path, line),
                    record.run
                );
                if !dedupe {
                    return Err(Error::Usage(format!("{what}; --dedupe keeps the first")));
                }
                warnings.push(format!("{what}; the first is kept"));
                continue;
            }
            seen.insert(key, (path.clone(), line));
            out.push(Sourced { file: path.clone(), line, record });
        }
    }
    if out.is_empty() {
        return Err(Error::Usage("no records in the files given".into()));
    }
    Ok((out, warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_is_read_under_the_limits_given() {
        let mut lab =
            Lab::open(&crate::scenario::Registry::builtin(), "lotz-8", &crate::scenario::Overrides::default().seed(1))
                .unwrap();
        lab.run_to_end();
        let line = BatchRecord::of(&lab, 0, 1, 1).to_line().unwrap();
        assert!(BatchRecord::from_line(&line).is_ok());
        let tight = Limits { curve_bytes: 8, ..Limits::default() };
        let refused = BatchRecord::from_line_within(&line, &tight).unwrap_err().0;
        assert!(refused.starts_with("curve.episodes:") && refused.contains("(--max-curve-mb)"), "{refused}");
    }
}
