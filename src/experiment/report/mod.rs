//! `cll report`: batch files grouped by condition (scenario, learner, memory, profile) into the
//! paper's tables: layer-end scores, the final task with its tests, forgetting metrics, pair
//! changes, and transfer metrics of CLL against LL. The Markdown and CSV forms are written by
//! `markdown.rs` and `csv.rs`.

mod csv;
mod markdown;

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::averages;
use super::record::{self, BatchRecord};
use crate::error::{Error, Result};
use crate::metrics::stats::{self, TestResult};
use crate::metrics::{CurveMean, ForgettingSummary, MeanSd, forgetting_series};
use crate::named::Named;
use crate::scenario::{LearnerKind, MemoryKind, Profile};

/// A condition: what a group of runs shares. Conditions are listed in the order of their names.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Condition {
    pub scenario: String,
    pub learner: LearnerKind,
    pub memory: MemoryKind,
    pub profile: Profile,
}

impl Condition {
    fn names(&self) -> (&str, &str, &str, &str) {
        (&self.scenario, self.learner.name(), self.memory.name(), self.profile.name())
    }

    pub fn label(&self) -> String {
        let (scenario, learner, memory, profile) = self.names();
        format!("{scenario} {learner} {memory} {profile}")
    }

    /// The label as a file-name part.
    pub fn slug(&self) -> String {
        self.label().chars().map(|ch| if ch.is_ascii_alphanumeric() || ch == '-' { ch } else { '_' }).collect()
    }
}

impl Ord for Condition {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.names().cmp(&other.names())
    }
}

impl PartialOrd for Condition {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// Reads every record of the files, in file order ([`record::read`]).
pub fn read_records(paths: &[String]) -> Result<Vec<BatchRecord>> {
    let mut out = Vec::new();
    for path in paths {
        out.extend(record::read(Path::new(path))?.records.into_iter().map(|(_, r)| r));
    }
    if out.is_empty() {
        return Err(Error::Usage("no records in the files given".into()));
    }
    Ok(out)
}

/// Mean and sample SD of the scores, for tables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub n: usize,
    pub mean: f64,
    pub sd: f64,
}

fn summary(x: &[f64]) -> Summary {
    Summary { n: x.len(), mean: stats::mean(x), sd: stats::variance(x).sqrt() }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LayerRow {
    pub layer: usize,
    pub name: String,
    /// Per subtask id.
    pub scores: BTreeMap<String, Summary>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForgettingRow {
    /// On the run-averaged curve (REFERENCE-SIM §10.2): mean and population SD over episodes.
    #[serde(flatten)]
    pub curve: ForgettingSummary,
    /// Spread over runs of each run's own mean MFM-Even.
    pub mfm_even_per_run: Summary,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairsRow {
    /// Changes between consecutive layer ends, `L{i}->L{i+1}`.
    pub changes: BTreeMap<String, Summary>,
    pub reversions: Summary,
    pub repaired: Option<Summary>,
    pub permanently_damaged: Option<Summary>,
    pub ltm_entries: Summary,
    pub ltm_draws: Summary,
}

/// Everything reported of one condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionReport {
    pub condition: Condition,
    pub runs: usize,
    pub layers: Vec<LayerRow>,
    /// The final layer's subtask and its score at the end of every run.
    pub final_subtask: String,
    pub final_scores: Summary,
    pub final_iqm: f64,
    pub forgetting: Option<ForgettingRow>,
    pub pairs: PairsRow,
    pub agent_steps: u64,
    #[serde(skip)]
    finals: Vec<f64>,
    #[serde(skip)]
    mfm_per_run: Vec<f64>,
    /// The run-averaged curve of every subtask (for figures and transfer metrics).
    #[serde(skip)]
    pub mean_curve: Vec<(String, Vec<f64>)>,
    #[serde(skip)]
    pub layer_lengths: Vec<u64>,
    /// Each layer's subtask, in training order.
    #[serde(skip)]
    pub layer_subtasks: Vec<String>,
}

/// A test of one condition against another on one measure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub measure: String,
    pub a: Condition,
    pub b: Condition,
    pub mean_difference: f64,
    pub z: Option<TestResult>,
    pub welch: Option<TestResult>,
    pub bootstrap_95: Option<(f64, f64)>,
    pub probability_of_improvement: f64,
}

/// Transfer of CLL against LL on the final layer's own subtask, from run-averaged curves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Transfer {
    pub cll: Condition,
    pub ll: Condition,
    pub jumpstart: f64,
    pub asymptotic: f64,
    pub area_cll: f64,
    pub area_ll: f64,
    pub transfer_ratio: f64,
    pub transfer_regret: f64,
    pub calibrated_transfer_ratio: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub conditions: Vec<ConditionReport>,
    pub comparisons: Vec<Comparison>,
    pub transfer: Vec<Transfer>,
    pub notes: Vec<String>,
}

