//! [`Registry`]: the domains a lab knows and the built-in scenarios they bring. The `cll`
//! binary makes the built-in one; a program adds its own domains with [`Registry::with`] and
//! hands the registry to the command line. Scenarios are read through it (opened in
//! `load.rs`), and remember it.

use std::sync::Arc;

use super::{DomainConfig, DomainSpec};
use crate::error::InputError;
use crate::scenario::builtin::Builtin;
use crate::scenario::{Scenario, read};

/// The domains scenarios may name, in the order their built-ins are listed.
#[derive(Clone)]
pub struct Registry {
    domains: Vec<Arc<dyn DomainSpec>>,
}

impl Registry {
    /// No domain at all.
    pub fn empty() -> Self {
        Self { domains: Vec::new() }
    }

    /// This registry with `spec` added (in place of a domain of the same kind).
    pub fn with(self, spec: impl DomainSpec + 'static) -> Self {
        self.with_spec(Arc::new(spec))
    }

    /// This registry with an erased `spec` added (in place of a domain of the same kind).
    pub(crate) fn with_spec(mut self, spec: Arc<dyn DomainSpec>) -> Self {
        match self.domains.iter().position(|d| d.kind() == spec.kind()) {
            Some(i) => self.domains[i] = spec,
            None => self.domains.push(spec),
        }
        self
    }

    /// The domain of that kind.
    pub(crate) fn domain(&self, kind: &str) -> Option<&Arc<dyn DomainSpec>> {
        self.domains.iter().find(|d| d.kind() == kind)
    }

    /// Every domain's kind, in order.
    pub fn kinds(&self) -> Vec<&'static str> {
        self.domains.iter().map(|d| d.kind()).collect()
    }

    /// The list fields of scenarios and of every domain's config.
    fn lists(&self) -> read::Lists {
        let mut lists = read::Lists::scenario();
        for domain in &self.domains {
            let (records, values) = domain.lists();
            lists.records.extend(records);
            lists.values.extend(values);
        }
        lists
    }

    /// Every domain's own options, in order (the first of a name where two share one).
    pub(crate) fn options(&self) -> Vec<crate::scenario::profile::DomainOption> {
        let mut out: Vec<crate::scenario::profile::DomainOption> = Vec::new();
        for option in self.domains.iter().flat_map(|d| d.options()) {
            if !out.iter().any(|o| o.name == option.name) {
                out.push(option);
            }
        }
        out
    }

    /// The kinds of the domains that take an `initial_policy`, in order.
    pub(crate) fn taking_initial_policy(&self) -> Vec<&'static str> {
        self.domains.iter().filter(|d| d.takes_initial_policy()).map(|d| d.kind()).collect()
    }

    /// A file of another program as a scenario, converted by the first domain that reads it.
    pub(crate) fn import(&self, path: &str) -> crate::error::Result<super::Imported> {
        match self.domains.iter().find_map(|d| d.import(path)) {
            Some(imported) => Ok(imported?),
            None => Err(crate::error::Error::Usage(format!(
                "scenarios import: none of the domains ({}) converts files of other programs",
                self.kinds().join(", ")
            ))),
        }
    }

    /// Every built-in scenario, in the order `cll scenarios` lists them.
    pub fn builtins(&self) -> Vec<Builtin> {
        self.domains.iter().flat_map(|d| d.builtins()).collect()
    }

    /// The built-in scenario of that name.
    pub fn scenario(&self, name: &str) -> Option<Builtin> {
        self.builtins().into_iter().find(|b| b.name == name)
    }

    /// Every built-in scenario's name, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.builtins().iter().map(|b| b.name).collect()
    }

    /// How outputs and messages name a scenario: `builtin:NAME` for a built-in, else the path.
    pub fn label_of(&self, source: &str) -> String {
        self.scenario(source).map_or_else(|| source.to_string(), |b| format!("builtin:{}", b.name))
    }

    /// Reads scenario text (not yet validated) of any of these domains; `file` names it in
    /// errors.
    pub(in crate::scenario) fn read_text(&self, text: &str, file: &str) -> Result<Scenario, InputError> {
        let kinds = self.kinds();
        let value = read::checked_text(text, file, &kinds, &self.lists())?;
        match read::domain_kind(&value).and_then(|kind| self.domain(kind)) {
            Some(spec) => {
                read::domain_option_values(text, file, &self.options())?;
                let scenario = spec.read_text(text, file)?;
                Ok(scenario.map_domain(|config| DomainConfig::of(spec.clone(), config)))
            }
            None => Err(read::unknown_in_text(text, file, &kinds)),
        }
    }

    /// Reads parsed scenario JSON (a file with `--set` written into it) by the same rules.
    pub(in crate::scenario) fn read_value(&self, value: serde_json::Value, file: &str) -> Result<Scenario, InputError> {
        let kinds = self.kinds();
        read::checked_value(&value, file, &kinds, &self.lists())?;
        match read::domain_kind(&value).and_then(|kind| self.domain(kind)) {
            Some(spec) => {
                let scenario = spec.read_value(value, file)?;
                Ok(scenario.map_domain(|config| DomainConfig::of(spec.clone(), config)))
            }
            None => Err(read::unknown_in_value(value, file, &kinds)),
        }
    }
}

impl PartialEq for Registry {
    fn eq(&self, other: &Self) -> bool {
        self.domains.len() == other.domains.len()
            && self.domains.iter().zip(&other.domains).all(|(a, b)| Arc::ptr_eq(a, b) || a.kind() == b.kind())
    }
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Registry").field(&self.kinds()).finish()
    }
}
