//! [`Registry`]: the domains a lab knows and the built-in scenarios they bring. The `cll`
//! binary makes the built-in one; a program adds its own domains with [`Registry::with`] and
//! hands the registry to the command line. Scenarios are opened through it, and remember it.

use std::sync::Arc;

use super::builtin::Builtin;
use super::spec::DomainSpec;
use super::validate::{ValidScenario, validate_in};
use super::{LotzDomainSpec, Overrides, UavDomainSpec, read};
use crate::error::InputError;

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

    /// The lab's own domains: one line each.
    pub fn builtin() -> Self {
        Self::empty().with(LotzDomainSpec).with(UavDomainSpec)
    }

    /// This registry with `spec` added (in place of a domain of the same kind).
    pub fn with(self, spec: impl DomainSpec + 'static) -> Self {
        self.with_spec(Arc::new(spec))
    }

    /// This registry with an erased `spec` added (in place of a domain of the same kind).
    pub fn with_spec(mut self, spec: Arc<dyn DomainSpec>) -> Self {
        match self.domains.iter().position(|d| d.kind() == spec.kind()) {
            Some(i) => self.domains[i] = spec,
            None => self.domains.push(spec),
        }
        self
    }

    /// The domain of that kind.
    pub fn domain(&self, kind: &str) -> Option<&Arc<dyn DomainSpec>> {
        self.domains.iter().find(|d| d.kind() == kind)
    }

    /// Every domain's kind, in order.
    pub fn kinds(&self) -> Vec<&'static str> {
        self.domains.iter().map(|d| d.kind()).collect()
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

    /// The one way a run's scenario is opened: a built-in name or a path, with the command
    /// line's (or a lesson's, or a script's) choices applied, validated as a whole.
    pub fn open(&self, source: &str, overrides: &Overrides) -> Result<ValidScenario, InputError> {
        self.load(source)?.with_overrides(overrides)
    }

    /// A scenario by built-in name or by path, validated.
    pub fn load(&self, source: &str) -> Result<ValidScenario, InputError> {
        if let Some(b) = self.scenario(source) {
            return self.parse(b.text, &self.label_of(source)).map(|s| s.named(source));
        }
        let path = std::path::Path::new(source);
        if !path.exists() {
            return Err(InputError::one(
                source,
                "file",
                format!("no such file and no built-in scenario of that name (built-ins: {})", self.names().join(", ")),
            ));
        }
        self.parse(&crate::fsio::read_text(path, crate::fsio::Kind::Scenario)?, source)
    }

    /// Parses and validates scenario text; `file` names it in errors.
    pub fn parse(&self, text: &str, file: &str) -> Result<ValidScenario, InputError> {
        validate_in(read::from_text(text, file, self)?, file, self)
    }

    /// `cll scenarios`: one line per built-in, its name and its description.
    pub fn listing(&self) -> String {
        self.builtins()
            .iter()
            .map(|b| {
                let description = self.parse(b.text, b.name).map(|s| s.into_inner().description).unwrap_or_default();
                format!("{:<12} {description}\n", b.name)
            })
            .collect()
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
