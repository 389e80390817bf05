//! The explanation as JSON (schema `cll-explain/1`): the data keeps a pair's value as its action
//! mask, and [`Printed`] writes it with the domain's names, as the full form
//! ([`DomainInfo::mask_text`]: a string, or null for no action).

use serde::ser::{Serialize, SerializeMap, SerializeStruct, Serializer};

use super::{ChangedPair, ExplainedEvent, Explanation, LayerEndValue, LongTermValue, Pair, PairChange, PairHistory};
use crate::domains::DomainInfo;

/// Data that holds action masks, with the domain that names their actions: what is serialised.
pub struct Printed<'a, T: ?Sized> {
    pub(crate) of: &'a T,
    pub(crate) info: &'a DomainInfo,
}

impl<'a, T: ?Sized> Printed<'a, T> {
    pub fn new(of: &'a T, info: &'a DomainInfo) -> Self {
        Self { of, info }
    }

    /// A part of the data, printed with the same names.
    pub(crate) fn with<U: ?Sized>(&self, of: &'a U) -> Printed<'a, U> {
        Printed { of, info: self.info }
    }
}

impl<'a, T> Serialize for Printed<'a, [T]>
where
    Printed<'a, T>: Serialize,
{
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.of.iter().map(|item| self.with(item)))
    }
}

impl Serialize for Printed<'_, Explanation> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct View<'a> {
            schema: &'static str,
            version: &'static str,
            #[serde(flatten)]
            run: &'a crate::experiment::RunHeader,
            #[serde(skip_serializing_if = "Option::is_none")]
            events_in_run: Option<usize>,
            #[serde(skip_serializing_if = "Option::is_none")]
            events: Option<Printed<'a, [ExplainedEvent]>>,
            #[serde(flatten, skip_serializing_if = "Option::is_none")]
            history: Option<Printed<'a, PairHistory>>,
        }
        let x = self.of;
        View {
            schema: x.schema,
            version: x.version,
            run: &x.run,
            events_in_run: x.events_in_run,
            events: x.events.as_deref().map(|e| self.with(e)),
            history: x.history.as_ref().map(|h| self.with(h)),
        }
        .serialize(serializer)
    }
}

impl Serialize for Printed<'_, ExplainedEvent> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let e = self.of;
        let mut s = serializer.serialize_struct("ExplainedEvent", 14)?;
        s.serialize_field("index", &e.index)?;
        s.serialize_field("subtask", &e.subtask)?;
        s.serialize_field("layer", &e.layer)?;
        s.serialize_field("reference", &e.reference)?;
        s.serialize_field("reference_measured_by", &e.reference_measured_by)?;
        s.serialize_field("drop", &e.drop)?;
        s.serialize_field("lowest", &e.lowest)?;
        s.serialize_field("explained_at", &e.explained_at)?;
        s.serialize_field("pairs", &self.with(e.pairs.as_slice()))?;
        s.serialize_field("restored_all_score", &e.restored_all_score)?;
        s.serialize_field("unrestored_score", &e.unrestored_score)?;
        s.serialize_field("reference_policy_score", &e.reference_policy_score)?;
        s.serialize_field("ended_from", &e.ended_from)?;
        s.serialize_field("restoring", &e.restoring)?;
        s.end()
    }
}

impl Serialize for Printed<'_, ChangedPair> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let (p, info) = (self.of, self.info);
        let mut s = serializer.serialize_struct("ChangedPair", 12)?;
        s.serialize_field("agent", &p.agent)?;
        s.serialize_field("agent_name", &p.agent_name)?;
        s.serialize_field("state", &p.state)?;
        s.serialize_field("state_label", &p.state_label)?;
        s.serialize_field("before", &info.mask_text(p.before))?;
        s.serialize_field("after", &info.mask_text(p.after))?;
        s.serialize_field("changed_at", &p.changed_at)?;
        match p.at_layer_start {
            Some(layer) => s.serialize_field("at_layer_start", &layer)?,
            None => s.skip_field("at_layer_start")?,
        }
        s.serialize_field("cause", &p.cause)?;
        s.serialize_field("visits_reference", &p.visits_reference)?;
        s.serialize_field("visits_drop", &p.visits_drop)?;
        s.serialize_field("restored_score", &p.restored_score)?;
        s.end()
    }
}

impl Serialize for Printed<'_, PairHistory> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("PairHistory", 2)?;
        s.serialize_field("pair", &self.with(&self.of.pair))?;
        s.serialize_field("history", &self.with(self.of.history.as_slice()))?;
        s.end()
    }
}

impl Serialize for Printed<'_, Pair> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let p = self.of;
        let mut s = serializer.serialize_struct("Pair", 6)?;
        s.serialize_field("agent", &p.agent)?;
        s.serialize_field("agent_name", &p.agent_name)?;
        s.serialize_field("state", &p.state)?;
        s.serialize_field("state_label", &p.state_label)?;
        s.serialize_field("layer_ends", &self.with(p.layer_ends.as_slice()))?;
        s.serialize_field("long_term", &self.with(p.long_term.as_slice()))?;
        s.end()
    }
}

impl Serialize for Printed<'_, LayerEndValue> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("LayerEndValue", 2)?;
        s.serialize_field("layer", &self.of.layer)?;
        s.serialize_field("action", &self.info.mask_text(self.of.action))?;
        s.end()
    }
}

impl Serialize for Printed<'_, LongTermValue> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // One stored action: always a name (`·` for one the domain lacks), never null.
        let mut s = serializer.serialize_struct("LongTermValue", 2)?;
        s.serialize_field("action", &self.info.mask_label(self.of.action))?;
        s.serialize_field("layer", &self.of.layer)?;
        s.end()
    }
}

impl Serialize for Printed<'_, PairChange> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let (c, info) = (self.of, self.info);
        let mut s = serializer.serialize_struct("PairChange", 6)?;
        s.serialize_field("episode", &c.episode)?;
        match c.at_layer_start {
            Some(layer) => s.serialize_field("at_layer_start", &layer)?,
            None => s.skip_field("at_layer_start")?,
        }
        s.serialize_field("before", &info.mask_text(c.before))?;
        s.serialize_field("after", &info.mask_text(c.after))?;
        s.serialize_field("cause", &c.cause)?;
        s.serialize_field("scores", &InOrder(&c.scores))?;
        s.end()
    }
}

/// Scores as a JSON object whose keys keep the domain's order.
struct InOrder<'a>(&'a [(String, f64)]);

impl Serialize for InOrder<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (id, value) in self.0 {
            map.serialize_entry(id, value)?;
        }
        map.end()
    }
}
