//! A domain as scenarios see it: its kind (the key of `"domain": {"KIND": {...}}`), its config
//! read strictly from that value, the checks of the config, its subtasks and best scores, what
//! a run of it may cost, the built-in scenarios it brings, and how a run of it starts.
//!
//! A domain implements [`Spec`], with its own config type; the lab holds it as a
//! [`DomainSpec`] (object-safe, implemented for every `Spec`), in a [`Registry`].
//!
//! The spec, the registry of specs (`registry`), the validated scenario that carries its
//! registry to be read again with settings (`validate`, `set`) refer to each other, so they are
//! one module: a spec starts a run of a `ValidScenario`, which keeps the `Registry` of specs it
//! was read with.

mod registry;
mod set;
mod validate;

pub use registry::Registry;
pub use set::Setting;
pub use validate::{MAX_EPISODES, MAX_LAYERS, ValidScenario, validate_in};

use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

use serde::Serialize;
use serde::de::DeserializeOwned;

use super::builtin::Builtin;
use super::profile::DomainOption;
use super::{PolicyRule, Scenario, read};
use crate::domains::Domain;
use crate::error::InputError;
use crate::ids::ActionId;

/// The sizes a run's cost is estimated from (docs/limits.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cost {
    /// Agents that decide at every time step.
    pub agents: u64,
    /// Time steps of the longest episode.
    pub steps: u64,
    /// What is set up before the first episode: cells times depots, named by its field.
    pub setup: Option<SetupCost>,
}

/// Work done once per run, before the first episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SetupCost {
    pub(crate) cells: u64,
    pub(crate) depots: u64,
    /// The field errors name (`domain.uav.depots`).
    pub(crate) field: &'static str,
}

/// A domain, as its author writes it: the typed side.
pub trait Spec: Send + Sync + 'static {
    /// The key scenarios name the domain by.
    const KIND: &'static str;
    /// The domain's part of a scenario, read with `serde` (unknown fields should be refused).
    type Config: Serialize + DeserializeOwned + Clone + Debug + PartialEq + Send + Sync + 'static;
    /// The world the engine runs.
    type Domain: Domain + Debug;

    /// The built-in scenarios the domain brings, in the order `cll scenarios` lists them.
    fn builtins(&self) -> Vec<Builtin> {
        Vec::new()
    }

    /// Every problem of the config, each with its field path (`domain.KIND.FIELD`).
    fn problems(&self, config: &Self::Config, fail: &mut dyn FnMut(String, String));

    /// The fields of its config whose values are lists, by name: of records (each an object)
    /// and of plain values. Any other list in a scenario is refused, as serde would read a
    /// record from a list by position.
    fn lists(&self) -> (&'static [&'static str], &'static [&'static str]) {
        (&[], &[])
    }

    /// The options the domain adds to a scenario's `options`, with their defaults under each
    /// profile.
    fn options(&self) -> Vec<DomainOption> {
        Vec::new()
    }

    /// Whether a scenario's `initial_policy` applies to the domain.
    fn takes_initial_policy(&self) -> bool {
        false
    }

    /// Every problem of a scenario's `initial_policy` rules (the names of its features and
    /// actions), each with its field path (`initial_policy[I].FIELD`).
    fn policy_problems(&self, _rules: &[PolicyRule], _fail: &mut dyn FnMut(String, String)) {}

    /// The subtasks the config defines, in the domain's order.
    fn subtask_ids(&self, config: &Self::Config) -> Vec<&'static str>;

    /// The best score `subtask` allows; `None` where the config's sizes are invalid (their own
    /// problems say so).
    fn score_max(&self, config: &Self::Config, subtask: &str) -> Option<f64>;

    /// The sizes a run's cost is estimated from.
    fn cost(&self, config: &Self::Config) -> Cost;

    /// The world of a validated scenario.
    fn domain(&self, config: &Self::Config, scenario: &ValidScenario) -> Self::Domain;

    /// Per state, the action every agent starts from, if the scenario gives one.
    fn initial_policy(&self, _config: &Self::Config, _scenario: &ValidScenario) -> Option<Vec<Option<ActionId>>> {
        None
    }

    /// A file of another program (`cll scenarios import FILE`) as a scenario of this domain;
    /// `None`: the domain reads no such file.
    fn import(&self, _path: &str) -> Option<Result<Imported, InputError>> {
        None
    }
}

/// A file of another program converted: the scenario, and plain sentences on what was left out
/// or assumed.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    pub scenario: Scenario,
    pub notes: Vec<String>,
}

/// A domain as the lab holds it: [`Spec`] with its types erased. Every `Spec` is one (this
/// side here; starting a run, [`DomainSpec::launch`], where the engine is).
pub trait DomainRules: Send + Sync {
    fn kind(&self) -> &'static str;
    fn builtins(&self) -> Vec<Builtin>;
    /// Reads scenario text whose domain is this one; `file` names it in errors.
    fn read_text(&self, text: &str, file: &str) -> Result<Scenario<Arc<dyn ConfigValue>>, InputError>;
    /// Reads parsed scenario JSON whose domain is this one (a file with settings written in).
    fn read_value(&self, value: serde_json::Value, file: &str) -> Result<Scenario<Arc<dyn ConfigValue>>, InputError>;
    fn problems(&self, config: &dyn ConfigValue, fail: &mut dyn FnMut(String, String));
    fn lists(&self) -> (&'static [&'static str], &'static [&'static str]);
    fn options(&self) -> Vec<DomainOption>;
    fn takes_initial_policy(&self) -> bool;
    fn policy_problems(&self, rules: &[PolicyRule], fail: &mut dyn FnMut(String, String));
    fn import(&self, path: &str) -> Option<Result<Imported, InputError>>;
    fn subtask_ids(&self, config: &dyn ConfigValue) -> Vec<&'static str>;
    fn score_max(&self, config: &dyn ConfigValue, subtask: &str) -> Option<f64>;
    fn cost(&self, config: &dyn ConfigValue) -> Cost;
}