fn condition_of(r: &BatchRecord) -> Condition {
    let p = &r.provenance;
    Condition { scenario: p.scenario.clone(), learner: p.learner, memory: p.memory, profile: p.profile }
}

fn condition_report(condition: Condition, runs: &[&BatchRecord]) -> ConditionReport {
    let first = runs[0];
    let first_layers = &first.outcome.layers;
    let layers = first_layers
        .iter()
        .enumerate()
        .map(|(l, layer)| {
            let mut scores = BTreeMap::new();
            for score in &layer.scores.0 {
                let id = &score.subtask;
                let values: Vec<f64> = runs.iter().filter_map(|r| r.outcome.layers.get(l)?.scores.get(id)).collect();
                scores.insert(id.clone(), summary(&values));
            }
            LayerRow { layer: l + 1, name: layer.name.clone(), scores }
        })
        .collect();
    let final_subtask = first_layers.last().map_or(String::new(), |l| l.subtask.clone());
    let finals: Vec<f64> =
        runs.iter().filter_map(|r| r.outcome.layers.last().and_then(|l| l.scores.get(&final_subtask))).collect();
    // Run-averaged curves, over the episodes every run has.
    // One run's curve decoded at a time: summed into the average, and its own MFM-Even taken.
    let ids: Vec<String> = first.curve.series.iter().map(|s| s.subtask.clone()).collect();
    let length = first.curve.episodes;
    let layer_positions: Option<Vec<usize>> =
        first_layers.iter().map(|l| ids.iter().position(|id| *id == l.subtask)).collect();
    let mut mean = CurveMean::default();
    let mut mfm_per_run = Vec::new();
    for c in runs.iter().filter(|r| r.curve.episodes == length).filter_map(|r| r.curve.decode()) {
        mean.add(&c);
        if let Some(positions) = &layer_positions {
            let per_layer: Vec<&[f64]> = positions.iter().map(|&j| c[j].as_slice()).collect();
            mfm_per_run.push(MeanSd::of(&forgetting_series(&per_layer).mfm_even).mean);
        }
    }
    // Runs of other lengths (a layer halted early) have no run-averaged curve.
    let common_curve = length > 0 && mean.runs() == runs.len();
    let mean_curve: Vec<(String, Vec<f64>)> = ids.into_iter().zip(mean.mean()).collect();
    let mut changes = BTreeMap::new();
    for l in 1..first_layers.len() {
        let values: Vec<f64> = runs
            .iter()
            .filter_map(|r| {
                r.outcome.pairs.between.iter().find(|c| c.from + 1 == l && c.to == l).map(|c| c.total.changes as f64)
            })
            .collect();
        changes.insert(format!("L{l}->L{}", l + 1), summary(&values));
    }
    let of = |f: &dyn Fn(&BatchRecord) -> Option<f64>| -> Vec<f64> { runs.iter().filter_map(|r| f(r)).collect() };
    let repaired = of(&|r| r.outcome.pairs.repaired.map(|v| v as f64));
    let damaged = of(&|r| r.outcome.pairs.permanently_damaged.map(|v| v as f64));
    let mut report = ConditionReport {
        condition,
        runs: runs.len(),
        layers,
        final_scores: summary(&finals),
        final_iqm: stats::iqm(&finals),
        final_subtask,
        forgetting: None,
        pairs: PairsRow {
            changes,
            reversions: summary(&of(&|r| Some(r.outcome.pairs.reversions.total as f64))),
            repaired: (!repaired.is_empty()).then(|| summary(&repaired)),
            permanently_damaged: (!damaged.is_empty()).then(|| summary(&damaged)),
            ltm_entries: summary(&of(&|r| Some(r.outcome.pairs.ltm_entries as f64))),
            ltm_draws: summary(&of(&|r| Some(r.outcome.ltm_draws as f64))),
        },
        agent_steps: runs.iter().map(|r| r.outcome.agent_steps).sum(),
        finals,
        mfm_per_run,
        mean_curve,
        layer_lengths: first_layers.iter().map(|l| l.episodes).collect(),
        layer_subtasks: first_layers.iter().map(|l| l.subtask.clone()).collect(),
    };
    if common_curve {
        report.forgetting = report.per_layer().map(|p| ForgettingRow {
            curve: ForgettingSummary::of(&forgetting_series(&p)),
            mfm_even_per_run: summary(&report.mfm_per_run),
        });
    }
    report
}

