//! `cll sweep DIR --table`: one row per grid point from its batch files (the point's file and
//! any shard files beside it), by the report's statistics (`report::SweepSection`): the final
//! layer's subtask at the end with the 95 % bootstrap interval of its mean, MFM-Even per run with
//! its interval, each CLL point against its LL point (paired on run seed, as the points of a
//! sweep share their seeds), every subtask at the end, the continual-learning metrics,
//! mutations and long-term-memory draws.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::ops::Bound;
use std::path::Path;

use serde::Serialize;

use super::{MANIFEST, Manifest, Sweep};
use crate::error::{Error, Result};
use crate::experiment::record::{self, BatchRecord, Sourced};
use crate::experiment::report::{self, AgainstReference, Design, SweepRow};
use crate::metrics::stats;
/// The table of a sweep.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct SweepTable {
    pub(crate) schema: String,
    pub(crate) rows: Vec<PointRow>,
}

/// One grid point's row.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct PointRow {
    pub(crate) file: String,
    pub(crate) set: Vec<String>,
    /// Runs found (of the manifest's runs).
    pub(crate) runs: usize,
    /// The final layer's subtask.
    pub(crate) final_subtask: String,
    pub(crate) final_mean: Option<f64>,
    /// 95 % percentile bootstrap interval of the mean over runs.
    pub(crate) final_ci_95: Option<(f64, f64)>,
    /// Mean over runs of each run's mean MFM-Even.
    pub(crate) mfm_even: Option<f64>,
    /// Every subtask's mean score at the end of the run, in training order.
    pub(crate) at_end: Vec<(String, f64)>,
    /// 95 % bootstrap interval of the mean of MFM-Even per run.
    pub(crate) mfm_even_ci_95: Option<(f64, f64)>,
    pub(crate) mutations_mean: Option<f64>,
    pub(crate) ltm_draws_mean: Option<f64>,
    /// The LL point a CLL point is compared with, and the comparisons (the report's).
    pub(crate) reference: Option<String>,
    pub(crate) final_against_reference: Option<AgainstReference>,
    pub(crate) mfm_even_against_reference: Option<AgainstReference>,
    /// Means over runs of the continual-learning metrics (docs/continual.md).
    pub(crate) average_accuracy: Option<f64>,
    pub(crate) bwt: Option<f64>,
    pub(crate) fwt: Option<f64>,
    pub(crate) average_forgetting: Option<f64>,
}

/// Schema id of the table's JSON.
pub(crate) const TABLE_SCHEMA: &str = "cll-sweep-table/2";

/// The names of the files in `dir`, sorted; listed once for all the points.
fn listing(dir: &Path) -> Result<BTreeSet<String>> {
    let listing = std::fs::read_dir(dir).map_err(Error::io(dir.display().to_string()))?;
    Ok(listing.filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned())).collect())
}

/// The shard files of a point's file (`point.jsonl`: `point.shard-*.jsonl`) in `names`, sorted.
fn shards<'a>(names: &'a BTreeSet<String>, point_file: &str) -> impl Iterator<Item = &'a String> {
    let stem = point_file.strip_suffix(".jsonl").unwrap_or(point_file);
    let shard_prefix = format!("{stem}.shard-");
    names
        .range::<str, _>((Bound::Included(shard_prefix.as_str()), Bound::Unbounded))
        .take_while(move |name| name.starts_with(&shard_prefix))
        .filter(|name| name.ends_with(".jsonl"))
}

