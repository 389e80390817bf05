//! Running a sweep: every point × run this shard owns, in parallel, each line appended to its
//! point's file in run order.

use std::collections::BTreeSet;
use std::io::Write;
use std::time::Instant;

use super::Sweep;
use crate::error::{Error, Result};
use crate::experiment::batch::{self, Progress};

/// What a sweep did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepSummary {
    pub points: usize,
    /// Point × run jobs this shard owns.
    pub wanted: u64,
    /// Of those, already in the files before (with `--resume`).
    pub kept: u64,
    pub written: u64,
    pub agent_steps: u64,
    pub seconds: f64,
}

impl SweepSummary {
    /// One line for stderr.
    pub fn describe(&self, options: &batch::Running) -> String {
        format!(
            "{} points; {} runs written, {} kept, of {} in this {}; {:.1} s, {:.2} M agent-steps/s",
            self.points,
            self.written,
            self.kept,
            self.wanted,
            if options.shard.is_some() { "shard" } else { "sweep" },
            self.seconds,
            self.agent_steps as f64 / self.seconds.max(1e-9) / 1e6,
        )
    }
}

/// Runs the sweep's jobs into its folder (the manifest written first). `progress` hears of
/// every finished run of the whole sweep.
pub fn run_sweep(sweep: &Sweep, options: &batch::Running, progress: &mut Progress<'_>) -> Result<SweepSummary> {
    sweep.write_manifest()?;
    let runs = sweep.manifest.runs;
    let points = sweep.scenarios.len();
    let paths: Vec<_> = (0..points).map(|k| sweep.point_path(k, options.shard)).collect();
    let kept: Vec<BTreeSet<u64>> = sweep
        .scenarios
        .iter()
        .zip(&paths)
        .map(|(scenario, path)| batch::kept_runs(scenario, runs, path, options.resume))
        .collect::<Result<_>>()?;
    let owns = |k: usize, run: u64| options.shard.is_none_or(|s| s.includes(k as u64 * runs + run));
    let mut wanted = 0;
    let mut jobs: Vec<(usize, u64)> = Vec::new();
    for run in 0..runs {
        for k in (0..points).filter(|&k| owns(k, run)) {
            wanted += 1;
            if !kept[k].contains(&run) {
                jobs.push((k, run));
            }
        }
    }
    let mut summary =
        SweepSummary { points, wanted, kept: wanted - jobs.len() as u64, written: 0, agent_steps: 0, seconds: 0.0 };
    let mut writers: Vec<Option<std::fs::File>> = (0..points).map(|_| None).collect();
    let total = jobs.len() as u64;
    let start = Instant::now();
    let work = |&(k, run): &(usize, u64)| batch::record_line(&sweep.scenarios[k], runs, run);
    crate::experiment::in_order::run_in_order(&jobs, options.jobs, work, |i, (line, steps)| {
        let k = jobs[i].0;
        let file = paths[k].display().to_string();
        let io = |source| Error::Io { context: file.clone(), source };
        let writer = match &mut writers[k] {
            Some(w) => w,
            slot => slot.insert(batch::open_locked(&paths[k])?),
        };
        writer.write_all(format!("{line}\n").as_bytes()).map_err(io)?;
        writer.flush().map_err(io)?;
        summary.written += 1;
        summary.agent_steps += steps;
        progress(summary.written, total, summary.agent_steps, start.elapsed().as_secs_f64());
        Ok(())
    })?;
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}
