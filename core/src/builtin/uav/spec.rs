//! The UAV world as scenarios name it: `"domain": {"uav": {...}}`, with its checks, its options,
//! its `initial_policy` and its import of the reference simulator's configs.

use super::config::{MAX_TIME_STEPS, UavConfig, compile_policy, uav_problems};
use super::features::{ACTION_IDS, FEATURE_IDS, action_by_name};
use super::{TaskKind, Uav};
use crate::error::InputError;
use crate::ids::ActionId;
use crate::limits::Limits;
use crate::scenario::{
    Builtin, Cost, DomainConfig, DomainOption, Imported, PolicyRule, Profile, Registry, SetupCost, Spec,
    ValidScenario, scenario_files, validate_in,
};

/// Converts the XML text of one of the reference simulator's configs; `file` names it in errors
/// and gives the scenario its name.
pub fn import_xml(text: &str, file: &str) -> Result<Imported, InputError> {
    let (scenario, notes) = super::import::convert_xml(text, file)?;
    let scenario = scenario.map_domain(|config| DomainConfig::new(UavDomainSpec, config));
    validate_in(scenario.clone(), file, &Registry::empty().with(UavDomainSpec), &Limits::default())?;
    Ok(Imported { scenario, notes })
}

/// Reads and converts the config at `path`.
fn import_file(path: &str) -> Result<Imported, InputError> {
    let text = crate::fsio::read_text(std::path::Path::new(path), crate::fsio::Kind::Xml)?;
    import_xml(&text, path)
}

/// The UAV world.
#[derive(Clone, Copy, Debug, Default)]
pub struct UavDomainSpec;

impl Spec for UavDomainSpec {
    const KIND: &'static str = "uav";
    type Config = UavConfig;
    type Domain = Uav;

    fn builtins(&self) -> Vec<Builtin> {
        scenario_files!["../../../../scenarios/": "uav-paper", "uav-quick", "uav-mono"]
    }

    fn problems(&self, config: &UavConfig, fail: &mut dyn FnMut(String, String)) {
        uav_problems(&mut |path, message| fail(path, message), config);
    }

    fn takes_initial_policy(&self) -> bool {
        true
    }

    fn policy_problems(&self, rules: &[PolicyRule], fail: &mut dyn FnMut(String, String)) {
        for (i, rule) in rules.iter().enumerate() {
            for (j, feature) in rule.when.iter().enumerate() {
                if !FEATURE_IDS.contains(&feature.strip_prefix('!').unwrap_or(feature)) {
                    fail(
                        format!("initial_policy[{i}].when[{j}]"),
                        format!(
                            "unknown feature {feature:?}; allowed: {} (each may start with one !)",
                            FEATURE_IDS.join(", ")
                        ),
                    );
                }
            }
            if action_by_name(&rule.action).is_none() {
                fail(
                    format!("initial_policy[{i}].action"),
                    format!("unknown action {:?}; allowed: {}", rule.action, ACTION_IDS.join(", ")),
                );
            }
        }
    }

    fn subtask_ids(&self, config: &UavConfig) -> Vec<&'static str> {
        config.tasks.defined().into_iter().map(|(id, _)| id).collect()
    }

    fn score_max(&self, config: &UavConfig, subtask: &str) -> Option<f64> {
        let kind = TaskKind::ALL.into_iter().find(|k| k.id() == subtask)?;
        let task = config.tasks.defined().into_iter().find(|(id, _)| *id == subtask)?.1;
        (1..=MAX_TIME_STEPS).contains(&task.time_steps).then(|| kind.score_max(task.time_steps as usize))
    }

    fn cost(&self, config: &UavConfig) -> Cost {
        let tasks = config.tasks.defined();
        let steps = tasks.iter().map(|(_, t)| u64::from(t.time_steps)).max().unwrap_or(0);
        Cost {
            agents: tasks.first().map_or(0, |(_, t)| t.uavs.len() as u64),
            steps,
            setup: Some(SetupCost {
                cells: u64::from(config.width) * u64::from(config.height),
                depots: config.depots.len() as u64,
                field: "domain.uav.depots",
            }),
        }
    }

    fn lists(&self) -> (&'static [&'static str], &'static [&'static str]) {
        (&["depots", "uavs"], &[])
    }

    fn options(&self) -> Vec<DomainOption> {
        vec![
            DomainOption { name: "scan", values: &["reference", "ring"], default: |_| "reference", leads: true },
            DomainOption {
                name: "uav_identity",
                values: &["distinct", "first_character"],
                default: |profile| match profile {
                    Profile::Paper => "distinct",
                    Profile::Compat2014 => "first_character",
                },
                leads: false,
            },
        ]
    }

    fn domain(&self, config: &UavConfig, scenario: &ValidScenario) -> Uav {
        let options = scenario.options();
        Uav::new(config.spec(options.domain_option("scan"), options.domain_option("uav_identity")))
    }

    fn initial_policy(&self, _config: &UavConfig, scenario: &ValidScenario) -> Option<Vec<Option<ActionId>>> {
        scenario.initial_policy.as_deref().map(compile_policy)
    }

    fn import(&self, path: &str) -> Option<Result<Imported, InputError>> {
        Some(import_file(path))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ScanRule, UavIdentity};
    use super::*;

    #[test]
    fn every_value_of_the_options_reads_as_its_rule_and_the_defaults_are_values() {
        for option in UavDomainSpec.options() {
            for profile in [Profile::Paper, Profile::Compat2014] {
                assert!(option.values.contains(&(option.default)(profile)), "{} under {profile:?}", option.name);
            }
            for value in option.values {
                let value = serde_json::Value::String(value.to_string());
                let reads = match option.name {
                    "scan" => serde_json::from_value::<ScanRule>(value).is_ok(),
                    "uav_identity" => serde_json::from_value::<UavIdentity>(value).is_ok(),
                    other => panic!("an option no rule reads: {other}"),
                };
                assert!(reads, "{} does not read a value it lists", option.name);
            }
        }
    }
}
