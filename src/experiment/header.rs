//! The header of a run: what names it in every output that speaks of one run (`cll run`'s
//! outcome, a batch record's provenance, an explanation) and what a report's condition is made
//! of. Those outputs flatten it, so its fields stand at their top level, in this order.

use serde::{Deserialize, Serialize};

use crate::lab::Lab;
use crate::scenario::{LearnerKind, MemoryKind, Profile};

/// The scenario a run ran (as the user named it, and its hash), its seed, learner, memory and
/// profile.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunHeader {
    pub scenario: String,
    pub scenario_hash: String,
    pub(crate) seed: u64,
    pub(crate) learner: LearnerKind,
    pub(crate) memory: MemoryKind,
    pub(crate) profile: Profile,
}

impl RunHeader {
    /// The header of `lab`'s run.
    pub(crate) fn of(lab: &Lab) -> Self {
        let setup = lab.setup();
        Self {
            scenario: setup.source.clone(),
            scenario_hash: setup.hash.clone(),
            seed: setup.seed(),
            learner: setup.learner(),
            memory: setup.memory(),
            profile: setup.profile(),
        }
    }
}
