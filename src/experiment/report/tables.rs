//! The report's tables as data: what `build` computes and the Markdown, CSV and JSON forms
//! print.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::metrics::ForgettingSummary;
use crate::metrics::stats;
use crate::named::Named;
use crate::scenario::{LearnerKind, MemoryKind, Profile};

/// A condition: what a group of runs shares. Conditions are listed in the order of their names.
/// Runs of different scenario hashes (other budgets, other `--set` values) or crate versions are
/// different conditions, never merged.
#[derive(Clone, Debug, Serialize)]
pub struct Condition {
    pub scenario: String,
    pub(crate) learner: LearnerKind,
    pub(crate) memory: MemoryKind,
    pub(crate) profile: Profile,
    /// One layer only: labelled `mono`, as its memory kind does nothing between layers.
    pub(crate) monolithic: bool,
    pub(crate) scenario_hash: String,
    pub(crate) crate_version: String,
    /// The fields its runs set by path (`--set`, a sweep's grid point), as `path=value`;
    /// informative, not part of its identity (the scenario hash is).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(crate) settings: Vec<String>,
    /// What tells this condition from another of the report with the same name (the settings
    /// that differ, else its scenario hash and crate version); part of its label. Set by the
    /// report, not part of its identity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) distinguished_by: Option<String>,
}

impl Condition {
    /// The condition a run of `header` (built by `crate_version`) belongs to: its header but
    /// the seed, which tells the condition's runs apart. `monolithic` when it ran one layer.
    pub(crate) fn of_run(header: &crate::experiment::RunHeader, crate_version: &str, monolithic: bool) -> Self {
        Self {
            scenario: header.scenario.clone(),
            learner: header.learner,
            memory: header.memory,
            profile: header.profile,
            monolithic,
            scenario_hash: header.scenario_hash.clone(),
            crate_version: crate_version.to_string(),
            settings: Vec::new(),
            distinguished_by: None,
        }
    }

    fn names(&self) -> (&str, &str, &str, &str) {
        let memory = if self.monolithic { "mono" } else { self.memory.name() };
        (&self.scenario, self.learner.name(), memory, self.profile.name())
    }

    /// The label without what tells it from conditions of the same name.
    pub(crate) fn name(&self) -> String {
        let (scenario, learner, memory, profile) = self.names();
        format!("{scenario} {learner} {memory} {profile}")
    }

    pub(crate) fn label(&self) -> String {
        match &self.distinguished_by {
            Some(d) => format!("{} [{d}]", self.name()),
            None => self.name(),
        }
    }

    /// What `distinguished_by` says of this condition: a short scenario hash and the version.
    pub(crate) fn provenance_words(&self) -> String {
        let hash: String = self.scenario_hash.chars().take(12).collect();
        format!("scenario hash {hash}, cll-lab {}", self.crate_version)
    }

    /// `mono`, or the memory kind's name.
    pub(crate) fn memory_name(&self) -> &str {
        self.names().2
    }

    /// The label as a file-name part.
    pub(crate) fn slug(&self) -> String {
        self.label().chars().map(|ch| if ch.is_ascii_alphanumeric() || ch == '-' { ch } else { '_' }).collect()
    }

    #[allow(clippy::type_complexity)]
    fn key(&self) -> ((&str, &str, &str, &str), &str, &str, &str) {
        (self.names(), self.memory.name(), &self.scenario_hash, &self.crate_version)
    }
}

impl PartialEq for Condition {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl Eq for Condition {}

impl Ord for Condition {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key().cmp(&other.key())
    }
}

impl PartialOrd for Condition {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// How two conditions' runs are compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Compared pair by pair on the run seeds both conditions have (all of them, or the shared
    /// ones; the comparison's `n_pairs` and `design_words` say which).
    PairedOnRunSeed,
    /// No run seed shared: independent samples.
    Unpaired,
}

impl Design {
    pub(crate) fn words(self) -> &'static str {
        match self {
            Design::PairedOnRunSeed => "paired on run seed",
            Design::Unpaired => "unpaired (run seeds differ)",
        }
    }
}

/// Why an interval of the report is absent, by the name of its field (`mean_difference_95`, …).
pub(crate) type NoInterval = BTreeMap<&'static str, String>;

