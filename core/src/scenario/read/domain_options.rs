//! The values of the domains' own options, checked in scenario text where they stand.

use serde::de::{self, Deserializer, Visitor};

use super::{from_serde_json, one_of};
use crate::error::InputError;
use crate::scenario::profile::DomainOption;

/// Checks the values of the domains' own options in scenario text where they stand, so that a
/// wrong one is named with its line and column, as serde names a wrong learner option (the
/// domains' options are read as plain JSON, their names and values known only to the specs).
pub(in crate::scenario) fn domain_option_values(
    text: &str,
    file: &str,
    options: &[DomainOption],
) -> Result<(), InputError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let mut track = serde_path_to_error::Track::new();
    de::DeserializeSeed::deserialize(
        Fields { options, in_options: false },
        serde_path_to_error::Deserializer::new(&mut de, &mut track),
    )
    .map_err(|e| from_serde_json(file, &track.path().to_string(), &e))
}

/// A scenario's top-level fields, of which only `options` is looked at, or (`in_options`) its
/// `options`, of which the domains' are checked (the learners' are serde's).
#[derive(Clone, Copy)]
struct Fields<'a> {
    options: &'a [DomainOption],
    in_options: bool,
}

impl<'de> de::DeserializeSeed<'de> for Fields<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for Fields<'_> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.in_options { "an object of options" } else { "a scenario object" })
    }

    fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            match self.options.iter().find(|o| o.name == key) {
                _ if !self.in_options && key == "options" => {
                    map.next_value_seed(Fields { in_options: true, ..self })?;
                }
                Some(option) if self.in_options => map.next_value_seed(OptionValue(option.values))?,
                _ => {
                    map.next_value::<de::IgnoredAny>()?;
                }
            }
        }
        Ok(())
    }
}

/// One domain option's value: one of its names.
struct OptionValue(&'static [&'static str]);

impl<'de> de::DeserializeSeed<'de> for OptionValue {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_option(self)
    }
}

impl<'de> Visitor<'de> for OptionValue {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the name {}", one_of(self.0))
    }

    /// A null is an option left out.
    fn visit_none<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_some<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_str(self)
    }

    fn visit_str<E: de::Error>(self, value: &str) -> Result<(), E> {
        if self.0.contains(&value) { Ok(()) } else { Err(E::unknown_variant(value, self.0)) }
    }
}
