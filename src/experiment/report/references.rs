//! Which LL conditions a CLL condition of a report is compared with: indexed once, looked up
//! per CLL condition.

use std::collections::BTreeMap;

use super::sweep::path_of;
use super::tables::{Condition, ConditionReport};
use crate::named::Named;
use crate::scenario::MemoryKind;

/// Settings an LL run ignores or its label already states: they do not keep a CLL condition
/// from its LL reference.
const NOT_FOR_REFERENCE: [&str; 5] = ["memory", "ltm_probability", "options.q_cll", "learner", "profile"];

/// The settings that must match between a CLL condition and its LL reference, sorted.
fn reference_settings(c: &Condition) -> Vec<&str> {
    let mut out: Vec<&str> =
        c.settings.iter().map(String::as_str).filter(|s| !NOT_FOR_REFERENCE.contains(&path_of(s))).collect();
    out.sort_unstable();
    out
}

/// A condition's settings but its memory's, sorted.
fn without_memory(c: &Condition) -> Vec<&str> {
    let mut s: Vec<&str> = c.settings.iter().map(String::as_str).filter(|s| path_of(s) != "memory").collect();
    s.sort_unstable();
    s
}

/// What a CLL condition and its LL references share: scenario, learner, profile, version and
/// the settings of [`reference_settings`].
type ReferenceKey<'a> = (&'a str, &'static str, &'static str, &'a str, Vec<&'a str>);

fn reference_key(c: &Condition) -> ReferenceKey<'_> {
    (&c.scenario, c.learner.name(), c.profile.name(), &c.crate_version, reference_settings(c))
}

/// The LL conditions of one [`ReferenceKey`], in the report's order: all of them, and by their
/// settings but the memory's.
#[derive(Default)]
struct ReferenceGroup<'a> {
    all: Vec<usize>,
    exact: BTreeMap<Vec<&'a str>, Vec<usize>>,
}

/// The LL conditions a CLL condition is compared with, of those of its scenario, learner,
/// profile and version: with no settings other than the CLL's own, all of them (as without
/// settings); the ones with exactly its other settings if there are any (a sweep that also
/// sweeps T under LL has one LL point per T, the same runs); else the first with the same
/// remaining settings. Indexes every LL condition once.
pub(super) struct References<'a> {
    groups: BTreeMap<ReferenceKey<'a>, ReferenceGroup<'a>>,
}

impl<'a> References<'a> {
    pub(super) fn of(conditions: &'a [ConditionReport]) -> Self {
        let mut groups: BTreeMap<ReferenceKey<'a>, ReferenceGroup<'a>> = BTreeMap::new();
        for (i, c) in conditions.iter().enumerate() {
            let c = &c.condition;
            if c.memory != MemoryKind::Ll || c.monolithic {
                continue;
            }
            let group = groups.entry(reference_key(c)).or_default();
            group.all.push(i);
            group.exact.entry(without_memory(c)).or_default().push(i);
        }
        References { groups }
    }

    /// The indices of the references of `cll`, in the report's order.
    pub(super) fn of_cll(&self, cll: &'a Condition) -> &[usize] {
        let Some(group) = self.groups.get(&reference_key(cll)) else { return &[] };
        match group.exact.get(&without_memory(cll)) {
            Some(exact) if !exact.is_empty() => exact,
            _ => group.all.get(..1).unwrap_or(&[]),
        }
    }
}
