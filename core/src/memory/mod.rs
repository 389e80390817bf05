//! Working memory (the policy an agent acts on) and long-term memory (CLL's store of every
//! layer's pairs). Both are dense tables indexed by state id.

use serde::Serialize;

mod long_term;
mod row;
mod working;

pub(crate) use long_term::LongTermMemory;
pub(crate) use row::tie_mask;
pub use working::WorkingMemory;

/// Where the action of a pair came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PairOrigin {
    /// Drawn at random when the state was first met.
    Random,
    /// Redrawn by a mutation (EA) or moved by an update (Q-learning).
    Mutation,
    /// Reintroduced from long-term memory.
    LongTerm,
    /// Written by the scenario's initial policy.
    Given,
}

/// The set of actions a pair stands for, as a bit mask (bit `a` for action `a`): one action for
/// the EA, the arg-max set for Q-learning. 0 means the state is unknown.
pub type ActionMask = u8;

/// What a working memory keeps per state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableKind {
    /// One action per state (the EA).
    Actions,
    /// A row of Q-values per state.
    Values,
    /// Q-values plus, per pair, the latest reward and every successor state seen (the reference
    /// simulator's Q-learning).
    LinkedValues,
}
