//! `cll batch`: many runs of one scenario, in parallel, one JSON line per finished run.
//!
//! Run `i` plays seed `run_seed(base, i)` (`rng::run_seed`), whatever the thread count or the
//! shard, so a record depends only on the scenario, the base seed and `i`. A line is written
//! whole, and flushed, only when its run has ended; `--resume` keeps the whole lines already in
//! the file (dropping a torn last one) and runs only the missing runs.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::Path;
use std::sync::mpsc;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::curve::CompactCurve;
use super::run::run_report;
use crate::error::{Error, Result};
use crate::lab::Lab;
use crate::rng::run_seed;
use crate::scenario::{self, Overrides, Scenario};

/// Schema id of a batch line.
pub const RECORD_SCHEMA: &str = "cll-batch/1";

/// Which runs of a batch this process runs: those whose index is ≡ `index − 1` mod `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// Parses `I/N` with 1 ≤ I ≤ N.
    pub fn parse(text: &str) -> std::result::Result<Self, String> {
        let bad = || format!("expected I/N with 1 <= I <= N, got {text:?}");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse::<u64>().map_err(|_| bad())?, n.trim().parse::<u64>().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    pub fn includes(self, run: u64) -> bool {
        run % self.count == self.index - 1
    }
}

/// Where a record came from: enough to rerun it alone (`cll run SCENARIO --seed <seed>` with the
/// same choices) and to tell batches apart.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    pub crate_version: String,
    pub scenario: String,
    pub scenario_hash: String,
    pub learner: String,
    pub memory: String,
    pub profile: String,
    /// The batch's base seed; the run's own seed is `run_seed(base_seed, run)`.
    pub base_seed: u64,
    pub seed: u64,
    pub runs: u64,
}

/// How a batch is run.
#[derive(Clone, Debug)]
pub struct BatchOptions {
    pub runs: u64,
    /// Worker threads (default: one per core).
    pub jobs: Option<usize>,
    pub shard: Option<Shard>,
    pub resume: bool,
}

/// What a batch did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchSummary {
    /// Runs this shard owns.
    pub wanted: u64,
    /// Of those, already in the file before (with `--resume`).
    pub kept: u64,
    pub written: u64,
    pub agent_steps: u64,
    pub seconds: f64,
}

impl BatchSummary {
    /// One line for stderr: what was written and kept, how fast, from which base seed.
    pub fn describe(&self, options: &BatchOptions, base_seed: u64) -> String {
        format!(
            "{} runs written, {} kept, {} of {} in this {}; {:.1} s, {:.2} M agent-steps/s; base seed {base_seed}",
            self.written,
            self.kept,
            self.wanted,
            options.runs,
            if options.shard.is_some() { "shard" } else { "batch" },
            self.seconds,
            self.agent_steps as f64 / self.seconds.max(1e-9) / 1e6,
        )
    }
}

/// Progress after each finished run: (runs done, runs to do, agent-steps so far, seconds).
pub type Progress<'a> = dyn FnMut(u64, u64, u64, f64) + 'a;

/// The effective scenario of a batch and its label in messages.
pub fn batch_scenario(source: &str, overrides: &Overrides) -> Result<Scenario> {
    let label = scenario::builtin(source).map_or(source.to_string(), |b| format!("builtin:{}", b.name));
    let scenario = scenario::load(source)?.with_overrides(overrides);
    scenario::check(&scenario, &label)?;
    Ok(scenario)
}

/// One run's record line (without the newline).
pub fn record_line(source: &str, scenario: &Scenario, runs: u64, run: u64) -> Result<(String, u64)> {
    let base_seed = scenario.seed;
    let mut s = scenario.clone();
    s.seed = run_seed(base_seed, run);
    let mut lab = Lab::new(source, s)?;
    lab.run_to_end();
    let report = run_report(&lab);
    let snap = lab.snapshot();
    let subtasks: Vec<(&str, f64)> = snap.info.subtasks.iter().map(|t| (t.id, t.max)).collect();
    let provenance = Provenance {
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        scenario: source.to_string(),
        scenario_hash: report.scenario_hash.clone(),
        learner: report.learner.to_string(),
        memory: report.memory.to_string(),
        profile: report.profile.to_string(),
        base_seed,
        seed: report.seed,
        runs,
    };
    let encode = |e: serde_json::Error| Error::Failed(format!("encoding run {run}: {e}"));
    let mut value = serde_json::to_value(&report).map_err(encode)?;
    if let Some(map) = value.as_object_mut() {
        map.insert("record".into(), RECORD_SCHEMA.into());
        map.insert("run".into(), run.into());
        map.insert("provenance".into(), serde_json::to_value(&provenance).map_err(encode)?);
        let ltm: Vec<usize> = lab.layer_ends().iter().map(|e| e.ltm_entries.iter().sum()).collect();
        map.insert("ltm_entries_per_layer".into(), serde_json::to_value(ltm).map_err(encode)?);
        let curve = CompactCurve::encode(lab.curve(), &subtasks);
        map.insert("curve".into(), serde_json::to_value(curve).map_err(encode)?);
    }
    Ok((serde_json::to_string(&value).map_err(encode)?, report.agent_steps))
}

