//! Profiles: named sets of defaults for the options where the paper's description and the
//! reference simulator differ (REFERENCE-SIM §15). Every option can also be set on its own.
//! The learners' options are listed here; a domain adds its own ([`DomainOption`], from its
//! spec), and the options in force list those of every domain the scenario was read with.

use std::collections::BTreeMap;

use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize};

use crate::learners::{ExploitTest, QUpdate};

/// A profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Profile {
    /// The learners as the paper describes them.
    #[default]
    #[serde(rename = "paper")]
    Paper,
    /// The reference simulator as shipped (2014 build), quirks included.
    #[serde(rename = "compat-2014")]
    Compat2014,
}

crate::named!(Profile, "profile", Profile::Paper => "paper", Profile::Compat2014 => "compat-2014");

/// How subtasks other than the layer's are measured with Q-learning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Evaluation {
    /// Greedy, with the table frozen.
    Frozen,
    /// Greedy, on a throw-away copy that keeps learning during the episode (the reference).
    Learning,
}

/// What CLL does with Q-learning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum QCll {
    /// Average Q-values from long-term memory before the final layer, and explore from it.
    AverageAndSample,
    /// Average only (the reference: its long-term-memory sampling is unreachable).
    AverageOnly,
}

/// How pairs of Q-learning policies are read for pair statistics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum PairStats {
    /// The arg-max set of the stored values.
    Raw,
    /// The arg-max set after one greedy-visit update of the row (the reference's reading).
    UpdatedRow,
}

/// The learners' options, by their names in a scenario's `options`.
pub(crate) const LEARNER_OPTIONS: [&str; 5] = ["exploit_test", "q_update", "evaluation", "q_cll", "pair_stats"];

/// An option a domain adds to a scenario's `options`: its name, its values, and its default
/// under each profile.
#[derive(Clone, Copy, Debug)]
pub struct DomainOption {
    pub name: &'static str,
    /// Every value, the first the one written when a profile gives none.
    pub values: &'static [&'static str],
    pub default: fn(Profile) -> &'static str,
    /// Written before the learners' options in the options in force (where records have always
    /// had it), else after them.
    pub leads: bool,
}

/// The names of the options among `domain` written before the learners'.
pub(crate) fn leading(domain: &[DomainOption]) -> Vec<&'static str> {
    domain.iter().filter(|o| o.leads).map(|o| o.name).collect()
}

/// Options as a scenario writes them: any left out come from the profile.
#[derive(Clone, Debug, Default, Deserialize)]
pub struct OptionChoices {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploit_test: Option<ExploitTest>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) q_update: Option<QUpdate>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) evaluation: Option<Evaluation>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) q_cll: Option<QCll>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) pair_stats: Option<PairStats>,
    /// The domains' own options by name, and any unknown field: validation checks them against
    /// the domains' [`DomainOption`]s.
    #[serde(flatten)]
    pub(crate) domain: BTreeMap<String, serde_json::Value>,
    /// The domain options written before the learners' ([`DomainOption::leads`]), known once
    /// the scenario is validated: a scenario's hash is of this order, as it always was.
    #[serde(skip)]
    pub(crate) leading: Vec<&'static str>,
}

impl OptionChoices {
    /// The choices as validation leaves them, against the domains' options `domain`: a null
    /// is an option left out (as it is among the learners'), and the leading ones are known.
    pub(crate) fn settle(&mut self, domain: &[DomainOption]) {
        self.domain.retain(|_, value| !value.is_null());
        self.leading = leading(domain);
    }
}

impl PartialEq for OptionChoices {
    fn eq(&self, other: &Self) -> bool {
        // The written order is not a choice.
        (self.exploit_test, self.q_update, self.evaluation, self.q_cll, self.pair_stats, &self.domain)
            == (other.exploit_test, other.q_update, other.evaluation, other.q_cll, other.pair_stats, &other.domain)
    }
}

impl Serialize for OptionChoices {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        fn chosen<M: SerializeMap, T: Serialize>(map: &mut M, name: &str, value: &Option<T>) -> Result<(), M::Error> {
            value.as_ref().map_or(Ok(()), |v| map.serialize_entry(name, v))
        }
        around_domain(serializer, &self.leading, &self.domain, |map| {
            chosen(map, "exploit_test", &self.exploit_test)?;
            chosen(map, "q_update", &self.q_update)?;
            chosen(map, "evaluation", &self.evaluation)?;
            chosen(map, "q_cll", &self.q_cll)?;
            chosen(map, "pair_stats", &self.pair_stats)
        })
    }
}

