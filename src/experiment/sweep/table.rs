//! `cll sweep DIR --table`: one row per grid point from its batch files (the point's file and
//! any shard files beside it): the final layer's subtask at the end, its mean with a 95 %
//! bootstrap interval (the report's statistics), MFM-Even, every subtask at the end,
//! mutations and long-term-memory draws.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use super::Sweep;
use crate::error::{Error, Result};
use crate::experiment::record::{self, BatchRecord};
use crate::metrics::stats::{self, BootstrapMethod};

/// The table of a sweep.
#[derive(Clone, Debug, Serialize)]
pub struct SweepTable {
    pub schema: String,
    pub rows: Vec<PointRow>,
}

/// One grid point's row.
#[derive(Clone, Debug, Serialize)]
pub struct PointRow {
    pub file: String,
    pub set: Vec<String>,
    /// Runs found (of the manifest's runs).
    pub runs: usize,
    /// The final layer's subtask.
    pub final_subtask: String,
    pub final_mean: Option<f64>,
    /// 95 % percentile bootstrap interval of the mean over runs.
    pub final_ci_95: Option<(f64, f64)>,
    /// Mean over runs of each run's mean MFM-Even.
    pub mfm_even: Option<f64>,
    /// Every subtask's mean score at the end of the run, in training order.
    pub at_end: Vec<(String, f64)>,
    pub mutations_mean: Option<f64>,
    pub ltm_draws_mean: Option<f64>,
    /// Means over runs of the continual-learning metrics (docs/continual.md).
    pub average_accuracy: Option<f64>,
    pub bwt: Option<f64>,
    pub fwt: Option<f64>,
    pub average_forgetting: Option<f64>,
}

/// Schema id of the table's JSON.
pub const TABLE_SCHEMA: &str = "cll-sweep-table/1";

/// The records of point `k`: its file and its shard files, each run once; a record of another
/// scenario (hash) or a run found twice is refused naming the files.
fn point_records(sweep: &Sweep, k: usize) -> Result<Vec<BatchRecord>> {
    let point = &sweep.manifest.points[k];
    let stem = point.file.strip_suffix(".jsonl").unwrap_or(&point.file);
    let shard_prefix = format!("{stem}.shard-");
    let mut files = vec![sweep.dir.join(&point.file)];
    let listing = std::fs::read_dir(&sweep.dir).map_err(Error::io(sweep.dir.display().to_string()))?;
    let mut shards: Vec<_> = listing
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|name| name.starts_with(&shard_prefix) && name.ends_with(".jsonl"))
        .collect();
    shards.sort();
    files.extend(shards.into_iter().map(|name| sweep.dir.join(name)));
    let mut by_run: BTreeMap<u64, (String, BatchRecord)> = BTreeMap::new();
    for path in files.iter().filter(|p| p.is_file()) {
        let file = crate::text::clean(&path.display().to_string());
        for (line, r) in record::read(path)?.records {
            if r.provenance.scenario_hash != point.scenario_hash {
                return Err(Error::Usage(format!(
                    "{file}: line {line}: is not a record of this point (another scenario hash)"
                )));
            }
            if let Some((first, _)) = by_run.get(&r.run) {
                return Err(Error::Usage(format!("{file}: line {line}: run {} is in {first} already", r.run)));
            }
            by_run.insert(r.run, (format!("{file}:{line}"), r));
        }
    }
    Ok(by_run.into_values().map(|(_, r)| r).collect())
}

fn mean_of(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| stats::mean(values))
}

