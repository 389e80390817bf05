//! The atlas as JSON (schema `cll-atlas/1`): its states count runs per action mask, and
//! [`Printed`] writes those counts by the domain's names, keyed as the full form
//! ([`crate::domains::DomainInfo::mask_text`]) or `(none)`.

use std::collections::BTreeMap;

use serde::ser::{Serialize, SerializeStruct, Serializer};

use super::{Atlas, AtlasState};
use crate::domains::DomainInfo;
use crate::experiment::explain::Printed;
use crate::memory::ActionMask;

/// Runs per action, by name (`(none)` for no action), in the order of the names.
pub(crate) fn actions_named(counts: &BTreeMap<ActionMask, u64>, info: &DomainInfo) -> BTreeMap<String, u64> {
    let mut named = BTreeMap::new();
    for (&mask, &runs) in counts {
        *named.entry(info.mask_text(mask).unwrap_or_else(|| "(none)".into())).or_default() += runs;
    }
    named
}

impl Serialize for Printed<'_, Atlas> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let a = self.of;
        let mut s = serializer.serialize_struct("Atlas", 15)?;
        s.serialize_field("schema", &a.schema)?;
        s.serialize_field("version", &a.version)?;
        s.serialize_field("scenario", &a.scenario)?;
        s.serialize_field("scenario_hash", &a.scenario_hash)?;
        s.serialize_field("learner", &a.learner)?;
        s.serialize_field("memory", &a.memory)?;
        s.serialize_field("profile", &a.profile)?;
        s.serialize_field("runs", &a.runs)?;
        s.serialize_field("events", &a.events)?;
        s.serialize_field("subtask", &a.subtask)?;
        s.serialize_field("layer", &a.layer)?;
        s.serialize_field("at", &a.at)?;
        s.serialize_field("run_list", &a.run_list)?;
        s.serialize_field("states", &self.with(a.states.as_slice()))?;
        s.serialize_field("never_changed", &a.never_changed)?;
        s.end()
    }
}

impl Serialize for Printed<'_, AtlasState> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let (t, info) = (self.of, self.info);
        let mut s = serializer.serialize_struct("AtlasState", 14)?;
        s.serialize_field("state", &t.state)?;
        s.serialize_field("state_label", &t.state_label)?;
        s.serialize_field("runs", &t.runs)?;
        s.serialize_field("agents", &t.agents)?;
        s.serialize_field("in_restoring_set", &t.in_restoring_set)?;
        s.serialize_field("mean_restored_alone", &t.mean_restored_alone)?;
        s.serialize_field("before", &actions_named(&t.before, info))?;
        s.serialize_field("after", &actions_named(&t.after, info))?;
        s.serialize_field("in_ltm", &t.in_ltm)?;
        s.serialize_field("reintroduced", &t.reintroduced)?;
        s.serialize_field("recovered", &t.recovered)?;
        s.serialize_field("strongest", &t.strongest)?;
        s.serialize_field("in_runs", &t.in_runs)?;
        s.end()
    }
}