/// The whole lines of a batch file: each parsed, with the byte length of the part to keep. A
/// last line without its newline (a run cut off while writing) is dropped; any other line that is
/// not a record is an error.
pub fn read_lines(path: &Path) -> Result<(Vec<serde_json::Value>, usize)> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io { context: file.clone(), source })?;
    let mut values = Vec::new();
    let mut keep = 0;
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        offset += line.len();
        let complete = line.ends_with('\n');
        let parsed = serde_json::from_str::<serde_json::Value>(line.trim_end());
        match parsed {
            Ok(v) if complete && v.get("record").and_then(|r| r.as_str()) == Some(RECORD_SCHEMA) => {
                values.push(v);
                keep = offset;
            }
            _ if !complete => break,
            Ok(_) => {
                return Err(Error::Usage(format!("{file}: line {}: not a {RECORD_SCHEMA} record", i + 1)));
            }
            Err(e) => return Err(Error::Usage(format!("{file}: line {}: {e}", i + 1))),
        }
    }
    Ok((values, keep))
}

fn provenance_of(value: &serde_json::Value, file: &str, line: usize) -> Result<(u64, Provenance)> {
    let run = value.get("run").and_then(serde_json::Value::as_u64);
    let provenance = value.get("provenance").cloned().map(serde_json::from_value::<Provenance>);
    match (run, provenance) {
        (Some(run), Some(Ok(p))) => Ok((run, p)),
        _ => Err(Error::Usage(format!("{file}: line {line}: a record without `run` or `provenance`"))),
    }
}

/// Runs the batch into `out`. `progress` hears of every finished run.
pub fn run_batch(
    source: &str,
    scenario: &Scenario,
    options: &BatchOptions,
    out: &Path,
    progress: &mut Progress<'_>,
) -> Result<BatchSummary> {
    let file = out.display().to_string();
    let io = |source| Error::Io { context: file.clone(), source };
    let wanted: Vec<u64> = (0..options.runs).filter(|&i| options.shard.is_none_or(|s| s.includes(i))).collect();
    let mut done = BTreeSet::new();
    let exists = out.metadata().is_ok_and(|m| m.len() > 0);
    if exists && !options.resume {
        return Err(Error::Usage(format!(
            "{file}: already holds records; --resume completes the batch, or choose another --out"
        )));
    }
    if exists {
        let (values, keep) = read_lines(out)?;
        let hash = scenario.hash();
        for (i, value) in values.iter().enumerate() {
            let (run, p) = provenance_of(value, &file, i + 1)?;
            let same = p.scenario_hash == hash && p.base_seed == scenario.seed && p.runs == options.runs;
            if !same {
                return Err(Error::Usage(format!(
                    "{file}: line {}: written by another batch (scenario hash, seed or --runs differ); --resume needs the same command",
                    i + 1
                )));
            }
            done.insert(run);
        }
        // Drop a torn last line before appending.
        let f = std::fs::OpenOptions::new().write(true).open(out).map_err(io)?;
        f.set_len(keep as u64).map_err(io)?;
    }
    let pending: Vec<u64> = wanted.iter().copied().filter(|i| !done.contains(i)).collect();
    let kept = (wanted.len() - pending.len()) as u64;
    let mut writer = std::fs::OpenOptions::new().create(true).append(true).open(out).map_err(io)?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(jobs) = options.jobs {
        builder = builder.num_threads(jobs);
    }
    let pool = builder.build().map_err(|e| Error::Failed(format!("starting the workers: {e}")))?;
    let start = Instant::now();
    let total = pending.len() as u64;
    let mut summary = BatchSummary { wanted: wanted.len() as u64, kept, written: 0, agent_steps: 0, seconds: 0.0 };
    let (tx, rx) = mpsc::channel::<Result<(String, u64)>>();
    std::thread::scope(|scope| -> Result<()> {
        scope.spawn(|| {
            pool.install(|| {
                pending.par_iter().for_each_with(tx, |tx, &run| {
                    // A closed channel means the writer stopped on an error; nothing to do then.
                    let _ = tx.send(record_line(source, scenario, options.runs, run));
                });
            });
        });
        for result in rx {
            let (line, steps) = result?;
            writer.write_all(format!("{line}\n").as_bytes()).map_err(io)?;
            writer.flush().map_err(io)?;
            summary.written += 1;
            summary.agent_steps += steps;
            progress(summary.written, total, summary.agent_steps, start.elapsed().as_secs_f64());
        }
        Ok(())
    })?;
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_runs() {
        let a = Shard::parse("1/2").unwrap();
        let b = Shard::parse("2/2").unwrap();
        assert!((0..10).all(|i| a.includes(i) != b.includes(i)));
        assert!(Shard::parse("0/2").is_err() && Shard::parse("3/2").is_err() && Shard::parse("x").is_err());
    }
}
