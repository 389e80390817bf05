//! The state of a run that a checkpoint restores, and the small types the engine's files share.

use super::record::{Counters, EpisodeOutcome};
use super::snapshot::Position;
use crate::domains::Domain;
use crate::learners::{QTrace, TriedPairs};
use crate::memory::{LongTermMemory, WorkingMemory};
use crate::rng::Rng;

/// The state a checkpoint restores (everything but the append-only records).
#[derive(Clone, Debug)]
pub(super) struct Core<D: Domain> {
    pub(super) rng: Rng,
    /// Every agent's policy (the EA's parent; Q-learning trains it in place).
    pub(super) parent: Vec<WorkingMemory>,
    /// The copy a learner that [`crate::learners::Learner::TRAINS_COPY`] trains in the running
    /// episode (the EA's offspring).
    pub(super) offspring: Vec<WorkingMemory>,
    pub(super) marks: Vec<Vec<u8>>,
    pub(super) trace: QTrace,
    pub(super) ltm: Vec<LongTermMemory>,
    pub(super) best: Vec<f64>,
    /// Per subtask, how its score in `best` was measured, and how the scores of the last
    /// recorded curve row were.
    pub(super) measured_at: Vec<Measure>,
    pub(super) recorded_measures: Vec<Measure>,
    pub(super) world: D::World,
    pub(super) position: Position,
    pub(super) last: Option<EpisodeOutcome>,
    pub(super) counters: Counters,
    /// Per agent, the pairs the running layer's training decisions took (for learners that
    /// count them; empty otherwise).
    pub(super) tried: Vec<TriedPairs>,
}

/// How a subtask's recorded score was measured, and in which episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Measure {
    Never,
    /// By an evaluation at the end of this episode (or after it, at its layer's end).
    Evaluated(u64),
    /// By this training episode itself (the EA's accepted offspring, Q-learning's episode).
    Trained(u64),
}

/// Scratch space for evaluations on throw-away copies.
#[derive(Clone, Debug)]
pub(super) struct Scratch<D: Domain> {
    pub(super) tables: Vec<WorkingMemory>,
    pub(super) marks: Vec<Vec<u8>>,
    pub(super) trace: QTrace,
    pub(super) world: D::World,
}
