//! Scenario files: what to learn, with which learner and memory, layer by layer.
//!
//! Files are JSON, read strictly (unknown fields are errors) and validated as a whole, so a
//! user sees every problem of a file at once. The format is documented in `docs/scenarios.md`.

mod builtin;
mod load;
pub(crate) mod profile;
mod read;
pub mod spec;

use serde::{Deserialize, Serialize};

use crate::learners::MutationDraw;

pub use crate::learners::LearnerKind;
pub use builtin::Builtin;
pub(crate) use builtin::scenario_files;
pub use profile::{DomainOption, OptionChoices, Options, Profile};
pub use spec::{
    ConfigValue, Cost, DomainConfig, DomainRules, DomainSpec, Imported, MAX_EPISODES, MAX_LAYERS, Registry, Setting,
    SetupCost, Spec, ValidScenario, validate_in,
};

/// Standard layered learning, or complementary layered learning with a long-term memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MemoryKind {
    Ll,
    Cll,
}

crate::named!(MemoryKind, "memory", MemoryKind::Ll => "ll", MemoryKind::Cll => "cll");

/// A scenario as written in its file. `D` is its domain's part: a [`DomainConfig`] once read,
/// one domain's own config type while it is being read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario<D = DomainConfig> {
    /// Short name shown in the lab and recorded in outputs.
    pub name: String,
    /// One line on what the scenario shows.
    #[serde(default)]
    pub description: String,
    /// The seed used when the command line gives none.
    pub seed: u64,
    pub domain: D,
    pub learner: LearnerKind,
    pub memory: MemoryKind,
    /// Which defaults the options take: the paper's learners or the reference simulator's.
    #[serde(default)]
    pub profile: Profile,
    /// Options set one by one, over the profile's defaults.
    #[serde(default, skip_serializing_if = "is_default")]
    pub options: OptionChoices,
    /// Probability that CLL takes a final-layer change from long-term memory (T in the paper).
    #[serde(default = "default_ltm_probability")]
    pub ltm_probability: f64,
    /// Settings of the (1+1) EA.
    #[serde(default)]
    pub ea: EaConfig,
    /// Settings of Q-learning.
    #[serde(default)]
    pub q: QConfig,
    /// Rules that fill every agent's working memory before the first layer (in a domain whose
    /// spec takes them, [`Spec::takes_initial_policy`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_policy: Option<Vec<PolicyRule>>,
    /// The layers in training order.
    pub layers: Vec<LayerConfig>,
}

/// A hand-written rule: in every state where all `when` features hold (`!name` for one that must
/// not), take `action`. The first matching rule wins; the domain's spec names the features and
/// actions ([`Spec::policy_problems`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyRule {
    #[serde(default)]
    pub when: Vec<String>,
    pub action: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EaConfig {
    /// Probability that a state's pair mutates when first met in a generation.
    #[serde(default = "default_mutation_rate")]
    pub mutation_rate: f64,
    /// How a mutation redraws the action.
    #[serde(default)]
    pub(crate) mutation_draw: MutationDraw,
    /// Accept an offspring that only ties its parent.
    #[serde(default)]
    pub accept_ties: bool,
}

impl Default for EaConfig {
    fn default() -> Self {
        Self { mutation_rate: default_mutation_rate(), mutation_draw: MutationDraw::Any, accept_ties: false }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QConfig {
    /// Learning rate α.
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    /// Discount factor γ.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
}

impl Default for QConfig {
    fn default() -> Self {
        Self { alpha: default_alpha(), gamma: default_gamma() }
    }
}

fn default_alpha() -> f64 {
    0.2
}

fn default_gamma() -> f64 {
    0.1
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// One layer of the schedule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerConfig {
    pub name: String,
    /// Id of the subtask the layer trains on.
    pub subtask: String,
    /// Episode budget (EA generations or Q-learning episodes).
    pub episodes: u64,
    /// Stop the layer early once its subtask's recorded score reaches this value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub halt_at: Option<f64>,
    /// This layer's EA mutation rate, instead of `ea.mutation_rate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mutation_rate: Option<f64>,
    /// Q-learning's exploitation parameter for the whole layer; absent: it rises from 0 to 1
    /// over the layer (k / G), and the layer's last episode is fully greedy either way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<f64>,
}

fn default_ltm_probability() -> f64 {
    0.75
}

fn default_mutation_rate() -> f64 {
    0.25
}

/// Choices that replace the scenario's own (from the command line, a lesson or a replay
/// script). Built with the methods below, so every driver states them the same way; recorded
/// with every result (only the choices made).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Overrides {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learner: Option<LearnerKind>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory: Option<MemoryKind>,
    /// Replaces every layer's episode budget.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub episodes: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<Profile>,
    /// Fields set by their JSON path (`--set PATH=VALUE`), in order, after the choices above.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub set: Vec<Setting>,
    /// What a run may cost ([`crate::limits::DEFAULT`] when `None`): the command's, kept by the
    /// [`ValidScenario`] and never written with the choices.
    #[serde(skip)]
    pub limits: Option<crate::limits::Limits>,
}

/// A scenario as a user asks for it: a built-in name or a path, and the choices that replace
/// its own. Lesson files write it as one object (`{"scenario": "lotz-8", "seed": 1}`).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(from = "RequestFields")]
pub struct Request {
    pub source: String,
    pub overrides: Overrides,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RequestFields {
    scenario: String,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    learner: Option<LearnerKind>,
    #[serde(default)]
    memory: Option<MemoryKind>,
    #[serde(default)]
    profile: Option<Profile>,
    #[serde(default)]
    episodes: Option<u64>,
    #[serde(default)]
    set: Vec<Setting>,
}

impl From<RequestFields> for Request {
    fn from(f: RequestFields) -> Self {
        let overrides = Overrides::default()
            .seed(f.seed)
            .learner(f.learner)
            .memory(f.memory)
            .profile(f.profile)
            .episodes(f.episodes)
            .set(f.set);
        Self { source: f.scenario, overrides }
    }
}

impl Overrides {
    /// These choices with `later`'s on top.
    pub fn then(&self, later: &Overrides) -> Overrides {
        Overrides {
            seed: later.seed.or(self.seed),
            learner: later.learner.or(self.learner),
            memory: later.memory.or(self.memory),
            episodes: later.episodes.or(self.episodes),
            profile: later.profile.or(self.profile),
            set: self.set.iter().chain(&later.set).cloned().collect(),
            limits: later.limits.or(self.limits),
        }
    }

