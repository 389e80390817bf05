//! Scenario JSON into a [`Scenario`] (not yet validated), strictly, with errors that name the
//! file, the field and what is allowed: one reader for files and for files with settings
//! written into them, for the domain each one names.

use std::marker::PhantomData;

use serde::de::{self, DeserializeOwned, Deserializer, EnumAccess, VariantAccess, Visitor};

use super::Scenario;
use crate::error::{InputError, Problem};

mod domain_options;
pub(super) use domain_options::domain_option_values;

/// A domain's part of a scenario, as the reader knows it: its key and its config's type.
pub(super) trait Kind {
    const KIND: &'static str;
    type Config: DeserializeOwned;
}

/// Scenario text as JSON, once it is one JSON object with one domain among `kinds`' shapes;
/// `file` names it in errors.
pub(super) fn checked_text(
    text: &str,
    file: &str,
    kinds: &[&str],
    lists: &Lists,
) -> Result<serde_json::Value, InputError> {
    if text.trim().is_empty() {
        return Err(InputError::one(file, "file", "is empty; expected a scenario JSON object"));
    }
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| from_serde_json(file, "", &e))?;
    checked_value(&value, file, kinds, lists)?;
    Ok(value)
}

/// Parsed scenario JSON (a file with `--set` written into it), checked as text is.
pub(super) fn checked_value(
    value: &serde_json::Value,
    file: &str,
    kinds: &[&str],
    lists: &Lists,
) -> Result<(), InputError> {
    let shape = shape_problems(value, kinds, lists);
    if shape.is_empty() { Ok(()) } else { Err(InputError { file: file.to_string(), problems: shape }) }
}

/// The one key of the scenario's `domain` object.
pub(super) fn domain_kind(value: &serde_json::Value) -> Option<&str> {
    value.get("domain")?.as_object()?.keys().next().map(String::as_str)
}

/// Why scenario text whose domain is none of `kinds` does not read.
pub(super) fn unknown_in_text(text: &str, file: &str, kinds: &[&str]) -> InputError {
    unknown_domain(read_text::<Scenario<UnknownDomain>>(text, file).err(), file, kinds)
}

/// Why parsed scenario JSON whose domain is none of `kinds` does not read.
pub(super) fn unknown_in_value(value: serde_json::Value, file: &str, kinds: &[&str]) -> InputError {
    unknown_domain(read_value::<Scenario<UnknownDomain>>(value, file).err(), file, kinds)
}

/// Scenario text whose domain is `K`'s (not yet validated), strictly.
pub(super) fn from_text_as<K: Kind>(text: &str, file: &str) -> Result<Scenario<Tagged<K>>, InputError> {
    read_text(text, file)
}

/// Parsed scenario JSON whose domain is `K`'s, read by the same rules as text.
pub(super) fn from_value_as<K: Kind>(value: serde_json::Value, file: &str) -> Result<Scenario<Tagged<K>>, InputError> {
    read_value(value, file)
}

fn read_text<T: DeserializeOwned>(text: &str, file: &str) -> Result<T, InputError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let read: T = serde_path_to_error::deserialize(&mut de).map_err(|e| from_serde(file, &e))?;
    de.end().map_err(|e| from_serde_json(file, "", &e))?;
    Ok(read)
}

fn read_value<T: DeserializeOwned>(value: serde_json::Value, file: &str) -> Result<T, InputError> {
    serde_path_to_error::deserialize(value).map_err(|e| from_serde(file, &e))
}

/// The error of a scenario whose domain no registered one is: serde's own words (a missing
/// `domain`, or an unknown variant), with the registry's kinds as the variants expected.
fn unknown_domain(error: Option<InputError>, file: &str, kinds: &[&str]) -> InputError {
    let mut error = error.unwrap_or_else(|| InputError::one(file, "domain", "names no known domain"));
    let expected = format!("expected {}", one_of(kinds));
    for problem in &mut error.problems {
        problem.message = problem.message.replace(NO_VARIANTS, &expected);
    }
    error
}

