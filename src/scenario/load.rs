//! Reading scenario text into a validated scenario, with errors that name the file, the
//! field and what is allowed: the built-in domains' [`Registry`], for code that knows no other.

use super::Overrides;
use super::Registry;
use super::validate::ValidScenario;
use crate::error::InputError;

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
