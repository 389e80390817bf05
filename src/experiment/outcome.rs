//! What one finished run came to (`cll run`, and the heart of every batch record): scores at
//! every layer end, pair changes and reversions, and forgetting metrics, as data that the CLI
//! prints as a table or as JSON and that a report reads back.

use serde::de::{MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Deserializer, Serialize};

use crate::domains::DomainInfo;
use crate::engine::LayerEnd;
use crate::lab::Lab;
use crate::memory::{PairOrigin, WorkingMemory};
use crate::metrics::{self, ForgettingSummary, PairCounts, Reversions};
use crate::named::Named;
use crate::scenario::Options;

/// Schema id of `cll run --format json`.
pub(crate) const RUN_SCHEMA: &str = "cll-run/1";

/// Scores of every subtask, in the domain's order (a record read back keeps the file's order);
/// whole numbers for counting subtasks.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ScoreMap(pub Vec<Score>);

/// One subtask's score.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    pub subtask: String,
    pub(crate) value: f64,
    /// A raw count, written as a whole number.
    pub(crate) integral: bool,
}

impl ScoreMap {
    fn new(info: &DomainInfo, scores: &[f64]) -> Self {
        Self(
            info.subtasks
                .iter()
                .zip(scores)
                .map(|(s, v)| Score { subtask: s.id.to_string(), value: *v, integral: s.integral })
                .collect(),
        )
    }

    pub fn get(&self, id: &str) -> Option<f64> {
        self.0.iter().find(|s| s.subtask == id).map(|s| s.value)
    }
}

