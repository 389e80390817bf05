//! Reading scenario text into a validated scenario, with errors that name the file, the
//! field and what is allowed.

use super::Overrides;
use super::builtin::{BUILTINS, builtin, label_of};
use super::validate::{ValidScenario, validate};
use crate::error::InputError;

/// The one way a run's scenario is opened: a built-in name or a path, with the command line's
/// (or a lesson's, or a script's) choices applied, validated as a whole.
pub fn open(source: &str, overrides: &Overrides) -> Result<ValidScenario, InputError> {
    load(source)?.with_overrides(overrides)
}

/// A scenario by built-in name or by path, validated.
pub fn load(source: &str) -> Result<ValidScenario, InputError> {
    if let Some(b) = builtin(source) {
        return parse(b.text, &label_of(source)).map(|s| s.named(source));
    }
    let path = std::path::Path::new(source);
    if !path.exists() {
        let names: Vec<&str> = BUILTINS.iter().map(|b| b.name).collect();
        return Err(InputError::one(
            source,
            "file",
            format!("no such file and no built-in scenario of that name (built-ins: {})", names.join(", ")),
        ));
    }
    parse(&crate::fsio::read_text(path, crate::fsio::Kind::Scenario)?, source)
}

/// `cll scenarios`: one line per built-in, its name and its description.
pub fn listing() -> String {
    BUILTINS
        .iter()
        .map(|b| {
            let description = parse(b.text, b.name).map(|s| s.into_inner().description).unwrap_or_default();
            format!("{:<12} {description}\n", b.name)
        })
        .collect()
}

/// Parses and validates scenario text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<ValidScenario, InputError> {
    validate(super::read::from_text(text, file)?, file)
}
