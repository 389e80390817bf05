//! Working memory (the policy an agent acts on) and long-term memory (CLL's store of every
//! layer's pairs). Both are dense tables indexed by state id.

use serde::Serialize;

use crate::ids::{ActionId, StateId};

/// Marks a state that has no action yet.
const UNSET: u8 = u8::MAX;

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

/// The most actions a domain may have (masks are 8 bits wide).
pub const MAX_ACTIONS: usize = 8;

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

/// One agent's working memory: an action per known state, and Q-values for learners that keep
/// them.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkingMemory {
    actions: Vec<u8>,
    origins: Vec<PairOrigin>,
    values: Vec<f64>,
    /// Per state, the largest of its values (kept in step with `values`).
    row_max: Vec<f64>,
    /// Per pair, the latest reward (linked tables only).
    rewards: Vec<f64>,
    /// Per pair, the set of successor states as a 256-bit set (linked tables only).
    successors: Vec<[u64; 4]>,
    num_actions: usize,
    known: usize,
}

impl WorkingMemory {
    /// An empty table.
    pub fn new(states: usize, num_actions: usize, kind: TableKind) -> Self {
        let pairs = states * num_actions;
        let (values, row_max) = match kind {
            TableKind::Actions => (Vec::new(), Vec::new()),
            _ => (vec![0.0; pairs], vec![0.0; states]),
        };
        let (rewards, successors) = match kind {
            TableKind::LinkedValues => (vec![0.0; pairs], vec![[0u64; 4]; pairs]),
            _ => (Vec::new(), Vec::new()),
        };
        Self {
            actions: vec![UNSET; states],
            origins: vec![PairOrigin::Random; states],
            values,
            row_max,
            rewards,
            successors,
            num_actions,
            known: 0,
        }
    }

    fn pair(&self, state: StateId, action: ActionId) -> usize {
        state.index() * self.num_actions + action.index()
    }

    /// Q(s, a); 0 for tables without values.
    pub fn value(&self, state: StateId, action: ActionId) -> f64 {
        self.values.get(self.pair(state, action)).copied().unwrap_or(0.0)
    }

    /// Sets Q(s, a) and keeps the row's maximum current.
    pub fn set_value(&mut self, state: StateId, action: ActionId, value: f64) {
        let i = self.pair(state, action);
        if let Some(slot) = self.values.get_mut(i) {
            *slot = value;
            let row = self.values(state).iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if let Some(m) = self.row_max.get_mut(state.index()) {
                *m = row;
            }
        }
    }

    /// max over actions of Q(s, ·) (0 for a state never met: its row is all zeros).
    pub fn max_value(&self, state: StateId) -> f64 {
        self.row_max.get(state.index()).copied().unwrap_or(0.0)
    }

    pub fn stored_reward(&self, state: StateId, action: ActionId) -> f64 {
        self.rewards.get(self.pair(state, action)).copied().unwrap_or(0.0)
    }

    pub fn set_stored_reward(&mut self, state: StateId, action: ActionId, reward: f64) {
        let i = self.pair(state, action);
        if let Some(slot) = self.rewards.get_mut(i) {
            *slot = reward;
        }
    }

    /// Records that `next` followed the pair (state, action).
    pub fn link_successor(&mut self, state: StateId, action: ActionId, next: StateId) {
        let i = self.pair(state, action);
        if let Some(set) = self.successors.get_mut(i) {
            let n = next.index() & 255;
            set[n / 64] |= 1 << (n % 64);
        }
    }