/// What serde says of an unknown variant when it was told of none.
const NO_VARIANTS: &str = "there are no variants";

/// Names as serde lists the variants it expected.
pub(in crate::scenario) fn one_of(names: &[&str]) -> String {
    match names {
        [] => NO_VARIANTS.to_string(),
        [one] => format!("`{one}`"),
        [a, b] => format!("`{a}` or `{b}`"),
        _ => format!("one of {}", names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")),
    }
}

/// A domain's part read as `{"KIND": CONFIG}`, exactly as serde reads an enum's variant.
pub(super) struct Tagged<S: Kind>(pub S::Config);

impl<'de, S: Kind> serde::Deserialize<'de> for Tagged<S> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Tag<S>(PhantomData<S>);
        impl<'de, S: Kind> Visitor<'de> for Tag<S> {
            type Value = Tagged<S>;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("enum DomainConfig")
            }

            fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Self::Value, A::Error> {
                let (Named, variant) = data.variant_seed(KindOf(&[S::KIND]))?;
                variant.newtype_variant::<S::Config>().map(Tagged)
            }
        }
        deserializer.deserialize_enum("DomainConfig", &[S::KIND], Tag::<S>(PhantomData))
    }
}

/// The domain of a scenario whose domain no registered one is: reading it always fails.
struct UnknownDomain;

impl<'de> serde::Deserialize<'de> for UnknownDomain {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Unknown;
        impl<'de> Visitor<'de> for Unknown {
            type Value = UnknownDomain;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("enum DomainConfig")
            }

            fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Self::Value, A::Error> {
                let (Named, _) = data.variant_seed(KindOf(&[]))?;
                Err(de::Error::custom("names no known domain"))
            }
        }
        deserializer.deserialize_enum("DomainConfig", &[], Unknown)
    }
}

/// Reads a variant's name, refusing any but the listed ones as serde's derived enums do.
struct KindOf(&'static [&'static str]);
struct Named;

impl<'de> de::DeserializeSeed<'de> for KindOf {
    type Value = Named;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Named, D::Error> {
        deserializer.deserialize_identifier(self)
    }
}

impl<'de> Visitor<'de> for KindOf {
    type Value = Named;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("variant identifier")
    }

    fn visit_str<E: de::Error>(self, value: &str) -> Result<Named, E> {
        if self.0.contains(&value) { Ok(Named) } else { Err(E::unknown_variant(value, self.0)) }
    }
}

/// The fields whose values are lists, by name: of records, where everywhere else a record must be
/// a JSON object, and of plain values (their types are checked when the file is read). The
/// scenario's own, and those its domains' configs add ([`super::Spec::lists`]).
#[derive(Clone, Debug, Default)]
pub(super) struct Lists {
    pub(super) records: Vec<&'static str>,
    pub(super) values: Vec<&'static str>,
}

impl Lists {
    /// The scenario's own list fields.
    pub(super) fn scenario() -> Self {
        Self { records: vec!["layers", "initial_policy"], values: vec!["when"] }
    }
}

fn json_kind(value: &serde_json::Value) -> &'static str {
    match value {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "a list",
        serde_json::Value::Object(_) => "an object",
    }
}