/// A 95 % interval and how it was found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Interval {
    pub(crate) method: &'static str,
    pub(crate) low: f64,
    pub(crate) high: f64,
}

/// Mean and sample SD (n − 1) over runs, for tables; named `runs_mean` and `runs_sd` wherever
/// printed, so that they are never taken for the spread over episodes of a run-averaged curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub(crate) n: usize,
    #[serde(rename = "runs_mean")]
    pub(crate) mean: f64,
    #[serde(rename = "runs_sd")]
    pub(crate) sd: f64,
}

pub(super) fn summary(x: &[f64]) -> Summary {
    Summary { n: x.len(), mean: stats::mean(x), sd: stats::variance(x).sqrt() }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LayerRow {
    pub(crate) layer: usize,
    pub(crate) name: String,
    /// Per subtask id.
    pub(crate) scores: BTreeMap<String, Summary>,
}

/// Serialized as `{"pd": {"curve_mean", "curve_sd_over_episodes"}, …, "mfm_even_per_run":
/// {"n", "runs_mean", "runs_sd"}}`.
#[derive(Clone, Debug, PartialEq)]
pub struct ForgettingRow {
    /// On the run-averaged curve (REFERENCE-SIM §10.2): mean and population SD over episodes.
    pub(crate) curve: ForgettingSummary,
    /// Spread over runs of each run's own mean MFM-Even.
    pub(crate) mfm_even_per_run: Summary,
}

impl Serialize for ForgettingRow {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        #[derive(Serialize)]
        struct OfCurve {
            curve_mean: f64,
            curve_sd_over_episodes: f64,
        }
        let mut map = serializer.serialize_map(Some(6))?;
        for (name, m) in self.curve.named() {
            let key = name.to_lowercase().replace(' ', "_");
            map.serialize_entry(&key, &OfCurve { curve_mean: m.mean, curve_sd_over_episodes: m.sd })?;
        }
        map.serialize_entry("mfm_even_per_run", &self.mfm_even_per_run)?;
        map.end()
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairsRow {
    /// Changes between consecutive layer ends, `L{i}->L{i+1}`.
    pub(crate) changes: BTreeMap<String, Summary>,
    pub(crate) reversions: Summary,
    pub(crate) repaired: Option<Summary>,
    pub(crate) permanently_damaged: Option<Summary>,
    pub(crate) ltm_entries: Summary,
    pub(crate) ltm_draws: Summary,
}

/// The continual-learning metrics of docs/continual.md, runs_mean (runs_sd) over runs; a
/// metric no run has (BWT, FWT and forgetting with one layer) is absent.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContinualRow {
    pub(crate) average_accuracy: Summary,
    pub(crate) bwt: Option<Summary>,
    pub(crate) fwt: Option<Summary>,
    pub(crate) average_forgetting: Option<Summary>,
    /// Per layer but the last, in training order.
    pub(crate) forgetting: Vec<LayerForgetting>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LayerForgetting {
    pub(crate) layer: usize,
    pub(crate) subtask: String,
    pub(crate) forgetting: Summary,
}

/// Everything reported of one condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionReport {
    pub condition: Condition,
    pub(crate) runs: usize,
    pub(crate) layers: Vec<LayerRow>,
    /// The final layer's subtask and its score at the end of every run.
    pub(crate) final_subtask: String,
    pub(crate) final_scores: Summary,
    pub(crate) final_iqm: f64,
    pub(crate) final_iqm_95: Option<Interval>,
    pub(crate) forgetting: Option<ForgettingRow>,
    /// Why `forgetting` is absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) no_forgetting_curve_because: Option<String>,
    /// Each run's own mean MFM-Even over its episodes (from its record's exact scores),
    /// runs_mean (runs_sd) over runs.
    pub(crate) mfm_even_per_run: Summary,
    /// Why an interval is absent, by its field.
    #[serde(skip_serializing_if = "NoInterval::is_empty")]
    pub(crate) no_interval_because: NoInterval,
    pub(crate) pairs: PairsRow,
    pub(crate) continual: ContinualRow,
    pub(crate) agent_steps: u64,
    /// The runs that forgot most, and how to open each in the lab.
    pub(crate) forgot_most: Vec<WorstRun>,
    #[serde(skip)]
    pub(super) finals: Vec<f64>,
    /// The seeds of the runs behind `finals`, in run order.
    #[serde(skip)]
    pub(super) final_seeds: Vec<u64>,
    #[serde(skip)]
    pub(super) mfm_per_run: Vec<f64>,
    #[serde(skip)]
    pub(super) mfm_seeds: Vec<u64>,
    /// The run-averaged curve of every subtask (for figures and transfer metrics).
    #[serde(skip)]
    pub(crate) mean_curve: Vec<(String, Vec<f64>)>,
    /// Per curve of `mean_curve` and episode, the half-width of its 95 % t interval over runs.
    #[serde(skip)]
    pub(crate) curve_band: Vec<Vec<f64>>,
    /// Each run's seed and its final layer's own-subtask curve (from that run's own final-layer
    /// start), for the transfer metrics.
    #[serde(skip)]
    pub(super) final_layer_runs: Vec<(u64, Vec<f64>)>,
    #[serde(skip)]
    pub(crate) layer_lengths: Vec<u64>,
    /// Each layer's subtask, in training order.
    #[serde(skip)]
    pub(crate) layer_subtasks: Vec<String>,
}

/// Transfer of CLL against LL on the final layer's own subtask, from run-averaged curves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct Transfer {
    pub(crate) cll: Condition,
    pub(crate) ll: Condition,
    pub(crate) jumpstart: f64,
    pub(crate) asymptotic: f64,
    pub(crate) area_cll: f64,
    pub(crate) area_ll: f64,
    pub(crate) transfer_ratio: f64,
    pub(crate) transfer_regret: f64,
    pub(crate) calibrated_transfer_ratio: f64,
    /// How the runs behind the intervals were resampled (as the comparisons' design).
    pub(crate) design: Design,
    pub(crate) design_words: String,
    /// Runs of each condition, and the pairs compared (0 when unpaired).
    pub(crate) n_cll: usize,
    pub(crate) n_ll: usize,
    pub(crate) n_pairs: usize,
    /// Episodes compared: the longest final layer of the runs compared.
    pub(crate) episodes: usize,
    /// Runs whose final layer halted before that, their last score held to its end.
    pub(crate) halted_runs: usize,
    /// 95 % BCa intervals over runs; transfer regret, not a function of per-run values, has none.
    pub(crate) jumpstart_95: Option<Interval>,
    pub(crate) asymptotic_95: Option<Interval>,
    pub(crate) transfer_ratio_95: Option<Interval>,
    pub(crate) calibrated_transfer_ratio_95: Option<Interval>,
    /// Why an interval is absent, by its field.
    #[serde(skip_serializing_if = "NoInterval::is_empty")]
    pub(crate) no_interval_because: NoInterval,
}