/// Options as one map: the leading domain options, the learners' (written by `learners`), then
/// the other domain options.
fn around_domain<S: serde::Serializer, V: Serialize>(
    serializer: S,
    leading: &[&str],
    domain: &BTreeMap<String, V>,
    learners: impl FnOnce(&mut S::SerializeMap) -> Result<(), S::Error>,
) -> Result<S::Ok, S::Error> {
    let mut map = serializer.serialize_map(None)?;
    let leads = |name: &String| leading.contains(&name.as_str());
    for (name, value) in domain.iter().filter(|(name, _)| leads(name)) {
        map.serialize_entry(name, value)?;
    }
    learners(&mut map)?;
    for (name, value) in domain.iter().filter(|(name, _)| !leads(name)) {
        map.serialize_entry(name, value)?;
    }
    map.end()
}

/// Options in force for a run.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct Options {
    pub exploit_test: ExploitTest,
    pub q_update: QUpdate,
    pub(crate) evaluation: Evaluation,
    pub(crate) q_cll: QCll,
    pub(crate) pair_stats: PairStats,
    /// The domains' own options by name (a record lacks those added after it was written).
    #[serde(flatten)]
    pub domain: BTreeMap<String, String>,
    /// The domain options written before the learners' ([`DomainOption::leads`]).
    #[serde(skip)]
    leading: Vec<&'static str>,
}

impl Serialize for Options {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        around_domain(serializer, &self.leading, &self.domain, |map| {
            map.serialize_entry("exploit_test", &self.exploit_test)?;
            map.serialize_entry("q_update", &self.q_update)?;
            map.serialize_entry("evaluation", &self.evaluation)?;
            map.serialize_entry("q_cll", &self.q_cll)?;
            map.serialize_entry("pair_stats", &self.pair_stats)
        })
    }
}

impl Options {
    /// The defaults of a profile, for the domains' options `domain`.
    pub fn of(profile: Profile, domain: &[DomainOption]) -> Self {
        let leading = leading(domain);
        let domain = domain.iter().map(|o| (o.name.to_string(), (o.default)(profile).to_string())).collect();
        match profile {
            Profile::Paper => Self {
                exploit_test: ExploitTest::Fair,
                q_update: QUpdate::OneStep,
                evaluation: Evaluation::Frozen,
                q_cll: QCll::AverageAndSample,
                pair_stats: PairStats::Raw,
                domain,
                leading,
            },
            Profile::Compat2014 => Self {
                exploit_test: ExploitTest::IntegerCoin,
                q_update: QUpdate::AllActions,
                evaluation: Evaluation::Learning,
                q_cll: QCll::AverageOnly,
                pair_stats: PairStats::UpdatedRow,
                domain,
                leading,
            },
        }
    }

    /// The profile's defaults with a scenario's own choices on top (choices validated against
    /// `domain`).
    pub(crate) fn resolve(profile: Profile, choices: &OptionChoices, domain: &[DomainOption]) -> Self {
        let mut d = Self::of(profile, domain);
        for (name, value) in &mut d.domain {
            if let Some(chosen) = choices.domain.get(name).and_then(|v| v.as_str()) {
                *value = chosen.to_string();
            }
        }
        Self {
            exploit_test: choices.exploit_test.unwrap_or(d.exploit_test),
            q_update: choices.q_update.unwrap_or(d.q_update),
            evaluation: choices.evaluation.unwrap_or(d.evaluation),
            q_cll: choices.q_cll.unwrap_or(d.q_cll),
            pair_stats: choices.pair_stats.unwrap_or(d.pair_stats),
            domain: d.domain,
            leading: d.leading,
        }
    }

    /// The value of a domain's option `name`, read as its own type (a fieldless enum serde
    /// reads by name); its default where the option is unknown or the value does not read.
    pub fn domain_option<T: serde::de::DeserializeOwned + Default>(&self, name: &str) -> T {
        self.domain
            .get(name)
            .and_then(|v| serde_json::from_value(serde_json::Value::String(v.clone())).ok())
            .unwrap_or_default()
    }
}
