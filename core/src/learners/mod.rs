//! Learners: how agents pick actions and change their working memory.

pub mod ea;
pub mod qlearning;

pub use ea::{DecisionCounters, EaActor, EaParams, MutationDraw};
pub use qlearning::{ExploitTest, QActor, QParams, QTrace, QUpdate, TriedCount, TriedPairs};

/// Per-state marks of the running episode, one byte per state and agent.
pub mod marks {
    /// The state was met (and, for the EA, its mutation decided) in this episode.
    pub const DECIDED: u8 = 1;
    /// A mutation fired on the state's pair.
    pub const MUTATED: u8 = 2;
    /// The pair's action now differs from the one the episode started with.
    pub const CHANGED: u8 = 4;
    /// The new action was drawn from long-term memory.
    pub const FROM_LTM: u8 = 8;
    /// The state was unknown and got a random action.
    pub const NEW: u8 = 16;
}