    /// The largest value of any state that ever followed (state, action); 0 if none did.
    pub fn max_over_successors(&self, state: StateId, action: ActionId) -> f64 {
        let Some(set) = self.successors.get(self.pair(state, action)) else { return 0.0 };
        let mut best: Option<f64> = None;
        for (w, &word) in set.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let s = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let v = self.row_max.get(s).copied().unwrap_or(0.0);
                best = Some(best.map_or(v, |b: f64| b.max(v)));
            }
        }
        best.unwrap_or(0.0)
    }

    pub fn set_origin(&mut self, state: StateId, origin: PairOrigin) {
        if let Some(o) = self.origins.get_mut(state.index()) {
            *o = origin;
        }
    }

    pub fn states(&self) -> usize {
        self.actions.len()
    }

    pub fn num_actions(&self) -> usize {
        self.num_actions
    }

    /// Number of known states (pairs).
    pub fn len(&self) -> usize {
        self.known
    }

    pub fn is_empty(&self) -> bool {
        self.known == 0
    }

    pub fn is_known(&self, state: StateId) -> bool {
        self.actions.get(state.index()).is_some_and(|&a| a != UNSET)
    }

    /// The action stored for a state, if it is known.
    pub fn action(&self, state: StateId) -> Option<ActionId> {
        match self.actions.get(state.index()) {
            Some(&a) if a != UNSET => Some(ActionId(a)),
            _ => None,
        }
    }

    pub fn origin(&self, state: StateId) -> Option<PairOrigin> {
        self.action(state).and(self.origins.get(state.index()).copied())
    }

    /// Stores `action` for `state` (making the state known).
    pub fn set(&mut self, state: StateId, action: ActionId, origin: PairOrigin) {
        let i = state.index();
        if let (Some(slot), Some(o)) = (self.actions.get_mut(i), self.origins.get_mut(i)) {
            if *slot == UNSET {
                self.known += 1;
            }
            *slot = action.0;
            *o = origin;
        }
    }

    /// The known states in increasing order.
    pub fn known_states(&self) -> impl Iterator<Item = StateId> + '_ {
        self.actions.iter().enumerate().filter(|(_, a)| **a != UNSET).map(|(s, _)| StateId(s as u16))
    }

    /// Q-values of a state (empty for tables without values).
    pub fn values(&self, state: StateId) -> &[f64] {
        let start = state.index() * self.num_actions;
        self.values.get(start..start + self.num_actions).unwrap_or(&[])
    }

    pub fn has_values(&self) -> bool {
        !self.values.is_empty()
    }

    /// The pair of a state as an action mask: the stored action, or for tables with values the
    /// set of actions whose value is maximal. 0 for an unknown state.
    pub fn pair_mask(&self, state: StateId) -> ActionMask {
        let Some(action) = self.action(state) else {
            return 0;
        };
        if !self.has_values() {
            return 1 << action.0;
        }
        let row = self.values(state);
        let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        row.iter().enumerate().filter(|(_, v)| **v == best).fold(0, |mask, (a, _)| mask | (1 << a))
    }
}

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
    pub fn new(states: usize) -> Self {
        Self { entries: vec![Vec::new(); states], total: 0 }
    }

    /// Appends the pairs of every known state at the end of `layer`: the state's action, or its
    /// arg-max set. A state whose actions are all equally good holds no knowledge and is skipped.
    pub fn store_layer(&mut self, memory: &WorkingMemory, layer: u16) {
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

    #[test]
    fn a_table_knows_only_what_was_set() {
        let mut wm = WorkingMemory::new(4, 2, TableKind::Actions);
        assert!(wm.is_empty());
        wm.set(StateId(2), ActionId(1), PairOrigin::Random);
        wm.set(StateId(2), ActionId(0), PairOrigin::Mutation);
        assert_eq!(wm.len(), 1);
        assert_eq!(wm.action(StateId(2)), Some(ActionId(0)));
        assert_eq!(wm.origin(StateId(2)), Some(PairOrigin::Mutation));
        assert_eq!(wm.action(StateId(1)), None);
        assert_eq!(wm.pair_mask(StateId(2)), 0b01);
        assert_eq!(wm.known_states().collect::<Vec<_>>(), vec![StateId(2)]);
    }

    #[test]
    fn q_tables_pair_is_the_arg_max_set() {
        let mut wm = WorkingMemory::new(2, 3, TableKind::Values);
        wm.set(StateId(0), ActionId(0), PairOrigin::Random);
        for (a, v) in [0.5, 0.1, 0.5].into_iter().enumerate() {
            wm.set_value(StateId(0), ActionId(a as u8), v);
        }
        assert_eq!(wm.max_value(StateId(0)), 0.5);
        assert_eq!(wm.pair_mask(StateId(0)), 0b101);
    }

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
