//! The reference simulator's greedy-visit row update: every value of a state rewritten from its
//! stored reward and its successors' best value. The fast form reads the successor sets of the
//! pairs that have one only; the plain form reads every pair's set.

use super::WorkingMemory;
use crate::ids::StateId;
use crate::memory::row::{successor_best, successor_max, write_keeping_max};

/// Rows up to this many actions take the fast form (one bit per action in `linked`).
const FAST_ACTIONS: usize = 8;

impl WorkingMemory {
    /// Rewrites every value of `state` in action order: Q(s, a) becomes `update(Q(s, a), its
    /// stored reward, the largest value of any state that followed (s, a))`, each pair seeing the
    /// writes before it (a state may follow itself). The same as a `set_value` per action from
    /// `value`, `stored_reward` and `max_over_successors`, with the row looked up once and the
    /// pairs never followed (most of a row) told by the state's mask, not by their sets. The
    /// successors' best is found by comparisons, not `f64::max`: it may be a zero of the other
    /// sign than the plain form's, which Q-learning's update does not pass on.
    pub(crate) fn update_row(&mut self, state: StateId, mut update: impl FnMut(f64, f64, f64) -> f64) {
        let (s, n) = (state.index(), self.num_actions);
        let pairs = s * n..s * n + n;
        let (Some(row), Some(rewards), Some(sets), Some(&linked), true) = (
            self.values.get_mut(pairs.clone()),
            self.rewards.get(pairs.clone()),
            self.successors.get(pairs),
            self.linked.get(s),
            // A table whose writes all fold again keeps to the plain form.
            n <= FAST_ACTIONS && !self.refold_always,
        ) else {
            self.update_row_in_order(state, update);
            return;
        };
        for a in 0..n {
            // The three slices hold the row's `n` pairs, so `a` is in all of them.
            let m = if linked & (1 << a) != 0 { successor_best(&sets[a], &self.row_max) } else { 0.0 };
            let Some(max) = self.row_max.get_mut(s) else { return };
            write_keeping_max(row, max, a, update(row[a], rewards[a], m), false);
        }
        self.touch(s);
    }

    /// [`WorkingMemory::update_row`] in its plain form: every pair's successor set folded.
    pub(crate) fn update_row_in_order(&mut self, state: StateId, mut update: impl FnMut(f64, f64, f64) -> f64) {
        let (s, n) = (state.index(), self.num_actions);
        let pairs = s * n..s * n + n;
        let Some(row) = self.values.get_mut(pairs.clone()) else { return };
        let (rewards, successors) = (self.rewards.get(pairs.clone()), self.successors.get(pairs));
        for a in 0..n {
            // The three slices hold the row's `n` pairs, so `a` is in all of them.
            let m = successors.map_or(0.0, |sets| successor_max(&sets[a], &self.row_max));
            let r = rewards.map_or(0.0, |r| r[a]);
            let Some(max) = self.row_max.get_mut(s) else { return };
            write_keeping_max(row, max, a, update(row[a], r, m), self.refold_always);
        }
        self.touch(s);
    }
}
