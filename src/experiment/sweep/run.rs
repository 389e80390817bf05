//! Running a sweep: every point × run this shard owns, in parallel, each line appended to its
//! point's file in run order.

use std::collections::BTreeSet;
use std::time::Instant;

use super::Sweep;
use crate::engine::same_prefix;
use crate::error::Result;
use crate::experiment::batch::{self, Progress};

/// What a sweep did.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSummary {
    pub points: usize,
    /// Point × run jobs this shard owns.
    pub wanted: u64,
    /// Of those, already in the files before (with `--resume`).
    pub kept: u64,
    pub written: u64,
    /// Agent-steps simulated (the layers a group of points shares counted once).
    pub agent_steps: u64,
    pub seconds: f64,
    /// The groups of points (0-based) forked from one prefix per run.
    pub forked: Vec<Vec<usize>>,
}

impl SweepSummary {
    /// One line for stderr.
    pub fn describe(&self, options: &batch::Running) -> String {
        let forked = if self.forked.is_empty() {
            String::new()
        } else {
            let groups: Vec<String> = self.forked.iter().map(|g| point_list(g)).collect();
            format!(
                "; points {} forked at the final layer's start (their earlier layers run once per run)",
                groups.join(" and ")
            )
        };
        format!(
            "{} points; {} runs written, {} kept, of {} in this {}; {:.1} s, {:.2} M agent-steps/s{forked}",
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
    let groups = prefix_groups(sweep);
    // One job per run and group: the points of the group this shard owns and still needs.
    let mut wanted = 0;
    let mut jobs: Vec<(Vec<usize>, u64)> = Vec::new();
    for run in 0..runs {
        for group in &groups {
            let owned: Vec<usize> = group.iter().copied().filter(|&k| owns(k, run)).collect();
            wanted += owned.len() as u64;
            let needed: Vec<usize> = owned.into_iter().filter(|k| !kept[*k].contains(&run)).collect();
            if !needed.is_empty() {
                jobs.push((needed, run));
            }
        }
    }
    let total: u64 = jobs.iter().map(|(ks, _)| ks.len() as u64).sum();
    let forked = groups.iter().filter(|g| g.len() > 1).cloned().collect();
    let mut summary =
        SweepSummary { points, wanted, kept: wanted - total, written: 0, agent_steps: 0, seconds: 0.0, forked };
    let mut writers: Vec<Option<std::fs::File>> = (0..points).map(|_| None).collect();
    let start = Instant::now();
    let work = |(ks, run): &(Vec<usize>, u64)| match ks.as_slice() {
        [k] => batch::record_line(&sweep.scenarios[*k], runs, *run).map(|(line, steps)| (vec![line], steps)),
        _ => {
            let scenarios: Vec<_> = ks.iter().map(|&k| &sweep.scenarios[k]).collect();
            batch::forked_lines(&scenarios, runs, *run)
        }
    };
    crate::experiment::in_order::run_in_order(&jobs, options.jobs, work, |i, (lines, steps)| {
        for (&k, line) in jobs[i].0.iter().zip(lines) {
            let writer = match &mut writers[k] {
                Some(w) => w,
                slot => slot.insert(batch::open_locked(&paths[k])?),
            };
            batch::append_line(writer, &paths[k], &line)?;
            summary.written += 1;
        }
        summary.agent_steps += steps;
        progress(summary.written, total, summary.agent_steps, start.elapsed().as_secs_f64());
        Ok(())
    })?;
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

/// The points, in order, grouped by the run they share until the final layer
/// ([`same_prefix`]); a group of several is forked. A one-layer scenario shares nothing, so
/// each of its points is a group of its own.
fn prefix_groups(sweep: &Sweep) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (k, scenario) in sweep.scenarios.iter().enumerate() {
        let shared = scenario.layers.len() > 1;
        match groups.iter_mut().find(|g| shared && same_prefix(&sweep.scenarios[g[0]], scenario)) {
            Some(group) => group.push(k),
            None => groups.push(vec![k]),
        }
    }
    groups
}

/// Points (0-based) as the manifest numbers them: `1–6`, or `1, 3, 5`.
fn point_list(points: &[usize]) -> String {
    let contiguous = points.windows(2).all(|w| w[1] == w[0] + 1);
    match (points.first(), points.last()) {
        (Some(a), Some(b)) if contiguous && points.len() > 2 => format!("{}–{}", a + 1, b + 1),
        _ => points.iter().map(|k| (k + 1).to_string()).collect::<Vec<_>>().join(", "),
    }
}
