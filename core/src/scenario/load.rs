//! Opening a scenario through a [`Registry`]: a built-in name or a path, read, validated, with
//! errors that name the file, the field and what is allowed.

use super::Overrides;
use super::Registry;
use super::spec::{ValidScenario, validate_in};
use crate::error::{Error, InputError};
use crate::limits::Limits;

impl Registry {
    /// The one way a run's scenario is opened: a built-in name or a path, with the command
    /// line's (or a lesson's, or a script's) choices applied, validated as a whole.
    pub fn open(&self, source: &str, overrides: &Overrides) -> Result<ValidScenario, InputError> {
        self.load_within(source, &overrides.limits.unwrap_or_default())?.with_overrides(overrides)
    }

    /// A scenario by built-in name or by path, validated under the default limits.
    pub fn load(&self, source: &str) -> Result<ValidScenario, InputError> {
        self.load_within(source, &Limits::default())
    }

    /// A scenario by built-in name or by path, validated under `limits`.
    pub fn load_within(&self, source: &str, limits: &Limits) -> Result<ValidScenario, InputError> {
        let parse = |text: &str, file: &str| validate_in(self.read_text(text, file)?, file, self, limits);
        if let Some(b) = self.scenario(source) {
            return parse(b.text, &self.label_of(source)).map(|s| s.named(source));
        }
        let path = std::path::Path::new(source);
        if !path.exists() {
            return Err(InputError::one(
                source,
                "file",
                format!(
                    "no such file and no built-in scenario of that name{} (built-ins: {})",
                    self.guess(source),
                    self.names().join(", ")
                ),
            ));
        }
        parse(&crate::fsio::read_text(path, crate::fsio::Kind::Scenario)?, source)
    }

    /// `; did you mean `NAME`?` for the built-in that `word` most likely misspells, or nothing.
    fn guess(&self, word: &str) -> String {
        crate::named::did_you_mean(word, self.names()).map(|d| format!("; {d}")).unwrap_or_default()
    }

    /// [`Self::guess`] among the built-ins and `import`, the words `cll scenarios` takes.
    fn guess_with_import(&self, word: &str) -> String {
        let words = self.names().into_iter().chain(["import"]);
        crate::named::did_you_mean(word, words).map(|d| format!("; {d}")).unwrap_or_default()
    }

    /// Parses and validates scenario text under the default limits; `file` names it in errors.
    pub fn parse(&self, text: &str, file: &str) -> Result<ValidScenario, InputError> {
        validate_in(self.read_text(text, file)?, file, self, &Limits::default())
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

impl Registry {
    /// `cll scenarios [NAME]` and `cll scenarios import FILE.xml`: the listing, a built-in's
    /// text, or the config converted to scenario JSON (its notes on stderr), written to `out`.
    pub fn scenarios_command(
        &self,
        name: Option<&str>,
        file: Option<&str>,
        out: &mut dyn std::io::Write,
    ) -> crate::error::Result<()> {
        match (name, file) {
            (Some("import"), Some(file)) => {
                let imported = self.import(file)?;
                for note in &imported.notes {
                    crate::fsio::warn(&format!("note: {note}"));
                }
                crate::fsio::write_out(out, &crate::fsio::pretty_json(&imported.scenario)?)
            }
            (Some("import"), None) => Err(Error::Usage(
                "scenarios import: name the XML config to convert (cll scenarios import FILE.xml)".into(),
            )),
            (Some(name), Some(file)) => Err(Error::Usage(match crate::named::did_you_mean(name, ["import"]) {
                Some(guess) => format!("{name:?}: {guess} (only `cll scenarios import FILE.xml` takes two arguments)"),
                None => format!("unexpected argument {file:?}; only `cll scenarios import FILE.xml` takes two"),
            })),
            (None, Some(file)) => Err(Error::Usage(format!(
                "unexpected argument {file:?}; only `cll scenarios import FILE.xml` takes two"
            ))),
            (None, None) => crate::fsio::write_out(out, &self.listing()),
            (Some(name), None) => match self.scenario(name) {
                Some(b) => crate::fsio::write_out(out, b.text),
                None => Err(Error::Usage(format!(
                    "no built-in scenario {name:?}{} (built-ins: {}; or `import FILE.xml`)",
                    self.guess_with_import(name),
                    self.names().join(", ")
                ))),
            },
        }
    }
}
