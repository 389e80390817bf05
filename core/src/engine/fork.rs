//! Forking a run at its final layer's start: runs that differ only in what the final layer does
//! (LL or CLL, CLL's long-term-memory probability T) are the same run until then, so a sweep
//! runs that prefix once and forks it into each of them.
//!
//! Before the final layer the two memories differ only in bookkeeping: CLL stores every
//! non-final layer's policy in long-term memory, and a learner that merges long-term memory
//! (Q-learning averages the stored values back) does so at the penultimate layer's end; nothing
//! read during those layers depends on it (the learners draw from long-term memory in the final
//! layer only, and storing draws no random numbers). A prefix therefore runs as LL and keeps each non-final layer's tables; a
//! fork into CLL replays the stores and the averaging from them, into the present state, the
//! layer ends' records and the pinned checkpoints, so that the fork is exactly the engine the
//! other run would be at that moment (`tests/it/sweep.rs` and the tests below compare them).

use std::sync::Arc;

use super::Engine;
use super::saved::Tier;
use super::setup::Setup;
use crate::domains::Domain;
use crate::learners::AnyLearner;
/// Why a run cannot be forked into another.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ForkRefused {
    #[error("only a prefix (keep_prefix) can be forked")]
    NotAPrefix,
    #[error("a prefix forks at its final layer's start only")]
    NotAtFinalLayerStart,
    #[error("a prefix that was navigated cannot be forked")]
    Navigated,
    /// The two scenarios (as their sources name them) differ before the final layer.
    #[error("{0} and {1} differ before the final layer")]
    Differ(String, String),
}

impl From<ForkRefused> for crate::error::Error {
    /// A fork the lab asked for and its own state refuses: the lab's doing, not the input's.
    fn from(refused: ForkRefused) -> Self {
        Self::Internal(refused.to_string())
    }
}
use crate::memory::{LongTermMemory, WorkingMemory};
use crate::scenario::{MemoryKind, Scenario};

/// Whether runs of `a` and `b` are the same run until the final layer's start: the scenarios
/// are equal but for the memory and the long-term-memory probability.
pub fn same_prefix(a: &Scenario, b: &Scenario) -> bool {
    let b = Scenario { memory: a.memory, ltm_probability: a.ltm_probability, ..b.clone() };
    *a == b
}

impl<D: Domain> Engine<D> {
    /// Makes this run a prefix to fork: until its final layer it runs as LL and keeps every
    /// non-final layer's tables. Call it at the run's start.
    pub(crate) fn keep_prefix(&mut self) {
        self.prefix_tables = Some(Vec::new());
    }

    /// Runs to the final layer's start (a prefix's fork point).
    pub(crate) fn run_to_final_layer(&mut self) {
        while !self.core.position.finished && !self.is_final_layer() {
            self.run_episode();
        }
    }

    /// This prefix, at its final layer's start, as the run of `setup` would be at that moment.
    /// Refused unless this is a prefix at that moment (no navigation checkpoints) and `setup`
    /// differs from its own only in what the final layer does ([`same_prefix`]).
    pub(crate) fn fork(&self, setup: Setup) -> Result<Self, ForkRefused> {
        let tables = self.prefix_tables.as_ref().ok_or(ForkRefused::NotAPrefix)?;
        let at_start = !self.core.position.finished
            && !self.core.position.in_episode
            && self.is_final_layer()
            && self.core.position.layer_episode == 0;
        if !at_start {
            return Err(ForkRefused::NotAtFinalLayerStart);
        }
        if self.timeline.ahead.is_some() || self.timeline.checkpoints.iter().any(|c| c.tier != Tier::Pinned) {
            return Err(ForkRefused::Navigated);
        }
        if !same_prefix(&self.setup.scenario, &setup.scenario) {
            return Err(ForkRefused::Differ(crate::text::clean(&self.setup.source), crate::text::clean(&setup.source)));
        }
        let mut fork = self.clone();
        fork.prefix_tables = None;
        if setup.memory() == MemoryKind::Cll {
            fork.replay_stores(tables, setup.rule());
        }
        fork.setup = Arc::new(setup);
        Ok(fork)
    }

    /// What CLL did at every non-final layer end that LL did not: each layer's tables stored
    /// (the present, the layer ends' sizes, and every later layer's pinned start), and for
    /// a learner that merges long-term memory the merge at the penultimate layer's end.
    fn replay_stores(&mut self, tables: &[Vec<WorkingMemory>], learner: &AnyLearner) {
        let merges = learner.kind().merges_long_term();
        let agents = self.core.parent.len();
        let mut ltm = vec![LongTermMemory::new(self.domain.info().states); agents];
        for (layer, layer_tables) in tables.iter().enumerate() {
            let tag = u16::try_from(layer).unwrap_or(u16::MAX);
            for (memory, table) in ltm.iter_mut().zip(layer_tables) {
                memory.store_layer(table, tag);
            }
            if let Some(end) = self.layer_ends.iter_mut().find(|e| e.layer == layer) {
                end.ltm_entries = ltm.iter().map(LongTermMemory::len).collect();
            }
            let final_start = layer + 2 == self.setup.layers.len();
            for checkpoint in self.timeline.checkpoints.iter_mut().filter(|c| c.core.position.layer == layer + 1) {
                checkpoint.core.ltm.clone_from(&ltm);
                if merges && final_start {
                    merge_all(learner, &mut checkpoint.core.parent, &ltm);
                }
            }
        }
        if let Some(last) = tables.last().filter(|_| merges) {
            let penultimate = tables.len() - 1;
            if let Some(end) = self.layer_ends.iter_mut().find(|e| e.layer == penultimate) {
                end.before_averaging = Some(last.clone());
            }
            merge_all(learner, &mut self.core.parent, &ltm);
        }
        self.core.ltm = ltm;
    }
}

fn merge_all(learner: &AnyLearner, parent: &mut [WorkingMemory], ltm: &[LongTermMemory]) {
    for (table, memory) in parent.iter_mut().zip(ltm) {
        learner.merge_long_term(table, memory);
    }
}