/// A domain as the lab holds it, able to start a run.
pub trait DomainSpec: DomainRules {
    /// A run of `scenario` at its start: an `engine::Run` in a box (the engine is a layer up,
    /// `engine::launch` opens the box).
    fn launch(&self, scenario: ValidScenario) -> Box<dyn Any + Send>;
}

impl<S: Spec> read::Kind for S {
    const KIND: &'static str = <S as Spec>::KIND;
    type Config = <S as Spec>::Config;
}

impl<S: Spec> DomainRules for S {
    fn kind(&self) -> &'static str {
        <S as Spec>::KIND
    }

    fn builtins(&self) -> Vec<Builtin> {
        Spec::builtins(self)
    }

    fn read_text(&self, text: &str, file: &str) -> Result<Scenario<Arc<dyn ConfigValue>>, InputError> {
        read::from_text_as::<S>(text, file).map(|s| s.map_domain(|d| Arc::new(d.0) as Arc<dyn ConfigValue>))
    }

    fn read_value(&self, value: serde_json::Value, file: &str) -> Result<Scenario<Arc<dyn ConfigValue>>, InputError> {
        read::from_value_as::<S>(value, file).map(|s| s.map_domain(|d| Arc::new(d.0) as Arc<dyn ConfigValue>))
    }

    fn problems(&self, config: &dyn ConfigValue, fail: &mut dyn FnMut(String, String)) {
        if let Some(config) = config_of::<S>(config) {
            Spec::problems(self, config, fail);
        }
    }

    fn lists(&self) -> (&'static [&'static str], &'static [&'static str]) {
        Spec::lists(self)
    }

    fn options(&self) -> Vec<DomainOption> {
        Spec::options(self)
    }

    fn takes_initial_policy(&self) -> bool {
        Spec::takes_initial_policy(self)
    }

    fn policy_problems(&self, rules: &[PolicyRule], fail: &mut dyn FnMut(String, String)) {
        Spec::policy_problems(self, rules, fail);
    }

    fn import(&self, path: &str) -> Option<Result<Imported, InputError>> {
        Spec::import(self, path)
    }

    fn subtask_ids(&self, config: &dyn ConfigValue) -> Vec<&'static str> {
        config_of::<S>(config).map_or_else(Vec::new, |c| Spec::subtask_ids(self, c))
    }

    fn score_max(&self, config: &dyn ConfigValue, subtask: &str) -> Option<f64> {
        Spec::score_max(self, config_of::<S>(config)?, subtask)
    }

    fn cost(&self, config: &dyn ConfigValue) -> Cost {
        config_of::<S>(config).map_or_else(Cost::default, |c| Spec::cost(self, c))
    }
}

/// The world and its size: a domain's own config, with the domain it belongs to. Written as
/// `{"KIND": CONFIG}`, the config as its own type writes it.
#[derive(Clone)]
pub struct DomainConfig {
    spec: Arc<dyn DomainSpec>,
    config: Arc<dyn ConfigValue>,
}

impl DomainConfig {
    /// `config` of the domain `spec`.
    pub fn new<S: Spec + DomainSpec>(spec: S, config: S::Config) -> Self {
        Self { spec: Arc::new(spec), config: Arc::new(config) }
    }

    /// A config already erased, with its domain.
    pub(crate) fn of(spec: Arc<dyn DomainSpec>, config: Arc<dyn ConfigValue>) -> Self {
        Self { spec, config }
    }

    /// The key the scenario names the domain by.
    pub fn kind(&self) -> &'static str {
        self.spec.kind()
    }

    pub(crate) fn spec(&self) -> &Arc<dyn DomainSpec> {
        &self.spec
    }

    pub(crate) fn config(&self) -> &dyn ConfigValue {
        &*self.config
    }

    /// The config as its own type, if it is one.
    pub fn get<C: 'static>(&self) -> Option<&C> {
        self.config.as_any().downcast_ref::<C>()
    }
}

impl PartialEq for DomainConfig {
    fn eq(&self, other: &Self) -> bool {
        self.kind() == other.kind() && self.config.same_as(&*other.config)
    }
}

impl std::fmt::Debug for DomainConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple(self.kind()).field(&self.config).finish()
    }
}

impl Serialize for DomainConfig {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(1))?;
        map.serialize_entry(self.kind(), &*self.config)?;
        map.end()
    }
}

/// A domain's config with its type erased: compared, printed and written as JSON as itself.
pub trait ConfigValue: Any + Debug + Send + Sync + erased_serde::Serialize {
    fn as_any(&self) -> &dyn Any;
    fn same_as(&self, other: &dyn ConfigValue) -> bool;
}

impl<T: Serialize + Debug + PartialEq + Send + Sync + 'static> ConfigValue for T {
    fn as_any(&self) -> &dyn Any {
        self
    }

    fn same_as(&self, other: &dyn ConfigValue) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
}

erased_serde::serialize_trait_object!(ConfigValue);

/// The config of `S` inside an erased one.
pub(crate) fn config_of<S: Spec>(config: &dyn ConfigValue) -> Option<&S::Config> {
    config.as_any().downcast_ref::<S::Config>()
}
