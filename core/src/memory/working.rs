//! One agent's working memory: an action per state, and for Q-learning a row of values per
//! state with its maximum kept current, the latest rewards and the successors seen.

use super::row::{copy_range, fold_max, for_each_run, successor_max, tie_mask, write_keeping_max};
use super::{ActionMask, PairOrigin, TableKind};
use crate::ids::{ActionId, StateId};

mod row_update;

/// Marks a state that has no action yet.
const UNSET: u8 = u8::MAX;

/// One agent's working memory: an action per known state, and Q-values for learners that keep
/// them.
#[derive(Debug)]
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
    /// Per state, bit `a` set once the pair (state, a) has a successor (linked tables, actions
    /// below 8): a row update reads only those pairs' sets.
    linked: Vec<u8>,
    num_actions: usize,
    known: usize,
    /// Per state, one bit: set once any of the state's rows is written. A state without it still
    /// holds what [`WorkingMemory::new`] put there, so copies between tables copy only the states
    /// either side touched.
    touched: Vec<u64>,
    /// Set once a value was written outside its state's row (no learner does): the row it landed
    /// in keeps its old maximum, so from then on every write folds its row again.
    refold_always: bool,
}

impl WorkingMemory {
    /// An empty table.
    pub fn new(states: usize, num_actions: usize, kind: TableKind) -> Self {
        let pairs = states * num_actions;
        let (values, row_max) = match kind {
            TableKind::Actions => (Vec::new(), Vec::new()),
            _ => (vec![0.0; pairs], vec![0.0; states]),
        };
        let (rewards, successors, linked) = match kind {
            TableKind::LinkedValues => (vec![0.0; pairs], vec![[0u64; 4]; pairs], vec![0; states]),
            _ => (Vec::new(), Vec::new(), Vec::new()),
        };
        Self {
            actions: vec![UNSET; states],
            origins: vec![PairOrigin::Random; states],
            values,
            row_max,
            rewards,
            successors,
            linked,
            num_actions,
            known: 0,
            touched: vec![0; states.div_ceil(64)],
            refold_always: false,
        }
    }

    fn pair(&self, state: StateId, action: ActionId) -> usize {
        state.index() * self.num_actions + action.index()
    }

    /// Notes that a row of state `s` was written.
    fn touch(&mut self, s: usize) {
        if let Some(word) = self.touched.get_mut(s / 64) {
            *word |= 1 << (s % 64);
        }
    }

    /// Notes that the pair (state, action) was written: a row of `state`, or for an action past
    /// the row's end (no learner makes one) of the state the slot belongs to.
    fn touch_pair(&mut self, state: StateId, action: ActionId) {
        let row = if action.index() < self.num_actions {
            state.index()
        } else {
            self.pair(state, action).checked_div(self.num_actions).unwrap_or(0)
        };
        self.touch(row);
    }

    /// Q(s, a); 0 for tables without values.
    pub fn value(&self, state: StateId, action: ActionId) -> f64 {
        self.values.get(self.pair(state, action)).copied().unwrap_or(0.0)
    }

    /// Sets Q(s, a) and keeps the row's maximum current: equal, bit for bit, to folding the
    /// row again ([`fold_max`]), which is only done when the write may have moved it.
    pub fn set_value(&mut self, state: StateId, action: ActionId, value: f64) {
        if action.index() >= self.num_actions {
            self.set_value_past_row(state, action, value);
            return;
        }
        let (s, start) = (state.index(), state.index() * self.num_actions);
        let (Some(row), Some(max)) = (self.values.get_mut(start..start + self.num_actions), self.row_max.get_mut(s))
        else {
            return;
        };
        write_keeping_max(row, max, action.index(), value, self.refold_always);
        self.touch(s);
    }

    /// A write past the end of a row (no learner makes one) lands in a later row, whose maximum
    /// it leaves as it was, so that maximum need not be its fold any more: from now on every
    /// write folds its row again, as all writes once did.
    #[cold]
    fn set_value_past_row(&mut self, state: StateId, action: ActionId, value: f64) {
        let i = self.pair(state, action);
        let Some(slot) = self.values.get_mut(i) else { return };
        *slot = value;
        self.refold_always = true;
        let row = fold_max(self.values(state));
        if let Some(m) = self.row_max.get_mut(state.index()) {
            *m = row;
        }
        self.touch_pair(state, action);
        self.touch(state.index());
    }

    /// max over actions of Q(s, ·) (0 for a state never met: its row is all zeros).
    pub(crate) fn max_value(&self, state: StateId) -> f64 {
        self.row_max.get(state.index()).copied().unwrap_or(0.0)
    }

    /// [`WorkingMemory::max_value`] when it is the fold of the state's row itself: always, unless
    /// a value was once written past a row's end (which leaves that row's maximum behind).
    pub(crate) fn folded_max(&self, state: StateId) -> Option<f64> {
        (!self.refold_always).then(|| self.max_value(state))
    }

    pub fn stored_reward(&self, state: StateId, action: ActionId) -> f64 {
        self.rewards.get(self.pair(state, action)).copied().unwrap_or(0.0)
    }

    pub fn set_stored_reward(&mut self, state: StateId, action: ActionId, reward: f64) {
        let i = self.pair(state, action);
        if let Some(slot) = self.rewards.get_mut(i) {
            *slot = reward;
            self.touch_pair(state, action);
        }
    }

    /// Records that `next` followed the pair (state, action).
    pub fn link_successor(&mut self, state: StateId, action: ActionId, next: StateId) {
        let i = self.pair(state, action);
        if let Some(set) = self.successors.get_mut(i) {
            let n = next.index() & 255;
            set[n / 64] |= 1 << (n % 64);
            if action.index() < self.num_actions.min(8) {
                if let Some(mask) = self.linked.get_mut(state.index()) {
                    *mask |= 1 << action.0;
                }
            } else {
                self.link_past_row(i);
            }
            self.touch_pair(state, action);
        }
    }

