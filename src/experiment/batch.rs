//! `cll batch`: many runs of one scenario, in parallel, one JSON line per finished run.
//!
//! Run `i` plays seed `run_seed(base, i)` (`rng::run_seed`), whatever the thread count or the
//! shard, so a record depends only on the scenario, the base seed and `i`. A line is written
//! whole, and flushed, only when its run has ended, and lines are written in run order (workers
//! take runs in order; one finished early waits for those before it), so the file is the same
//! whatever the thread count. `--resume` keeps the whole lines already in the file (dropping a
//! torn last one) and runs only the missing runs.

use std::collections::BTreeSet;
use std::io::{Seek, Write};
use std::path::Path;
use std::time::Instant;

use super::record::{self, BatchRecord};
use crate::error::{Error, Result};
use crate::lab::Lab;
use crate::rng::run_seed;
use crate::scenario::ValidScenario;

pub(crate) use super::record::MAX_RUNS;

/// Which runs of a batch this process runs: those whose index is ≡ `index − 1` mod `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: u64,
    pub(crate) count: u64,
}

impl Shard {
    /// Parses `I/N` with 1 ≤ I ≤ N.
    pub(crate) fn parse(text: &str) -> std::result::Result<Self, crate::error::BadValue> {
        let bad = || crate::error::BadValue(format!("expected I/N with 1 <= I <= N, got {text:?}"));
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse::<u64>().map_err(|_| bad())?, n.trim().parse::<u64>().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    pub(crate) fn includes(self, run: u64) -> bool {
        run % self.count == self.index - 1
    }
}

/// How runs are carried out, by a batch or a sweep: none of it changes a record.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Running {
    /// Worker threads (default: one per core).
    pub(crate) jobs: Option<usize>,
    pub(crate) shard: Option<Shard>,
    pub(crate) resume: bool,
}

/// How a batch is run.
#[derive(Clone, Debug)]
pub(crate) struct BatchOptions {
    pub(crate) runs: u64,
    pub(crate) running: Running,
}

/// What a batch did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BatchSummary {
    /// Runs this shard owns.
    pub(crate) wanted: u64,
    /// Of those, already in the file before (with `--resume`).
    pub(crate) kept: u64,
    pub(crate) written: u64,
    pub(crate) agent_steps: u64,
    pub(crate) seconds: f64,
}

impl BatchSummary {
    /// One line for stderr: what was written and kept, how fast, from which base seed.
    pub(crate) fn describe(&self, options: &BatchOptions, base_seed: u64) -> String {
        format!(
            "{} runs written, {} kept, {} of {} in this {}; {:.1} s, {:.2} M agent-steps/s; base seed {base_seed}",
            self.written,
            self.kept,
            self.wanted,
            options.runs,
            if options.running.shard.is_some() { "shard" } else { "batch" },
            self.seconds,
            self.agent_steps as f64 / self.seconds.max(1e-9) / 1e6,
        )
    }
}

/// Progress after each finished run: (runs done, runs to do, agent-steps so far, seconds).
pub type Progress<'a> = dyn FnMut(u64, u64, u64, f64) + 'a;

/// One run's record line (without the newline), and its agent-steps.
pub fn record_line(scenario: &ValidScenario, runs: u64, run: u64) -> Result<(String, u64)> {
    let base_seed = scenario.seed;
    let mut lab = Lab::new(scenario.clone().with_seed(run_seed(base_seed, run)))?;
    lab.run_to_end();
    let record = BatchRecord::of(&lab, run, runs, base_seed);
    Ok((record.to_line()?, record.outcome.agent_steps))
}

/// Run `run` of points that are one run until the final layer ([`crate::engine::same_prefix`]):
/// the layers before it run once and every point forks from there. Each point's line is the one
/// [`record_line`] gives it; also returns the agent-steps simulated (the shared layers once).
pub fn forked_lines(scenarios: &[&ValidScenario], runs: u64, run: u64) -> Result<(Vec<String>, u64)> {
    let Some(first) = scenarios.first() else { return Ok((Vec::new(), 0)) };
    let seed = run_seed(first.seed, run);
    let mut prefix = Lab::prefix((*first).clone().with_seed(seed))?;
    prefix.run_to_final_layer();
    let shared = prefix.counters().agent_steps;
    let mut simulated = shared;
    let mut lines = Vec::with_capacity(scenarios.len());
    for scenario in scenarios {
        let mut lab = prefix.fork((*scenario).clone().with_seed(seed))?;
        lab.run_to_end();
        let record = BatchRecord::of(&lab, run, runs, scenario.seed);
        simulated += record.outcome.agent_steps - shared;
        lines.push(record.to_line()?);
    }
    Ok((lines, simulated))
}

