//! `--set PATH=VALUE`: one scenario field replaced by its JSON path, then the scenario read
//! again exactly as a file is, so a setting is held to every rule a file is.
//!
//! A path is the field names of the scenario format joined by dots, list entries by their
//! 0-based index (`layers.2.episodes`, or `layers[2].episodes` as error messages write it). A
//! value is JSON (`0.5`, `true`, `"text"`, `{"bits": 8}`); text that is not JSON is taken as a
//! string (`learner=q`).

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{BadValue, InputError, Problem};
use crate::scenario::Scenario;

/// One `PATH=VALUE`, as the user wrote it (path normalised to dots).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Setting {
    pub path: String,
    pub value: String,
}

impl Setting {
    /// Parses `PATH=VALUE`; the path must name at least one field and no empty step.
    pub fn parse(text: &str) -> Result<Self, BadValue> {
        let bad = |why: &str| {
            BadValue(format!(
                "expected PATH=VALUE (a scenario field by its JSON path, such as ltm_probability=0.5 or layers.2.episodes=500): {why}, got {text:?}"
            ))
        };
        let (path, value) = text.split_once('=').ok_or_else(|| bad("no ="))?;
        let path = path.trim().replace('[', ".").replace(']', "");
        if path.is_empty() || path.split('.').any(|step| step.trim().is_empty()) {
            return Err(bad("the path has an empty step"));
        }
        let path = path.split('.').map(str::trim).collect::<Vec<_>>().join(".");
        Ok(Self { path, value: value.to_string() })
    }

    fn steps(&self) -> impl Iterator<Item = &str> {
        self.path.split('.')
    }

    /// The value as JSON; text that is not JSON (and any text replacing a string) is a string.
    fn json(&self, current: Option<&Value>) -> Value {
        let replaces_text = matches!(current, Some(Value::String(_)));
        match serde_json::from_str::<Value>(&self.value) {
            Ok(Value::String(s)) => Value::String(s),
            Ok(_) if replaces_text => Value::String(self.value.clone()),
            Ok(v) => v,
            Err(_) => Value::String(self.value.clone()),
        }
    }
}

impl std::fmt::Display for Setting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.path, self.value)
    }
}

impl TryFrom<String> for Setting {
    type Error = BadValue;

    fn try_from(text: String) -> Result<Self, BadValue> {
        Self::parse(&text)
    }
}

impl From<Setting> for String {
    fn from(s: Setting) -> String {
        s.to_string()
    }
}

/// How error messages name a scenario with settings applied.
pub(crate) fn label_with(label: &str, settings: &[Setting]) -> String {
    if settings.is_empty() {
        return label.to_string();
    }
    let all: Vec<String> = settings.iter().map(Setting::to_string).collect();
    format!("{label} with --set {}", all.join(" --set "))
}

/// The scenario with every setting written into it, in order, read again as a file is (not yet
/// validated); `file` names it in errors.
pub(crate) fn apply(
    scenario: &Scenario,
    settings: &[Setting],
    file: &str,
    registry: &super::Registry,
) -> Result<Scenario, InputError> {
    registry.read_value(write_into(scenario, settings, file)?, file)
}

/// The scenario as JSON with every setting written into it. A path through a value that has no
/// fields, or to a list entry that does not exist, is refused here; a field the format does not
/// know is refused when the result is read.
fn write_into(scenario: &Scenario, settings: &[Setting], file: &str) -> Result<Value, InputError> {
    let mut root =
        serde_json::to_value(scenario).map_err(|e| InputError::one(file, "file", format!("cannot be encoded: {e}")))?;
    let mut problems = Vec::new();
    for setting in settings {
        if let Err(message) = write_one(&mut root, setting) {
            problems.push(Problem::new(format!("--set {}", setting.path), message));
        }
    }
    if problems.is_empty() { Ok(root) } else { Err(InputError { file: file.to_string(), problems }) }
}

fn write_one(root: &mut Value, setting: &Setting) -> Result<(), String> {
    let steps: Vec<&str> = setting.steps().collect();
    let mut here = root;
    let mut walked = String::new();
    for (k, step) in steps.iter().enumerate() {
        let last = k + 1 == steps.len();
        let named = if walked.is_empty() { "the scenario".to_string() } else { walked.clone() };
        here = match here {
            Value::Object(fields) => {
                if last {
                    let value = setting.json(fields.get(*step));
                    fields.insert((*step).to_string(), value);
                    return Ok(());
                }
                // A field left out of the file (an optional record) starts empty; one the format
                // does not know is named when the scenario is read.
                fields.entry((*step).to_string()).or_insert_with(|| Value::Object(Default::default()))
            }
            Value::Array(items) => {
                let len = items.len();
                let allowed = match len {
                    0 => format!("{named} is empty"),
                    1 => format!("{named} holds 1 entry, index 0"),
                    n => format!("{named} holds {n} entries, indices 0 to {}", n - 1),
                };
                let index =
                    step.parse::<usize>().map_err(|_| format!("{step:?} is not an index of a list ({allowed})"))?;
                let item = items.get_mut(index).ok_or_else(|| format!("no entry {index} ({allowed})"))?;
                if last {
                    *item = setting.json(Some(item));
                    return Ok(());
                }
                item
            }
            _ => return Err(format!("{named} is a single value; it has no field {step:?}")),
        };
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(step);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_normalised_and_checked() {
        let s = Setting::parse("layers[2].episodes=500").unwrap();
        assert_eq!((s.path.as_str(), s.value.as_str()), ("layers.2.episodes", "500"));
        assert_eq!(s.to_string(), "layers.2.episodes=500");
        assert!(Setting::parse("ltm_probability").is_err());
        assert!(Setting::parse("=1").is_err());
        assert!(Setting::parse("layers..episodes=1").is_err());
    }

    #[test]
    fn values_are_json_or_text() {
        let s = |v: &str| Setting { path: "x".into(), value: v.into() };
        assert_eq!(s("0.5").json(None), serde_json::json!(0.5));
        assert_eq!(s("q").json(None), serde_json::json!("q"));
        assert_eq!(s("12").json(Some(&serde_json::json!("name"))), serde_json::json!("12"));
    }
}