fn compare(measure: &str, a: &ConditionReport, b: &ConditionReport, x: &[f64], y: &[f64]) -> Comparison {
    Comparison {
        measure: measure.to_string(),
        a: a.condition.clone(),
        b: b.condition.clone(),
        mean_difference: stats::mean(x) - stats::mean(y),
        z: stats::z_test(x, y),
        welch: stats::welch_t_test(x, y),
        bootstrap_95: stats::bootstrap_ci(x, y),
        probability_of_improvement: stats::probability_of_improvement(x, y),
    }
}

/// The final layer's own-subtask curve of a condition over that layer's episodes.
fn final_layer_curve(c: &ConditionReport) -> Option<&[f64]> {
    let curve = &c.mean_curve.iter().find(|(id, _)| *id == c.final_subtask)?.1;
    let start = c.layer_lengths.iter().rev().skip(1).sum::<u64>() as usize;
    curve.get(start..)
}

fn transfer(cll: &ConditionReport, ll: &ConditionReport, max: f64) -> Option<Transfer> {
    let (a, b) = (final_layer_curve(cll)?, final_layer_curve(ll)?);
    let n = a.len().min(b.len());
    if n == 0 {
        return None;
    }
    let (a, b) = (&a[..n], &b[..n]);
    let tail = (n / 10).max(1);
    let area = |x: &[f64]| x.iter().sum::<f64>();
    let (area_cll, area_ll) = (area(a), area(b));
    let possible = max * n as f64 - area_ll;
    Some(Transfer {
        cll: cll.condition.clone(),
        ll: ll.condition.clone(),
        jumpstart: a[0] - b[0],
        asymptotic: stats::mean(&a[n - tail..]) - stats::mean(&b[n - tail..]),
        area_cll,
        area_ll,
        transfer_ratio: if area_ll != 0.0 { (area_cll - area_ll) / area_ll } else { f64::NAN },
        transfer_regret: a.iter().zip(b).map(|(x, y)| (y - x).max(0.0)).sum::<f64>() / n as f64,
        calibrated_transfer_ratio: if possible > 0.0 { (area_cll - area_ll) / possible } else { f64::NAN },
    })
}

/// Notes printed with every report.
const NOTES: [&str; 5] = [
    "SD: sample standard deviation over runs (n − 1). Forgetting metrics: on the run-averaged per-episode curve of each layer's subtask, mean and population SD over episodes (REFERENCE-SIM §10.2); MFM-Even per run: the spread of each run's own mean MFM-Even.",
    "Tests compare the final layer's subtask at the end of the run: the paper's two-tailed z-test (sample variances), Welch's t-test, a 95 % percentile bootstrap interval of the difference of means (10,000 resamples, ChaCha8 seed 0x5EEDB007), and the probability of improvement P(a > b) + ½ P(a = b).",
    "Transfer (CLL against LL, same scenario, learner and profile; final layer's subtask, run-averaged, over the final layer's episodes): jumpstart = first-episode difference; asymptotic = difference of the means of the last 10 % of episodes; transfer ratio = (area_CLL − area_LL) / area_LL (Taylor & Stone 2009).",
    "'Transfer regret' and 'calibrated transfer ratio' have no published definition; these are ours: transfer regret = the mean over the final layer's episodes of max(0, P_LL − P_CLL); calibrated transfer ratio = (area_CLL − area_LL) / (max × episodes − area_LL), the part of the possible improvement CLL realises.",
    "Monolithic baselines are conditions with one layer training the same final subtask (e.g. uav-mono) and the same learner and profile.",
];