impl Serialize for ScoreMap {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for s in &self.0 {
            if s.integral && s.value.fract() == 0.0 && s.value.abs() < 9.0e15 {
                map.serialize_entry(&s.subtask, &(s.value as i64))?;
            } else {
                map.serialize_entry(&s.subtask, &s.value)?;
            }
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ScoreMap {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Scores;
        impl<'de> Visitor<'de> for Scores {
            type Value = ScoreMap;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object of subtask scores")
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ScoreMap, A::Error> {
                let mut out = Vec::new();
                while let Some((subtask, value)) = map.next_entry::<String, serde_json::Number>()? {
                    let integral = value.is_i64() || value.is_u64();
                    out.push(Score { subtask, value: value.as_f64().unwrap_or(f64::NAN), integral });
                }
                Ok(ScoreMap(out))
            }
        }
        deserializer.deserialize_map(Scores)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayerOutcome {
    pub name: String,
    pub(crate) subtask: String,
    /// Episodes the layer ran.
    pub(crate) episodes: u64,
    /// Every subtask's recorded score at the layer's last episode.
    pub scores: ScoreMap,
    /// Q-learning only: per agent, the distinct state–action pairs the layer's training
    /// episodes took, and every pair (each action) of the states those episodes met.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pairs_tried: Option<Vec<u64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pairs_of_visited_states: Option<Vec<u64>>,
}

/// Pair changes between two layer ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairChange {
    pub(crate) from: usize,
    pub(crate) to: usize,
    #[serde(flatten)]
    pub(crate) total: PairCounts,
    pub(crate) per_agent: Vec<PairCounts>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct PairsOutcome {
    /// Every pair of layer ends `from < to`.
    pub(crate) between: Vec<PairChange>,
    pub(crate) reversions: Reversions,
    /// REFERENCE-SIM §10.4's counts (runs of at least 3 layers).
    pub(crate) repaired: Option<u64>,
    pub(crate) permanently_damaged: Option<u64>,
    /// Known pairs of the final policies, summed over agents.
    pub(crate) final_pairs: usize,
    /// Long-term memory entries at the end, summed over agents.
    pub(crate) ltm_entries: usize,
    /// Where the final policies' pairs came from, summed over agents.
    pub(crate) origins: OriginCounts,
}

/// Pairs counted by where their action came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct OriginCounts {
    pub(crate) random: usize,
    pub(crate) mutation: usize,
    pub(crate) long_term: usize,
    /// Written by the scenario's initial policy and never changed.
    pub(crate) given: usize,
}

impl OriginCounts {
    fn of(policies: &[WorkingMemory]) -> Self {
        let mut counts = Self::default();
        for table in policies {
            for state in table.known_states() {
                match table.origin(state) {
                    Some(PairOrigin::Random) => counts.random += 1,
                    Some(PairOrigin::Mutation) => counts.mutation += 1,
                    Some(PairOrigin::LongTerm) => counts.long_term += 1,
                    Some(PairOrigin::Given) => counts.given += 1,
                    None => {}
                }
            }
        }
        counts
    }
}

/// The JSON object of `cll run` (schema `cll-run/1`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub(crate) schema: String,
    pub(crate) version: String,
    /// The scenario, seed, learner, memory and profile.
    #[serde(flatten)]
    pub(crate) run: super::RunHeader,
    /// The options in force (the profile's, and the scenario's own).
    pub(crate) options: Options,
    /// The choices applied over the scenario file's own (command line, lesson, script).
    #[serde(default)]
    pub(crate) overrides: crate::scenario::Overrides,
    pub layers: Vec<LayerOutcome>,
    pub(crate) pairs: PairsOutcome,
    pub(crate) forgetting: ForgettingSummary,
    pub(crate) agent_steps: u64,
    /// Mutations that fired, and how many took their action from long-term memory.
    #[serde(default)]
    pub(crate) mutations: u64,
    #[serde(default)]
    pub(crate) ltm_draws: u64,
    /// Average accuracy, BWT, FWT and per-layer forgetting of the layer-end scores, each score
    /// as a fraction of its subtask's best (docs/continual.md).
    #[serde(default)]
    pub(crate) continual: metrics::ContinualMetrics,
}

/// The layer-end score matrix as fractions of each subtask's best (`r[j][i]`: layer `i`'s
/// subtask at the end of layer `j`), and each layer's subtask after the run's first episode
/// (the earliest score the lab records), for [`metrics::continual_metrics`].
fn continual_of(lab: &Lab, info: &DomainInfo) -> metrics::ContinualMetrics {
    let ends = lab.layer_ends();
    let subtasks: Vec<usize> = lab.setup().layers.iter().take(ends.len()).map(|p| p.subtask.index()).collect();
    let scale = |s: usize, v: f64| v / info.subtasks.get(s).map_or(1.0, |t| t.max).max(f64::MIN_POSITIVE);
    let r: Vec<Vec<f64>> = ends
        .iter()
        .map(|end| subtasks.iter().map(|&s| scale(s, end.scores.get(s).copied().unwrap_or(0.0))).collect())
        .collect();
    let baseline: Vec<f64> =
        subtasks.iter().filter_map(|&s| lab.curve().series(s).next().map(|v| scale(s, v))).collect();
    metrics::continual_metrics(&r, &baseline)
}

fn pairs_outcome(ends: &[LayerEnd], policies: &[WorkingMemory]) -> PairsOutcome {
    let mut between = Vec::new();
    for (i, a) in ends.iter().enumerate() {
        for b in &ends[i + 1..] {
            let per_agent: Vec<PairCounts> =
                a.policies.iter().zip(&b.policies).map(|(p, q)| metrics::compare(p, q)).collect();
            let mut total = PairCounts::default();
            per_agent.iter().for_each(|c| total += *c);
            between.push(PairChange { from: a.layer, to: b.layer, total, per_agent });
        }
    }
    let repaired = metrics::repaired_damaged(ends);
    PairsOutcome {
        between,
        reversions: metrics::reversions(ends),
        repaired: repaired.map(|r| r.0),
        permanently_damaged: repaired.map(|r| r.1),
        final_pairs: ends.last().map_or(0, |e| e.policies.iter().map(|p| p.len()).sum()),
        ltm_entries: ends.last().map_or(0, |e| e.ltm_entries.iter().sum()),
        origins: OriginCounts::of(policies),
    }
}

/// Per layer, the per-episode score of that layer's subtask over the whole run (the `P_l` of
/// the forgetting metrics).
pub(crate) fn layer_curves(lab: &Lab) -> Vec<Vec<f64>> {
    let curve = lab.curve();
    lab.setup().layers.iter().map(|plan| curve.series(plan.subtask.index()).collect()).collect()
}

impl Outcome {
    /// The outcome of a run (normally a finished one; layers not reached yet are absent).
    pub fn of(lab: &Lab) -> Self {
        let snapshot = lab.snapshot();
        let setup = snapshot.setup;
        let info = snapshot.info;
        let tried = setup.learner().counts_tried_pairs();
        let layers = lab
            .layer_ends()
            .iter()
            .map(|end| {
                let plan = &setup.layers[end.layer];
                LayerOutcome {
                    name: plan.name.clone(),
                    subtask: info.subtasks.get(plan.subtask.index()).map_or("", |s| s.id).to_string(),
                    episodes: end.episodes,
                    scores: ScoreMap::new(info, &end.scores),
                    pairs_tried: tried.then(|| end.tried.iter().map(|t| t.tried).collect()),
                    pairs_of_visited_states: tried.then(|| end.tried.iter().map(|t| t.of_visited_states).collect()),
                }
            })
            .collect();
        let counters = lab.counters();
        Self {
            schema: RUN_SCHEMA.to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            run: super::RunHeader::of(lab),
            options: setup.options.clone(),
            overrides: setup.overrides.clone(),
            layers,
            pairs: pairs_outcome(lab.layer_ends(), snapshot.policies),
            forgetting: ForgettingSummary::of(&metrics::forgetting_series(&layer_curves(lab))),
            agent_steps: counters.agent_steps,
            mutations: counters.decisions.mutations,
            ltm_draws: counters.decisions.ltm_draws,
            continual: continual_of(lab, info),
        }
    }