/// Records written as lists (which serde would read by position) and a domain that is not
/// exactly one named world.
fn shape_problems(value: &serde_json::Value, kinds: &[&str], lists: &Lists) -> Vec<Problem> {
    use serde_json::Value;
    fn walk(value: &Value, path: &str, in_list_field: bool, lists: &Lists, out: &mut Vec<Problem>) {
        match value {
            Value::Object(fields) => {
                for (key, v) in fields {
                    if lists.values.contains(&key.as_str()) {
                        continue;
                    }
                    let child = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
                    walk(v, &child, lists.records.contains(&key.as_str()), lists, out);
                }
            }
            Value::Array(items) if in_list_field => {
                for (i, item) in items.iter().enumerate() {
                    let child = format!("{path}[{i}]");
                    if item.is_object() {
                        walk(item, &child, false, lists, out);
                    } else {
                        out.push(Problem {
                            location: child,
                            message: "must be a JSON object with named fields".into(),
                        });
                    }
                }
            }
            Value::Array(_) => out.push(Problem {
                location: if path.is_empty() { "file".into() } else { path.to_string() },
                message: "must be a JSON object with named fields, not a list".into(),
            }),
            _ => {}
        }
    }
    let mut out = Vec::new();
    if !value.is_object() {
        out.push(Problem { location: "file".into(), message: "must hold one JSON object (the scenario)".into() });
        return out;
    }
    walk(value, "", false, lists, &mut out);
    if let Some(domain) = value.get("domain").filter(|d| !d.is_object()) {
        out.push(Problem {
            location: "domain".into(),
            message: format!("must be an object naming one domain ({}), got {}", examples(kinds), json_kind(domain)),
        });
    }
    if let Some(domain) = value.get("domain").and_then(Value::as_object).filter(|d| d.len() != 1) {
        let names: Vec<&str> = domain.keys().map(String::as_str).collect();
        out.push(Problem {
            location: "domain".into(),
            message: format!("must name exactly one domain (allowed: {}), got {}", kinds.join(", "), names.len()),
        });
    }
    out
}

/// `{"lotz": {...}} or {"uav": {...}}`: the domains as a scenario names them.
fn examples(kinds: &[&str]) -> String {
    let each: Vec<String> = kinds.iter().map(|k| format!("{{\"{k}\": {{...}}}}")).collect();
    match each.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

fn from_serde(file: &str, e: &serde_path_to_error::Error<serde_json::Error>) -> InputError {
    let path = e.path().to_string();
    from_serde_json(file, if path == "." { "" } else { &path }, e.inner())
}

/// Turns a serde_json error into a problem: syntax errors point at a line and column, data
/// errors at the field path (a missing or unknown field is named in the path itself).
fn from_serde_json(file: &str, path: &str, e: &serde_json::Error) -> InputError {
    let position = format!("line {}, column {}", e.line(), e.column());
    let full = e.to_string();
    let message = full.strip_suffix(&format!(" at line {} column {}", e.line(), e.column())).unwrap_or(&full);
    match e.classify() {
        serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
            InputError::one(file, position, message.to_string())
        }
        _ => {
            // serde names a missing field at its object, an unknown one at the field itself.
            let join = |field: &str| match path {
                "" => field.to_string(),
                p if p == field || p.ends_with(&format!(".{field}")) => p.to_string(),
                p => format!("{p}.{field}"),
            };
            if let Some(field) = quoted_after(message, "missing field `") {
                InputError::one(file, join(field), "is required but missing")
            } else if let Some(field) = quoted_after(message, "unknown field `") {
                let allowed =
                    message.split_once(", expected ").map_or(String::new(), |(_, rest)| format!(" (allowed: {rest})"));
                InputError::one(file, join(field), format!("is not a known field{allowed}"))
            } else {
                // Parsed JSON (a file with settings written into it) has no position.
                let location = match (path.is_empty(), e.line() == 0) {
                    (true, _) => position,
                    (false, true) => path.to_string(),
                    (false, false) => format!("{path} ({position})"),
                };
                InputError::one(file, location, plain_types(message))
            }
        }
    }
}

/// serde's type names in words a scenario author knows.
fn plain_types(message: &str) -> String {
    [
        ("expected u64", "expected a whole number of 0 or more"),
        ("expected u32", "expected a whole number of 0 or more"),
        ("expected u16", "expected a whole number of 0 or more"),
        ("expected f64", "expected a number"),
        ("expected a boolean", "expected true or false"),
    ]
    .iter()
    .fold(message.to_string(), |m, (from, to)| m.replace(from, to))
}

/// The text between `prefix` and the next backtick.
fn quoted_after<'a>(message: &'a str, prefix: &str) -> Option<&'a str> {
    message.strip_prefix(prefix).and_then(|rest| rest.split('`').next())
}
