//! Where a domain's spec meets the engine: every [`Spec`] starts its runs here, as an
//! `Engine` of its own domain type behind [`Run`].

use super::{Engine, Run, Setup};
use crate::error::{Error, Result};
use crate::scenario::{DomainSpec, Spec, ValidScenario, spec};

impl<S: Spec> DomainSpec for S {
    fn launch(&self, scenario: ValidScenario) -> Box<dyn std::any::Any + Send> {
        let run: Box<dyn Run> = match spec::config_of::<S>(scenario.domain.config()) {
            Some(config) => {
                let domain = self.domain(config, &scenario);
                let initial = self.initial_policy(config, &scenario);
                Box::new(Engine::new(domain, Setup::new(scenario), initial))
            }
            None => return Box::new(()),
        };
        Box::new(run)
    }
}

/// A run of a validated scenario, by its domain's spec.
pub fn launch(scenario: ValidScenario) -> Result<Box<dyn Run>> {
    let kind = scenario.domain.kind();
    let spec = scenario.domain.spec().clone();
    spec.launch(scenario)
        .downcast::<Box<dyn Run>>()
        .map(|run| *run)
        .map_err(|_| Error::Internal(format!("the {kind} domain could not start a run of its scenario")))
}