/// Builds the report of all records.
pub fn build(records: &[BatchRecord]) -> Report {
    let mut groups: BTreeMap<Condition, Vec<&BatchRecord>> = BTreeMap::new();
    for r in records {
        groups.entry(condition_of(r)).or_default().push(r);
    }
    let conditions: Vec<ConditionReport> = groups
        .into_iter()
        .map(|(c, mut runs)| {
            runs.sort_by_key(|r| r.run);
            condition_report(c, &runs)
        })
        .collect();
    let mut comparisons = Vec::new();
    let mut transfers = Vec::new();
    for cll in conditions.iter().filter(|c| c.condition.memory == MemoryKind::Cll) {
        let Some(ll) = conditions.iter().find(|c| {
            c.condition.memory == MemoryKind::Ll
                && c.condition.scenario == cll.condition.scenario
                && c.condition.learner == cll.condition.learner
                && c.condition.profile == cll.condition.profile
        }) else {
            continue;
        };
        comparisons.push(compare("final task", cll, ll, &cll.finals, &ll.finals));
        comparisons.push(compare("MFM-Even per run", cll, ll, &cll.mfm_per_run, &ll.mfm_per_run));
        let max = records
            .iter()
            .find(|r| condition_of(r) == cll.condition)
            .and_then(|r| r.curve.series.iter().find(|s| s.subtask == cll.final_subtask).map(|s| s.max))
            .unwrap_or(1.0);
        transfers.extend(transfer(cll, ll, max));
    }
    for ll in conditions.iter().filter(|c| c.layers.len() > 1 && c.condition.memory == MemoryKind::Ll) {
        for mono in conditions.iter().filter(|m| {
            m.layers.len() == 1
                && m.final_subtask == ll.final_subtask
                && m.condition.learner == ll.condition.learner
                && m.condition.profile == ll.condition.profile
        }) {
            comparisons.push(compare("final task", ll, mono, &ll.finals, &mono.finals));
        }
    }
    Report { conditions, comparisons, transfer: transfers, notes: NOTES.iter().map(|n| n.to_string()).collect() }
}

impl ConditionReport {
    /// Per layer, the run-averaged curve of its subtask; none when the runs have no common
    /// curve.
    pub fn layer_curves(&self) -> Option<Vec<&[f64]>> {
        self.forgetting.as_ref()?;
        self.per_layer()
    }

    /// Per layer, the run-averaged curve of its subtask, if every layer's subtask has one.
    fn per_layer(&self) -> Option<Vec<&[f64]>> {
        self.layer_subtasks
            .iter()
            .map(|id| self.mean_curve.iter().find(|(s, _)| s == id).map(|(_, v)| v.as_slice()))
            .collect()
    }
}

impl Report {
    /// Writes `curves_<condition>.csv` into `dir` for every condition: the run-averaged score of
    /// every layer's subtask per episode, one column per layer. Returns the files written.
    pub fn write_curves(&self, dir: &Path) -> Result<Vec<String>> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io { context: dir.display().to_string(), source })?;
        let mut written = Vec::new();
        for c in &self.conditions {
            let Some(columns) = c.layer_curves() else { continue };
            let names: Vec<String> =
                c.layer_subtasks.iter().enumerate().map(|(l, id)| format!("L{}_{id}", l + 1)).collect();
            let path = dir.join(format!("curves_{}.csv", c.condition.slug()));
            averages::write(&path, ("episode", 1), &names, &columns)?;
            written.push(path.display().to_string());
        }
        Ok(written)
    }
}