/// The runs already whole in `out` (none for a new file). A folder or a link is refused; a file
/// that holds records is refused without `resume`, and with it unless every line is a record of
/// this batch (a run it has, once, with its seed); a torn last record is dropped so that
/// appending continues the file. Nothing is changed in a file refused.
pub(crate) fn kept_runs(scenario: &ValidScenario, runs: u64, out: &Path, resume: bool) -> Result<BTreeSet<u64>> {
    let file = out.display().to_string();
    let io = |source| Error::Io { context: file.clone(), source };
    let mut done = BTreeSet::new();
    refuse_non_file(out)?;
    let exists = out.metadata().is_ok_and(|m| m.len() > 0);
    if exists && !resume {
        return Err(Error::Usage(format!(
            "{file}: already holds records; --resume completes the batch, or choose another --out"
        )));
    }
    if exists {
        let existing = record::read(out, scenario.limits())?;
        let hash = scenario.hash();
        for (line, r) in &existing.records {
            let p = &r.provenance;
            let same = p.run.scenario_hash == hash && p.base_seed == scenario.seed && p.runs == runs;
            if !same {
                return Err(Error::Usage(format!(
                    "{file}: line {line}: written by another batch (scenario hash, seed or --runs differ); --resume needs the same command"
                )));
            }
            if !r.is_run_of(scenario.seed, runs) {
                return Err(Error::Usage(format!(
                    "{file}: line {line}: run {} with seed {} is not a run of this batch (runs 0 to {}, seeds by rng::run_seed); --resume leaves the file alone",
                    r.run,
                    p.run.seed,
                    runs - 1
                )));
            }
            if !done.insert(r.run) {
                return Err(Error::Usage(format!(
                    "{file}: line {line}: run {} is there twice; the file is not one batch's, --resume leaves it alone",
                    r.run
                )));
            }
        }
        // Drop a torn last record before appending.
        let f = std::fs::OpenOptions::new().write(true).open(out).map_err(io)?;
        f.set_len(existing.whole_bytes).map_err(io)?;
        if existing.unterminated {
            (&f).seek(std::io::SeekFrom::End(0)).and_then(|_| (&f).write_all(b"\n")).map_err(io)?;
        }
    }
    Ok(done)
}

/// A folder or a link where a batch file goes is refused (a link would let a batch write
/// wherever it points).
fn refuse_non_file(out: &Path) -> Result<()> {
    let file = out.display().to_string();
    // `/dev/stdout` is a link, to the descriptor the batch writes in place.
    if crate::fsio::names_a_descriptor(out) {
        return Ok(());
    }
    if out.is_dir() {
        return Err(Error::Usage(format!("{file}: is a folder; --out names the batch file to write")));
    }
    if std::fs::symlink_metadata(out).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(Error::Usage(format!("{file}: is a symbolic link; name the batch file itself")));
    }
    Ok(())
}

/// `out` opened to append (created if need be, in a folder that exists) and locked: one batch
/// writes a file at a time, and the lock lasts as long as the file handle. A folder or a link is
/// refused first.
pub(crate) fn open_locked(out: &Path) -> Result<std::fs::File> {
    let file = out.display().to_string();
    refuse_non_file(out)?;
    let writer = crate::fsio::open_to_append(out)?;
    match writer.try_lock() {
        Ok(()) => Ok(writer),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::Usage(format!(
            "{file}: another batch is writing this file; wait for it, or choose another --out"
        ))),
        Err(std::fs::TryLockError::Error(source)) => Err(Error::Io { context: file, source }),
    }
}

/// Appends one record line to a batch file and flushes it, so that an interrupted batch loses at
/// most the line being written.
pub(crate) fn append_line(writer: &mut std::fs::File, path: &Path, line: &str) -> Result<()> {
    let io = |source| Error::Io { context: path.display().to_string(), source };
    writer.write_all(format!("{line}\n").as_bytes()).map_err(io)?;
    writer.flush().map_err(io)
}

/// Runs the batch into `out`. `progress` hears of every finished run.
pub(crate) fn run_batch(
    scenario: &ValidScenario,
    options: &BatchOptions,
    out: &Path,
    progress: &mut Progress<'_>,
) -> Result<BatchSummary> {
    let wanted: Vec<u64> = (0..options.runs).filter(|&i| options.running.shard.is_none_or(|s| s.includes(i))).collect();
    let mut writer = open_locked(out)?;
    let done = kept_runs(scenario, options.runs, out, options.running.resume)?;
    let pending: Vec<u64> = wanted.iter().copied().filter(|i| !done.contains(i)).collect();
    let kept = (wanted.len() - pending.len()) as u64;
    let start = Instant::now();
    let total = pending.len() as u64;
    let mut summary = BatchSummary { wanted: wanted.len() as u64, kept, written: 0, agent_steps: 0, seconds: 0.0 };
    let work = |&run: &u64| record_line(scenario, options.runs, run);
    super::in_order::run_in_order(&pending, options.running.jobs, work, |_, (line, steps)| {
        append_line(&mut writer, out, &line)?;
        summary.written += 1;
        summary.agent_steps += steps;
        progress(summary.written, total, summary.agent_steps, start.elapsed().as_secs_f64());
        Ok(())
    })?;
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

/// What `cll batch` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct BatchCommand {
    pub(crate) scenario: String,
    pub(crate) overrides: crate::scenario::Overrides,
    pub(crate) options: BatchOptions,
    /// The JSONL file to write.
    pub(crate) out: String,
}

/// `cll batch`: the batch run into its file, with progress and a summary line on stderr.
pub(crate) fn batch_command(registry: &crate::scenario::Registry, command: &BatchCommand) -> Result<()> {
    let scenario = registry.open(&command.scenario, &command.overrides)?;
    let mut progress = super::progress::Reporter::new(&command.scenario);
    let summary = run_batch(&scenario, &command.options, Path::new(&command.out), &mut |done, total, steps, secs| {
        progress.update(done, total, steps, secs)
    })?;
    progress.finish();
    crate::fsio::warn(&format!("{}: {}", command.out, summary.describe(&command.options, scenario.seed)));
    Ok(())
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