    pub fn limits(mut self, limits: impl Into<Option<crate::limits::Limits>>) -> Self {
        self.limits = limits.into();
        self
    }

    /// These choices under other limits: those that change a scenario, without what it may cost.
    pub fn choices(&self) -> Overrides {
        self.clone().limits(None)
    }

    pub fn set(mut self, settings: Vec<Setting>) -> Self {
        self.set = settings;
        self
    }

    pub fn seed(mut self, seed: impl Into<Option<u64>>) -> Self {
        self.seed = seed.into();
        self
    }

    pub fn learner(mut self, learner: impl Into<Option<LearnerKind>>) -> Self {
        self.learner = learner.into();
        self
    }

    pub fn memory(mut self, memory: impl Into<Option<MemoryKind>>) -> Self {
        self.memory = memory.into();
        self
    }

    pub fn episodes(mut self, episodes: impl Into<Option<u64>>) -> Self {
        self.episodes = episodes.into();
        self
    }

    pub fn profile(mut self, profile: impl Into<Option<Profile>>) -> Self {
        self.profile = profile.into();
        self
    }
}

impl<D> Scenario<D> {
    /// The same scenario with its domain's part turned into another form.
    pub(crate) fn map_domain<E>(self, f: impl FnOnce(D) -> E) -> Scenario<E> {
        Scenario {
            name: self.name,
            description: self.description,
            seed: self.seed,
            domain: f(self.domain),
            learner: self.learner,
            memory: self.memory,
            profile: self.profile,
            options: self.options,
            ltm_probability: self.ltm_probability,
            ea: self.ea,
            q: self.q,
            initial_policy: self.initial_policy,
            layers: self.layers,
        }
    }
}

impl Scenario {
    /// The scenario with the command line's choices applied.
    pub fn with_overrides(mut self, overrides: &Overrides) -> Self {
        if let Some(seed) = overrides.seed {
            self.seed = seed;
        }
        if let Some(learner) = overrides.learner {
            self.learner = learner;
        }
        if let Some(memory) = overrides.memory {
            self.memory = memory;
        }
        if let Some(profile) = overrides.profile {
            self.profile = profile;
        }
        if let Some(episodes) = overrides.episodes {
            for layer in &mut self.layers {
                layer.episodes = episodes;
            }
        }
        self
    }

    /// Hex SHA-256 of the scenario's canonical JSON with the seed left out: identifies the
    /// setup of a result (runs of one batch share it; the seed is recorded beside it). `-0` is
    /// written `0`: the two are one number to every rule, so one scenario.
    pub fn hash(&self) -> String {
        use serde::Serialize;
        use sha2::{Digest, Sha256};
        let unseeded = Self { seed: 0, ..self.clone() };
        let mut canonical = Vec::new();
        if unseeded.serialize(&mut serde_json::Serializer::with_formatter(&mut canonical, Canonical)).is_err() {
            canonical.clear();
        }
        Sha256::digest(&canonical).iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Compact JSON with negative zero written as zero.
struct Canonical;

impl serde_json::ser::Formatter for Canonical {
    fn write_f64<W: ?Sized + std::io::Write>(&mut self, writer: &mut W, value: f64) -> std::io::Result<()> {
        serde_json::ser::CompactFormatter.write_f64(writer, if value == 0.0 { 0.0 } else { value })
    }

    fn write_f32<W: ?Sized + std::io::Write>(&mut self, writer: &mut W, value: f32) -> std::io::Result<()> {
        serde_json::ser::CompactFormatter.write_f32(writer, if value == 0.0 { 0.0 } else { value })
    }
}
