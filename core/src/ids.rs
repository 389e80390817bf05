//! Small integer ids used throughout the engine.

use serde::Serialize;

/// A state of one agent, as the domain numbers it (a dense index into the policy tables).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct StateId(pub u16);

/// An action, as the domain numbers it (its position in the canonical action order).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct ActionId(pub u8);

/// One agent (UAV, or the single LO*TZ agent).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct AgentId(pub u8);

/// A subtask, as its position in the domain's subtask list.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct SubtaskId(pub u8);

macro_rules! index_conversions {
    ($($ty:ident),*) => {$(
        impl $ty {
            /// The id as an index into dense tables.
            pub fn index(self) -> usize {
                usize::from(self.0)
            }
        }
    )*};
}
index_conversions!(StateId, ActionId, AgentId, SubtaskId);
