//! Opening scenarios with the built-in domains ([`Registry::builtin`]), for code that knows no
//! other: the lessons, the lab's own checks and benchmarks, tests.

use crate::error::InputError;
use crate::limits::Limits;
use crate::scenario::{Builtin, Overrides, Registry, Request, Scenario, ValidScenario, validate_in};

impl Request {
    /// Opens the scenario with the built-in domains ([`open`]).
    pub fn open(&self) -> Result<ValidScenario, InputError> {
        open(&self.source, &self.overrides)
    }
}

/// Checks `scenario` under the default limits, read with the built-in domains and its own;
/// `file` names it in errors (and is its source).
pub fn validate(scenario: Scenario, file: &str) -> Result<ValidScenario, InputError> {
    let registry = Registry::builtin().with_spec(scenario.domain.spec().clone());
    validate_in(scenario, file, &registry, &Limits::default())
}

/// How outputs and messages name a scenario of the built-in domains: `builtin:NAME` for a
/// built-in, else the path ([`Registry::label_of`]).
pub fn label_of(source: &str) -> String {
    Registry::builtin().label_of(source)
}

/// The built-in scenario of that name, among the built-in domains'.
pub fn builtin(name: &str) -> Option<Builtin> {
    Registry::builtin().scenario(name)
}

/// [`Registry::open`] of the built-in domains.
pub fn open(source: &str, overrides: &Overrides) -> Result<ValidScenario, InputError> {
    Registry::builtin().open(source, overrides)
}

/// [`Registry::load`] of the built-in domains.
pub fn load(source: &str) -> Result<ValidScenario, InputError> {
    Registry::builtin().load(source)
}

/// [`Registry::load_within`] of the built-in domains.
pub fn load_within(source: &str, limits: &Limits) -> Result<ValidScenario, InputError> {
    Registry::builtin().load_within(source, limits)
}

/// [`Registry::listing`] of the built-in domains.
pub fn listing() -> String {
    Registry::builtin().listing()
}

/// [`Registry::parse`] of the built-in domains.
pub fn parse(text: &str, file: &str) -> Result<ValidScenario, InputError> {
    Registry::builtin().parse(text, file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limits_travel_with_the_choices_and_stay_with_the_scenario() {
        let long = Overrides::default().episodes(1_000_000_000);
        let refused = open("uav-quick", &long).unwrap_err().to_string();
        assert!(refused.contains("--max-agent-steps raises it"), "{refused}");
        let raised = Limits { curve_bytes: u64::MAX, agent_steps: u64::MAX, ..Limits::default() };
        let valid = open("uav-quick", &long.clone().limits(raised)).unwrap();
        assert_eq!(*valid.limits(), raised);
        // What a run records of its choices leaves the limits out.
        assert_eq!(valid.overrides().limits, None);
        assert_eq!(*valid.clone().with_overrides(&Overrides::default().seed(3)).unwrap().limits(), raised);
        let lowered = Limits { agent_steps: 1000, ..Limits::default() };
        let refused = open("uav-quick", &Overrides::default().limits(lowered)).unwrap_err().to_string();
        assert!(refused.contains("over the limit of 1000"), "{refused}");
        assert_eq!(*load("uav-quick").unwrap().limits(), Limits::default());
    }
}