/// One run that forgot much.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct WorstRun {
    pub(crate) file: String,
    pub(crate) run: u64,
    pub(crate) seed: u64,
    /// What it is listed for, in words.
    pub(crate) why: String,
    /// Opens the run in the lab (at the event, for a drop).
    pub(crate) command: String,
}

impl Transfer {
    /// Every number by its JSON name, in the struct's order.
    pub(crate) fn named(&self) -> [(&'static str, f64); 7] {
        [
            ("jumpstart", self.jumpstart),
            ("asymptotic", self.asymptotic),
            ("area_cll", self.area_cll),
            ("area_ll", self.area_ll),
            ("transfer_ratio", self.transfer_ratio),
            ("transfer_regret", self.transfer_regret),
            ("calibrated_transfer_ratio", self.calibrated_transfer_ratio),
        ]
    }
}

impl ConditionReport {
    /// The subtask ids of the layer-end tables: the layers' own in training order, then any
    /// other in the order of the run's curves (the scenario's order of subtasks).
    pub(crate) fn score_ids(&self) -> Vec<String> {
        let mut ids: Vec<String> = Vec::new();
        let curves = self.mean_curve.iter().map(|(id, _)| id);
        let all = self.layers.iter().flat_map(|l| l.scores.keys());
        for id in self.layer_subtasks.iter().chain(curves).chain(all) {
            if !ids.contains(id) {
                ids.push(id.clone());
            }
        }
        ids
    }

    /// Per layer, the run-averaged curve of its subtask; none when the runs have no common
    /// curve.
    pub(crate) fn layer_curves(&self) -> Option<Vec<&[f64]>> {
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