    /// Marks pair slot `i`, linked by an action at or past its row's end (rows of more than 8
    /// actions, or a pair no learner makes), in its own row's mask.
    #[cold]
    fn link_past_row(&mut self, i: usize) {
        let (row, a) = (i / self.num_actions, i % self.num_actions);
        if let (Some(mask), true) = (self.linked.get_mut(row), a < 8) {
            *mask |= 1 << a;
        }
    }

    /// The largest value of any state that ever followed (state, action); 0 if none did.
    pub fn max_over_successors(&self, state: StateId, action: ActionId) -> f64 {
        self.successors.get(self.pair(state, action)).map_or(0.0, |set| successor_max(set, &self.row_max))
    }

    pub(crate) fn set_origin(&mut self, state: StateId, origin: PairOrigin) {
        if let Some(o) = self.origins.get_mut(state.index()) {
            *o = origin;
            self.touch(state.index());
        }
    }

    pub fn states(&self) -> usize {
        self.actions.len()
    }

    pub(crate) fn num_actions(&self) -> usize {
        self.num_actions
    }

    /// Number of known states (pairs).
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.known
    }

    #[cfg(test)]
    pub(crate) fn is_empty(&self) -> bool {
        self.known == 0
    }

    pub(crate) fn is_known(&self, state: StateId) -> bool {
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
            self.touch(i);
        }
    }

    /// Makes `state`'s pair what it is in `other` (a table of the same shape): its action, origin,
    /// Q-row, stored rewards and successors, known or unknown alike. The unit a driver restores
    /// when it asks what an earlier pair would have done.
    pub fn restore_state_from(&mut self, other: &WorkingMemory, state: StateId) {
        let i = state.index();
        let (Some(&theirs), Some(&was)) = (other.actions.get(i), self.actions.get(i)) else { return };
        match (was == UNSET, theirs == UNSET) {
            (true, false) => self.known += 1,
            (false, true) => self.known -= 1,
            _ => {}
        }
        self.actions[i] = theirs;
        if let Some(&o) = other.origins.get(i) {
            self.origins[i] = o;
        }
        let row = i * self.num_actions..(i + 1) * self.num_actions;
        for (mine, theirs) in [(&mut self.values, &other.values), (&mut self.rewards, &other.rewards)] {
            if let (Some(to), Some(from)) = (mine.get_mut(row.clone()), theirs.get(row.clone())) {
                to.copy_from_slice(from);
            }
        }
        if let (Some(to), Some(from)) = (self.successors.get_mut(row.clone()), other.successors.get(row)) {
            to.copy_from_slice(from);
        }
        if let (Some(to), Some(from)) = (self.linked.get_mut(i), other.linked.get(i)) {
            *to = *from;
        }
        if let (Some(to), Some(from)) = (self.row_max.get_mut(i), other.row_max.get(i)) {
            *to = *from;
        }
        // The row now differs from a new table's wherever either table had written it.
        self.touch(i);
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

    pub(crate) fn has_values(&self) -> bool {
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
        // A mask holds 8 actions: a longer row shows its first 8.
        tie_mask(row.get(..8).unwrap_or(row), fold_max(row)) as ActionMask
    }
}

impl Clone for WorkingMemory {
    fn clone(&self) -> Self {
        Self {
            actions: self.actions.clone(),
            origins: self.origins.clone(),
            values: self.values.clone(),
            row_max: self.row_max.clone(),
            rewards: self.rewards.clone(),
            successors: self.successors.clone(),
            linked: self.linked.clone(),
            num_actions: self.num_actions,
            known: self.known,
            touched: self.touched.clone(),
            refold_always: self.refold_always,
        }
    }

    /// Makes `self` equal to `source` in place. Between tables of one shape only the states
    /// either one touched are copied: every other state holds a new table's rows in both.
    fn clone_from(&mut self, source: &Self) {
        let same_shape = self.num_actions == source.num_actions
            && self.actions.len() == source.actions.len()
            && self.values.len() == source.values.len()
            && self.rewards.len() == source.rewards.len()
            && self.successors.len() == source.successors.len()
            && self.linked.len() == source.linked.len()
            && self.touched.len() == source.touched.len();
        if !same_shape {
            *self = source.clone();
            return;
        }
        let n = self.num_actions;
        for_each_run(&self.touched, &source.touched, |start, end| {
            copy_range(&mut self.actions, &source.actions, start, end);
            copy_range(&mut self.origins, &source.origins, start, end);
            copy_range(&mut self.row_max, &source.row_max, start, end);
            copy_range(&mut self.values, &source.values, start * n, end * n);
            copy_range(&mut self.rewards, &source.rewards, start * n, end * n);
            copy_range(&mut self.successors, &source.successors, start * n, end * n);
            copy_range(&mut self.linked, &source.linked, start, end);
        });
        self.touched.copy_from_slice(&source.touched);
        self.known = source.known;
        self.refold_always = source.refold_always;
    }
}

/// Equality of what the tables hold (which states were touched, which pairs have successors, and
/// whether writes fold again, is bookkeeping: tables of equal contents go on alike).
impl PartialEq for WorkingMemory {
    fn eq(&self, other: &Self) -> bool {
        self.actions == other.actions
            && self.origins == other.origins
            && self.values == other.values
            && self.row_max == other.row_max
            && self.rewards == other.rewards
            && self.successors == other.successors
            && self.num_actions == other.num_actions
            && self.known == other.known
    }
}

#[cfg(test)]
mod tests;