    /// The text form: one row per layer end and one column per subtask, then pair changes.
    pub(crate) fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let subtasks: Vec<&str> =
            self.layers.first().map_or(Vec::new(), |l| l.scores.0.iter().map(|s| s.subtask.as_str()).collect());
        let _ = writeln!(
            out,
            "{}  seed {}  learner {}  memory {}  profile {}  agent-steps {}",
            crate::text::clean(&self.run.scenario),
            self.run.seed,
            self.run.learner.name(),
            self.run.memory.name(),
            self.run.profile.name(),
            self.agent_steps
        );
        let _ = write!(out, "{:<24} {:>9}", "layer end", "episodes");
        for s in &subtasks {
            let _ = write!(out, " {:>10}", crate::text::clean(s));
        }
        out.push('\n');
        for (i, layer) in self.layers.iter().enumerate() {
            let _ =
                write!(out, "{:<24} {:>9}", format!("{} {}", i + 1, crate::text::clean(&layer.name)), layer.episodes);
            for score in &layer.scores.0 {
                let value = score.value;
                let cell = if score.integral { format!("{value}") } else { format!("{value:.4}") };
                let _ = write!(out, " {cell:>10}");
            }
            out.push('\n');
        }
        out.push('\n');
        let _ = writeln!(out, "{:<24} {:>9} {:>10} {:>10}", "pairs between layer ends", "changed", "kept", "new");
        for change in &self.pairs.between {
            let _ = writeln!(
                out,
                "{:<24} {:>9} {:>10} {:>10}",
                format!("{} -> {}", change.from + 1, change.to + 1),
                change.total.changes,
                change.total.same,
                change.total.new
            );
        }
        let r = &self.pairs.reversions;
        let _ = write!(out, "reversions {}", r.total);
        if let (Some(rep), Some(dam)) = (self.pairs.repaired, self.pairs.permanently_damaged) {
            let _ = write!(out, "  repaired {rep}  permanently damaged {dam}");
        }
        let _ = writeln!(out, "  long-term memory entries {}", self.pairs.ltm_entries);
        let o = &self.pairs.origins;
        let _ = writeln!(
            out,
            "final pairs {}: random {}  mutation {}  long-term memory {}  given {}",
            self.pairs.final_pairs, o.random, o.mutation, o.long_term, o.given
        );
        let f = &self.forgetting;
        let _ = writeln!(
            out,
            "forgetting (mean per episode): PD {:.5}  DFM-Even {:.5}  MFM-Even {:.5}  DFM-50 {:.5}  MFM-50 {:.5}",
            f.pd.mean, f.dfm_even.mean, f.mfm_even.mean, f.dfm_50.mean, f.mfm_50.mean
        );
        out
    }
}

/// What `cll run` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct RunOptions {
    pub(crate) scenario: String,
    pub(crate) overrides: crate::scenario::Overrides,
    pub(crate) format: super::Format,
}

/// `cll run`: the scenario run to its end, its outcome written to `out`.
pub(crate) fn run_command(
    registry: &crate::scenario::Registry,
    options: &RunOptions,
    out: &mut dyn std::io::Write,
) -> crate::error::Result<()> {
    let mut lab = Lab::open(registry, &options.scenario, &options.overrides)?;
    lab.run_to_end();
    let outcome = Outcome::of(&lab);
    let text = match options.format {
        super::Format::Text => crate::text::printable(&outcome.to_text()),
        super::Format::Json => crate::fsio::pretty_json(&outcome)?,
    };
    crate::fsio::write_out(out, &text)
}
