//! Opening a scenario through a [`Registry`]: a built-in name or a path, read, validated, with
//! errors that name the file, the field and what is allowed. The free functions open with the
//! built-in domains, for code that knows no other.

use super::Overrides;
use super::Registry;
use super::validate::{ValidScenario, validate_in};
use crate::error::InputError;

impl Registry {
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
        validate_in(self.read_text(text, file)?, file, self)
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

/// [`Registry::open`] of the built-in domains.
pub fn open(source: &str, overrides: &Overrides) -> Result<ValidScenario, InputError> {
    Registry::builtin().open(source, overrides)
}

/// [`Registry::load`] of the built-in domains.
pub fn load(source: &str) -> Result<ValidScenario, InputError> {
    Registry::builtin().load(source)
}

/// [`Registry::listing`] of the built-in domains.
pub fn listing() -> String {
    Registry::builtin().listing()
}

/// [`Registry::parse`] of the built-in domains.
pub fn parse(text: &str, file: &str) -> Result<ValidScenario, InputError> {
    Registry::builtin().parse(text, file)
}