/// The table of every point of the sweep.
pub fn sweep_table(sweep: &Sweep) -> Result<SweepTable> {
    let mut rows = Vec::new();
    for (k, point) in sweep.manifest.points.iter().enumerate() {
        let records = point_records(sweep, k)?;
        let final_subtask = sweep.scenarios[k].layers.last().map_or(String::new(), |l| l.subtask.clone());
        let last_scores = |r: &BatchRecord| r.outcome.layers.last().map(|l| l.scores.clone()).unwrap_or_default();
        let finals: Vec<f64> = records.iter().filter_map(|r| last_scores(r).get(&final_subtask)).collect();
        // Training order first (records keep their keys sorted), then any subtask no layer trains.
        let mut subtasks: Vec<String> = Vec::new();
        let recorded =
            records.first().map_or(Vec::new(), |r| last_scores(r).0.iter().map(|s| s.subtask.clone()).collect());
        for id in sweep.scenarios[k].layers.iter().map(|l| &l.subtask).chain(&recorded) {
            if recorded.contains(id) && !subtasks.contains(id) {
                subtasks.push(id.clone());
            }
        }
        let at_end = subtasks
            .iter()
            .map(|id| {
                let values: Vec<f64> = records.iter().filter_map(|r| last_scores(r).get(id)).collect();
                (id.clone(), stats::mean(&values))
            })
            .collect();
        let over_runs = |f: fn(&BatchRecord) -> Option<f64>| mean_of(&records.iter().filter_map(f).collect::<Vec<_>>());
        let counts = |f: fn(&BatchRecord) -> u64| mean_of(&records.iter().map(|r| f(r) as f64).collect::<Vec<_>>());
        rows.push(PointRow {
            file: point.file.clone(),
            set: point.set.iter().map(ToString::to_string).collect(),
            runs: records.len(),
            final_mean: mean_of(&finals),
            final_ci_95: stats::stratified_bootstrap_ci(&[&finals], |s| stats::mean(s[0]), BootstrapMethod::Percentile),
            final_subtask,
            mfm_even: mean_of(&records.iter().map(|r| r.outcome.forgetting.mfm_even.mean).collect::<Vec<_>>()),
            at_end,
            mutations_mean: counts(|r| r.outcome.mutations),
            ltm_draws_mean: counts(|r| r.outcome.ltm_draws),
            average_accuracy: over_runs(|r| Some(r.outcome.continual.average_accuracy)),
            bwt: over_runs(|r| r.outcome.continual.bwt),
            fwt: over_runs(|r| r.outcome.continual.fwt),
            average_forgetting: over_runs(|r| r.outcome.continual.average_forgetting),
        });
    }
    Ok(SweepTable { schema: TABLE_SCHEMA.to_string(), rows })
}

fn cell(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "–".to_string(), |v| format!("{v:.digits$}"))
}

impl SweepTable {
    /// A Markdown table, one row per point, with a note on every column.
    pub fn to_markdown(&self, runs: u64) -> String {
        let mut out = String::new();
        let subtasks: Vec<&str> = self
            .rows
            .iter()
            .find(|r| !r.at_end.is_empty())
            .map_or(Vec::new(), |r| r.at_end.iter().map(|(s, _)| s.as_str()).collect());
        let _ = write!(out, "| point | settings | runs | final task mean | 95 % CI | MFM-Even |");
        for s in &subtasks {
            let _ = write!(out, " {s} at end |");
        }
        out.push_str(
            " ACC | BWT | FWT | forgetting | mutations (mean) | LTM draws (mean) |\n|---|---|---:|---:|---|---:|",
        );
        out.push_str(&"---:|".repeat(subtasks.len() + 6));
        out.push('\n');
        for row in &self.rows {
            let ci = row.final_ci_95.map_or_else(|| "–".to_string(), |(lo, hi)| format!("[{lo:.4}, {hi:.4}]"));
            let _ = write!(
                out,
                "| {} | {} | {}/{runs} | {} ({}) | {ci} | {} |",
                row.file.trim_end_matches(".jsonl"),
                crate::text::clean(&row.set.join(" ")),
                row.runs,
                cell(row.final_mean, 4),
                row.final_subtask,
                cell(row.mfm_even, 5),
            );
            for s in &subtasks {
                let _ = write!(out, " {} |", cell(row.at_end.iter().find(|(id, _)| id == s).map(|(_, v)| *v), 4));
            }
            let _ = writeln!(
                out,
                " {} | {} | {} | {} | {} | {} |",
                cell(row.average_accuracy, 4),
                cell(row.bwt, 4),
                cell(row.fwt, 4),
                cell(row.average_forgetting, 4),
                cell(row.mutations_mean, 1),
                cell(row.ltm_draws_mean, 1)
            );
        }
        out.push_str(&format!(
            "\nFinal task: the final layer's subtask at the end of each run, mean over runs; 95 % CI: percentile bootstrap of that mean ({} resamples, seed {:#x}). MFM-Even: each run's mean MFM-Even, averaged over runs. Subtasks at end: mean over runs. ACC, BWT, FWT, forgetting: average accuracy, backward and forward transfer, average forgetting of each run (docs/continual.md), mean over runs. Mutations and LTM draws: counts per run, mean over runs.\n",
            stats::BOOTSTRAP_RESAMPLES,
            stats::BOOTSTRAP_SEED
        ));
        out
    }
}