/// The records of point `k`: its file and its shard files (of the sweep folder's `names`), each
/// run once; a record of another scenario (hash) or a run found twice is refused naming the
/// files.
fn point_records(sweep: &Sweep, names: &BTreeSet<String>, k: usize) -> Result<Vec<BatchRecord>> {
    let point = &sweep.manifest.points[k];
    let mut files = vec![sweep.dir.join(&point.file)];
    files.extend(shards(names, &point.file).map(|name| sweep.dir.join(name)));
    let mut by_run: BTreeMap<u64, (String, BatchRecord)> = BTreeMap::new();
    for path in files.iter().filter(|p| p.is_file()) {
        let file = crate::text::clean(&path.display().to_string());
        let limits = sweep.scenarios.get(k).map_or_else(Default::default, |s| *s.limits());
        for (line, r) in record::read(path, &limits)?.records {
            if r.provenance.run.scenario_hash != point.scenario_hash {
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

/// The batch files of the sweep in `dir`: every point's file and shard files that exist, in
/// the manifest's order (what `cll report DIR` reads).
pub(crate) fn batch_files(dir: &Path) -> Result<Vec<String>> {
    let manifest = Manifest::read(&dir.join(MANIFEST))?;
    let names = listing(dir)?;
    let mut files = Vec::new();
    for point in &manifest.points {
        let own = names.get(point.file.as_str());
        files.extend(own.into_iter().chain(shards(&names, &point.file)).map(|n| dir.join(n).display().to_string()));
    }
    Ok(files)
}

/// The table of every point of the sweep, its scenarios on `registry`'s domains.
pub fn sweep_table(registry: &crate::scenario::Registry, sweep: &Sweep) -> Result<SweepTable> {
    let names = listing(&sweep.dir)?;
    let mut sourced = Vec::new();
    let mut per_point = Vec::new();
    for (k, point) in sweep.manifest.points.iter().enumerate() {
        let records = point_records(sweep, &names, k)?;
        per_point.push(records.len());
        let file = sweep.dir.join(&point.file).display().to_string();
        sourced.extend(records.into_iter().map(|record| Sourced { file: file.clone(), line: 0, record }));
    }
    let built = report::build_with(registry, &sourced, crate::metrics::stats::BootstrapMethod::Bca);
    let section = built.sweep.as_ref();
    // The records, sweep rows, conditions and points by scenario hash (the first of each).
    let mut records_of: BTreeMap<&str, Vec<&BatchRecord>> = BTreeMap::new();
    for r in sourced.iter().map(|s| &s.record) {
        records_of.entry(r.provenance.run.scenario_hash.as_str()).or_default().push(r);
    }
    let mut row_of: BTreeMap<&str, &SweepRow> = BTreeMap::new();
    for r in section.map_or(&[][..], |s| s.rows.as_slice()) {
        row_of.entry(r.condition.scenario_hash.as_str()).or_insert(r);
    }
    let mut condition_of: BTreeMap<&str, &report::ConditionReport> = BTreeMap::new();
    for c in &built.conditions {
        condition_of.entry(c.condition.scenario_hash.as_str()).or_insert(c);
    }
    let mut point_of: BTreeMap<&str, &super::Point> = BTreeMap::new();
    for p in &sweep.manifest.points {
        point_of.entry(p.scenario_hash.as_str()).or_insert(p);
    }
    let mut rows = Vec::new();
    for (k, point) in sweep.manifest.points.iter().enumerate() {
        let hash = point.scenario_hash.as_str();
        let records: &[&BatchRecord] = records_of.get(hash).map_or(&[], Vec::as_slice);
        let row: Option<&SweepRow> = row_of.get(hash).copied();
        // Without a sweep section (one point) the report's condition gives the same numbers.
        let condition = condition_of.get(hash).copied();
        let final_subtask = sweep.scenarios[k].layers.last().map_or(String::new(), |l| l.subtask.clone());
        let over_runs =
            |f: fn(&BatchRecord) -> Option<f64>| mean_of(&records.iter().filter_map(|r| f(r)).collect::<Vec<_>>());
        let counts = |f: fn(&BatchRecord) -> u64| mean_of(&records.iter().map(|r| f(r) as f64).collect::<Vec<_>>());
        let bounds = |i: &Option<report::Interval>| i.as_ref().map(|i| (i.low, i.high));
        rows.push(PointRow {
            file: point.file.clone(),
            set: point.set.iter().map(ToString::to_string).collect(),
            runs: per_point[k],
            final_mean: condition.filter(|c| c.final_scores.n > 0).map(|c| c.final_scores.mean),
            final_ci_95: row.and_then(|r| bounds(&r.final_mean_95)),
            final_subtask,
            mfm_even: row.filter(|r| r.mfm_even_per_run.n > 0).map(|r| r.mfm_even_per_run.mean),
            mfm_even_ci_95: row.and_then(|r| bounds(&r.mfm_even_mean_95)),
            at_end: row.map_or(Vec::new(), |r| r.at_end.iter().map(|(id, s)| (id.clone(), s.mean)).collect()),
            mutations_mean: counts(|r| r.outcome.mutations),
            ltm_draws_mean: counts(|r| r.outcome.ltm_draws),
            average_accuracy: over_runs(|r| Some(r.outcome.continual.average_accuracy)),
            bwt: over_runs(|r| r.outcome.continual.bwt),
            fwt: over_runs(|r| r.outcome.continual.fwt),
            average_forgetting: over_runs(|r| r.outcome.continual.average_forgetting),
            reference: row.and_then(|r| r.reference.as_ref()).map(|c| {
                let point = point_of.get(c.scenario_hash.as_str());
                point.map_or_else(|| c.label(), |p| p.file.trim_end_matches(".jsonl").to_string())
            }),
            final_against_reference: row.and_then(|r| r.final_against_reference.clone()),
            mfm_even_against_reference: row.and_then(|r| r.mfm_even_against_reference.clone()),
        });
    }
    Ok(SweepTable { schema: TABLE_SCHEMA.to_string(), rows })
}

fn cell(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "–".to_string(), |v| format!("{v:.digits$}"))
}

/// `Δ [95 %] paired|unpaired` and `test p (Holm p)` of a comparison with the LL point.
fn against(a: &Option<AgainstReference>) -> (String, String) {
    let Some(a) = a else { return ("–".into(), "–".into()) };
    let design = if a.design == Design::PairedOnRunSeed { "paired" } else { "unpaired" };
    let interval = a.mean_difference_95.as_ref().map_or("–".into(), |i| format!("[{:.4}, {:.4}]", i.low, i.high));
    let p = |x: f64| if x < 1e-3 { format!("{x:.2e}") } else { format!("{x:.4}") };
    let test = match (a.test, a.p, a.p_holm) {
        (Some(test), Some(x), Some(holm)) => format!("{test} p {} (Holm {})", p(x), p(holm)),
        _ => format!("– ({})", a.no_test_because.as_deref().unwrap_or("no test")),
    };
    (format!("{:+.4} {interval} {design}", a.mean_difference), test)
}

impl SweepTable {
    /// A Markdown table, one row per point, with a note on every column.
    pub(crate) fn to_markdown(&self, runs: u64) -> String {
        let mut out = String::new();
        let subtasks: Vec<&str> = self
            .rows
            .iter()
            .find(|r| !r.at_end.is_empty())
            .map_or(Vec::new(), |r| r.at_end.iter().map(|(s, _)| s.as_str()).collect());
        let _ = write!(
            out,
            "| point | settings | runs | final task mean | 95 % CI | against LL | test | MFM-Even | 95 % CI | against LL | test |"
        );
        for s in &subtasks {
            let _ = write!(out, " {s} at end |");
        }
        out.push_str(
            " ACC | BWT | FWT | forgetting | mutations (mean) | LTM draws (mean) |\n|---|---|---:|---:|---|---|---|---:|---|---|---|",
        );
        out.push_str(&"---:|".repeat(subtasks.len() + 6));
        out.push('\n');
        let ci = |c: Option<(f64, f64)>| c.map_or_else(|| "–".to_string(), |(lo, hi)| format!("[{lo:.4}, {hi:.4}]"));
        for row in &self.rows {
            let (final_delta, final_test) = against(&row.final_against_reference);
            let (mfm_delta, mfm_test) = against(&row.mfm_even_against_reference);
            let vs = row.reference.as_ref().map_or(String::new(), |r| format!("{} ", crate::text::clean(r)));
            let _ = write!(
                out,
                "| {} | {} | {}/{runs} | {} ({}) | {} | {}{final_delta} | {final_test} | {} | {} | {}{mfm_delta} | {mfm_test} |",
                row.file.trim_end_matches(".jsonl"),
                crate::text::clean(&row.set.join(" ")),
                row.runs,
                cell(row.final_mean, 4),
                row.final_subtask,
                ci(row.final_ci_95),
                if row.final_against_reference.is_some() { &vs } else { "" },
                cell(row.mfm_even, 5),
                ci(row.mfm_even_ci_95),
                if row.mfm_even_against_reference.is_some() { &vs } else { "" },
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
            "\nThe report's statistics (`cll report DIR` gives this table with the whole report). Final task: the final layer's subtask at the end of each run, mean over runs; 95 % CI: BCa bootstrap of that mean ({} resamples, seed {:#x}). Against LL: a CLL point minus the LL point with the same other settings (named first), with the 95 % BCa interval of the difference, paired on run seed (a sweep's points share their seeds), and the headline test's p (the paired t-test when paired, Welch's otherwise), Holm-adjusted within its family (one scenario and learner: the measures and conditions it compares; `cll report DIR` states the families). MFM-Even: each run's mean MFM-Even, averaged over runs, with the same interval and comparison. Subtasks at end: mean over runs. ACC, BWT, FWT, forgetting: average accuracy, backward and forward transfer, average forgetting of each run (docs/continual.md), mean over runs. Mutations and LTM draws: counts per run, mean over runs.\n",
            stats::BOOTSTRAP_RESAMPLES,
            stats::BOOTSTRAP_SEED
        ));
        out
    }
}
