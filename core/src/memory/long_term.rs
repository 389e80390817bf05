//! Long-term memory: CLL's store of the pairs of every layer, per state and agent.

use serde::Serialize;

use super::WorkingMemory;
use crate::ids::{ActionId, StateId};

/// One stored pair of long-term memory.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LtmEntry {
    pub action: ActionId,
    /// The layer (0-based) at whose end the pair was stored.
    pub layer: u16,
    /// The pair's Q-value when stored (0 for the EA).
    pub value: f64,
}

/// One agent's long-term memory: per state, a multiset of stored pairs (duplicates kept).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LongTermMemory {
    entries: Vec<Vec<LtmEntry>>,
    total: usize,
}

impl LongTermMemory {
    pub(crate) fn new(states: usize) -> Self {
        Self { entries: vec![Vec::new(); states], total: 0 }
    }

    /// Appends the pairs of every known state at the end of `layer`: the state's action, or its
    /// arg-max set. A state whose actions are all equally good holds no knowledge and is skipped.
    pub(crate) fn store_layer(&mut self, memory: &WorkingMemory, layer: u16) {
        for state in memory.known_states() {
            let mask = memory.pair_mask(state);
            if mask.count_ones() as usize >= memory.num_actions() {
                continue;
            }
            let values = memory.values(state);
            let Some(slot) = self.entries.get_mut(state.index()) else {
                continue;
            };
            for a in (0..memory.num_actions() as u8).filter(|a| mask & (1 << a) != 0) {
                let value = values.get(usize::from(a)).copied().unwrap_or(0.0);
                slot.push(LtmEntry { action: ActionId(a), layer, value });
                self.total += 1;
            }
        }
    }

    /// The stored pairs of a state, oldest first.
    pub fn entries(&self, state: StateId) -> &[LtmEntry] {
        self.entries.get(state.index()).map_or(&[], Vec::as_slice)
    }

    /// All stored pairs.
    pub fn len(&self) -> usize {
        self.total
    }

    pub fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// States with at least one stored pair, in increasing order.
    pub fn states(&self) -> impl Iterator<Item = StateId> + '_ {
        self.entries.iter().enumerate().filter(|(_, e)| !e.is_empty()).map(|(s, _)| StateId(s as u16))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::memory::{PairOrigin, TableKind};

    #[test]
    fn long_term_memory_keeps_duplicates_and_skips_flat_rows() {
        let mut wm = WorkingMemory::new(3, 2, TableKind::Actions);
        wm.set(StateId(0), ActionId(1), PairOrigin::Random);
        let mut ltm = LongTermMemory::new(3);
        ltm.store_layer(&wm, 0);
        ltm.store_layer(&wm, 1);
        assert_eq!(ltm.entries(StateId(0)).len(), 2);
        assert_eq!(ltm.entries(StateId(0))[1].layer, 1);
        assert_eq!(ltm.len(), 2);

        let mut q = WorkingMemory::new(1, 2, TableKind::Values);
        q.set(StateId(0), ActionId(0), PairOrigin::Random);
        let mut ltm = LongTermMemory::new(1);
        ltm.store_layer(&q, 0);
        assert!(ltm.is_empty(), "equal values hold no knowledge");
    }
}
