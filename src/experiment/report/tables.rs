//! The report's tables as data: what `build` computes and the Markdown, CSV and JSON forms
//! print.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::metrics::ForgettingSummary;
use crate::metrics::stats::{self, TestResult};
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

/// Mean and sample SD of the scores, for tables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub n: usize,
    pub mean: f64,
    pub sd: f64,
}

pub(super) fn summary(x: &[f64]) -> Summary {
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
    /// The runs that forgot most, and how to open each in the lab.
    pub forgot_most: Vec<WorstRun>,
    #[serde(skip)]
    pub(super) finals: Vec<f64>,
    #[serde(skip)]
    pub(super) mfm_per_run: Vec<f64>,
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

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub conditions: Vec<ConditionReport>,
    pub comparisons: Vec<Comparison>,
    pub transfer: Vec<Transfer>,
    pub notes: Vec<String>,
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

/// One run that forgot much.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorstRun {
    pub file: String,
    pub run: u64,
    pub seed: u64,
    /// What it is listed for, in words.
    pub why: String,
    /// Opens the run in the lab (at the event, for a drop).
    pub command: String,
}

impl ConditionReport {
    /// Per layer, the run-averaged curve of its subtask; none when the runs have no common
    /// curve.
    pub fn layer_curves(&self) -> Option<Vec<&[f64]>> {
        self.forgetting.as_ref()?;
        self.per_layer()
    }

    /// Per layer, the run-averaged curve of its subtask, if every layer's subtask has one.
    pub(super) fn per_layer(&self) -> Option<Vec<&[f64]>> {
        self.layer_subtasks
            .iter()
            .map(|id| self.mean_curve.iter().find(|(s, _)| s == id).map(|(_, v)| v.as_slice()))
            .collect()
    }
}
