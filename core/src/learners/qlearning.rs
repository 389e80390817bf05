//! Tabular Q-learning, in the textbook form (profile `paper`) and in the reference simulator's
//! form (profile `compat-2014`, REFERENCE-SIM §7.4): an integer-coin exploit test, and on every
//! greedy visit an in-place update of all actions of the state from their stored rewards and
//! every successor state ever seen.
//!
//! One episode (§7.5) trains the policy in place on the layer's subtask, every one accepted, and
//! then every other subtask is played greedily (frozen, or on a learning throw-away copy in
//! `compat-2014`); the training episode's own score and those evaluations are recorded. Each
//! layer counts the distinct pairs its training took. CLL averages stored Q-values back into the
//! table before the final layer (§9.3).
//!
//! Longer than 400 lines: a learner is one file, so this holds Q-learning's whole rule (its
//! chooser in both forms, the averaging, the tried-pair count, its `Learner` implementation) and
//! their tests.

use std::borrow::Cow;

use super::learner::{Change, Episode, Learner, Settings, Training, drive};
use super::marks;
use super::state::{DecisionCounters, ExploitTest, QParams, QTrace, QUpdate, TriedPairs};
use crate::domains::{Chooser, Domain, Watch, Watched};
use crate::ids::{ActionId, AgentId, StateId};
use crate::memory::{LongTermMemory, PairOrigin, TableKind, WorkingMemory, tie_mask};
use crate::rng::Rng;

/// The chooser of one Q-learning episode.
pub struct QActor<'a> {
    pub tables: &'a mut [WorkingMemory],
    pub marks: &'a mut [Vec<u8>],
    pub trace: &'a mut QTrace,
    /// The exploitation parameter ε of this episode (1 = always greedy).
    pub epsilon: f64,
    /// False for frozen evaluations: nothing is written to the tables.
    pub learn: bool,
    pub params: QParams,
    /// In the final layer of CLL (profile `paper`): exploration draws from long-term memory with
    /// this probability.
    pub ltm: Option<(&'a [LongTermMemory], f64)>,
    pub counters: &'a mut DecisionCounters,
    /// Training only: per agent, the pairs the layer's decisions took.
    pub tried: Option<&'a mut [TriedPairs]>,
}

/// A greedy action of a row whose maximum is `max` (the fold of the row): uniform among the
/// actions whose value equals it exactly (a draw only when there is a tie). The ties are found
/// by comparing each value with it: the same ties as [`greedy_by_scan`]'s when the maximum is a
/// number, as the fold passes over NaN and equal values compare equal whatever a zero's sign.
fn greedy(row: &[f64], max: f64, rng: &mut Rng) -> ActionId {
    let mut ties = if max > f64::NEG_INFINITY { tie_mask(row, max) } else { 0 };
    if ties == 0 {
        return greedy_by_scan(row, rng);
    }
    let count = ties.count_ones();
    if count > 1 {
        for _ in 0..rng.below(count) {
            ties &= ties - 1;
        }
    }
    ActionId(ties.trailing_zeros() as u8)
}

/// [`greedy`] in its plain form, from the row alone.
fn greedy_by_scan(row: &[f64], rng: &mut Rng) -> ActionId {
    let (mut best, mut ties, mut first) = (f64::NEG_INFINITY, 0u32, 0usize);
    for (a, &v) in row.iter().enumerate() {
        if v > best {
            (best, ties, first) = (v, 1, a);
        } else if v == best {
            ties += 1;
        }
    }
    if ties > 1 {
        let pick = rng.below(ties) as usize;
        first = row.iter().enumerate().filter(|(_, v)| **v == best).nth(pick).map_or(first, |(a, _)| a);
    }
    ActionId(first as u8)
}

impl QActor<'_> {
    /// The exploit test; certain outcomes (ε ≤ 0 or ε ≥ 1) draw nothing.
    fn exploit(&self, rng: &mut Rng) -> bool {
        if self.epsilon <= 0.0 || self.epsilon >= 1.0 {
            return self.epsilon >= 1.0;
        }
        match self.params.exploit {
            ExploitTest::Fair => rng.chance(self.epsilon),
            // randint(0, 1) <= ε with 0 < ε < 1 holds exactly when the integer is 0.
            ExploitTest::IntegerCoin => rng.below(2) == 0,
        }
    }

    /// The one-step update of the agent's last pair when the episode has ended: no successor, so
    /// no bootstrap.
    fn settle(&mut self, agent: usize) {
        let (Some(Some((s, a))), Some(reward)) =
            (self.trace.last.get(agent).copied(), self.trace.reward.get_mut(agent).and_then(Option::take))
        else {
            return;
        };
        let Some(table) = self.tables.get_mut(agent) else { return };
        let q = table.value(s, a);
        table.set_value(s, a, q + self.params.alpha * (reward - q));
    }
}

/// The reference's greedy-visit update (REFERENCE-SIM §7.4): every action of `s`, in canonical
/// order and in place, from its stored reward and the best value of any successor ever seen.
/// The arithmetic order (γ·m, + r, − Q, · α, Q +) is the reference's, so exact ties stay ties.
pub fn update_all_actions(table: &mut WorkingMemory, s: StateId, alpha: f64, gamma: f64) {
    table.update_row(s, |q, r, m| greedy_visit_value(q, r, m, alpha, gamma));
}

/// A pair's value after the greedy-visit update, from its value `q`, stored reward `r` and best
/// successor value `m`.
fn greedy_visit_value(q: f64, r: f64, m: f64, alpha: f64, gamma: f64) -> f64 {
    q + alpha * ((gamma * m + r) - q)
}

impl Chooser for QActor<'_> {
    fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        let k = agent.index();
        let compat = self.params.update == QUpdate::AllActions;
        let (alpha, gamma) = (self.params.alpha, self.params.gamma);
        let exploit = self.exploit(rng);
        let Some(table) = self.tables.get_mut(k) else { return ActionId(0) };
        let last = self.trace.last.get(k).copied().flatten();
        if self.learn {
            if !table.is_known(state) {
                table.set(state, ActionId(0), PairOrigin::Random);
                self.counters.random_actions += 1;
            }
            if !compat {
                // The previous pair's one-step update, now that its successor is known.
                if let (Some((s, a)), Some(r)) = (last, self.trace.reward.get_mut(k).and_then(Option::take)) {
                    let q = table.value(s, a);
                    table.set_value(s, a, q + alpha * (r + gamma * table.max_value(state) - q));
                }
            }
        }
        let action = if exploit {
            if self.learn && compat {
                update_all_actions(table, state, alpha, gamma);
            }
            if table.is_known(state) {
                match table.folded_max(state) {
                    Some(max) => greedy(table.values(state), max, rng),
                    None => greedy_by_scan(table.values(state), rng),
                }
            } else {
                // An unseen state's values are all 0: every action ties.
                ActionId(rng.below(table.num_actions() as u32) as u8)
            }
        } else {
            let stored = self.ltm.and_then(|(ltm, p)| Some((ltm.get(k)?.entries(state), p)));
            match stored {
                Some((entries, p)) if !entries.is_empty() && rng.chance(p) => {
                    self.counters.ltm_draws += 1;
                    if let Some(m) = self.marks.get_mut(k).and_then(|m| m.get_mut(state.index())) {
                        *m |= marks::FROM_LTM;
                    }
                    entries[rng.index(entries.len())].action
                }
                _ => ActionId(rng.below(table.num_actions() as u32) as u8),
            }
        };
        if self.learn
            && compat
            && let Some((ps, pa)) = last
        {
            table.link_successor(ps, pa, state);
        }
        if let Some(slot) = self.trace.last.get_mut(k) {
            *slot = Some((state, action));
        }
        if let Some(tried) = self.tried.as_deref_mut().and_then(|t| t.get_mut(k)) {
            tried.mark(state, action);
        }
        if let Some(m) = self.marks.get_mut(k).and_then(|m| m.get_mut(state.index())) {
            *m |= marks::DECIDED;
        }
        action
    }

    fn reward(&mut self, agent: AgentId, reward: f64) {
        if !self.learn {
            return;
        }
        let k = agent.index();
        match self.params.update {
            QUpdate::AllActions => {
                if let (Some(Some((s, a))), Some(table)) = (self.trace.last.get(k).copied(), self.tables.get_mut(k)) {
                    table.set_stored_reward(s, a, reward);
                }
            }
            QUpdate::OneStep => {
                if let Some(slot) = self.trace.reward.get_mut(k) {
                    *slot = Some(reward);
                }
            }
        }
    }

    fn finish_episode(&mut self) {
        if self.learn && self.params.update == QUpdate::OneStep {
            for k in 0..self.tables.len() {
                self.settle(k);
            }
        }
    }
}

/// Q-learning as a [`Learner`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QLearning {
    params: QParams,
    ltm_probability: f64,
    evaluation_learns: bool,
    samples_long_term: bool,
    reads_updated_rows: bool,
}

impl QLearning {
    /// The exploitation parameter of a training episode (REFERENCE-SIM §7.5): the layer's fixed
    /// value or k / G, and 1 on the layer's last episode.
    fn epsilon(training: &Training) -> f64 {
        let (k, episodes) = (training.layer_episode, training.layer_episodes);
        if k + 1 >= episodes { 1.0 } else { training.epsilon.unwrap_or(k as f64 / episodes as f64) }
    }
}

impl Learner for QLearning {
    const TRAINS_COPY: bool = false;
    const EXPLORES_IN_TRAINING: bool = true;
    const REEVALUATES_AT_LAYER_END: bool = false;
    const COUNTS_TRIED_PAIRS: bool = true;
    const MUTATES: bool = false;
    const TAKES_INITIAL_POLICY: bool = false;
    const MERGES_LONG_TERM: bool = true;
    const CHANGE: Change = Change::ValueUpdate;

    fn new(settings: &Settings) -> Self {
        Self {
            params: settings.q,
            ltm_probability: settings.ltm_probability,
            evaluation_learns: settings.evaluation_learns,
            samples_long_term: settings.q_samples_long_term,
            reads_updated_rows: settings.q_reads_updated_rows,
        }
    }

    fn table_kind(&self) -> TableKind {
        match self.params.update {
            QUpdate::OneStep => TableKind::Values,
            QUpdate::AllActions => TableKind::LinkedValues,
        }
    }

    fn accepts(&self, _score: f64, _best: f64, _first: bool) -> bool {
        true
    }

    /// A frozen evaluation writes nothing: it plays the policy itself.
    fn evaluation_writes(&self) -> bool {
        self.evaluation_learns
    }

    /// The reference's reading of a Q-table (REFERENCE-SIM §10.3), when the profile asks for it:
    /// each known state's arg-max set after one greedy-visit update, applied state by state to
    /// a copy of the table.
    fn layer_end_reading<'t>(&self, table: &'t WorkingMemory) -> Cow<'t, WorkingMemory> {
        if !self.reads_updated_rows {
            return Cow::Borrowed(table);
        }
        let mut copy = table.clone();
        let states: Vec<StateId> = copy.known_states().collect();
        for s in states {
            update_all_actions(&mut copy, s, self.params.alpha, self.params.gamma);
        }
        Cow::Owned(copy)
    }

    fn merge_long_term(&self, table: &mut WorkingMemory, ltm: &LongTermMemory) {
        average_from_long_term(table, ltm);
    }

    fn play_training<D: Domain, W: Watch>(
        &self,
        domain: &D,
        training: Training,
        episode: Episode<'_, D::World>,
        ltm: &[LongTermMemory],
        watch: &mut W,
        to_end: bool,
    ) -> u64 {
        let Episode { world, tables, marks, trace, rng, counters, tried } = episode;
        let sample = training.final_cll && self.samples_long_term;
        let chooser = QActor {
            tables,
            marks,
            trace,
            epsilon: Self::epsilon(&training),
            learn: true,
            params: self.params,
            ltm: sample.then_some((ltm, self.ltm_probability)),
            counters,
            tried,
        };
        drive(domain, world, &mut Watched { chooser, watch }, rng, to_end)
    }

    fn play_evaluation<D: Domain, W: Watch>(&self, domain: &D, episode: Episode<'_, D::World>, watch: &mut W) -> u64 {
        let Episode { world, tables, marks, trace, rng, counters, .. } = episode;
        let chooser = QActor {
            tables,
            marks,
            trace,
            epsilon: 1.0,
            learn: self.evaluation_learns,
            params: self.params,
            ltm: None,
            counters,
            tried: None,
        };
        drive(domain, world, &mut Watched { chooser, watch }, rng, true)
    }
}

/// CLL's Q averaging before the final layer (REFERENCE-SIM §9.3): every action stored in a
/// state's long-term memory gets the mean of its stored values.
pub(crate) fn average_from_long_term(table: &mut WorkingMemory, ltm: &LongTermMemory) {
    for state in ltm.states().collect::<Vec<_>>() {
        let entries = ltm.entries(state);
        for a in 0..table.num_actions() {
            let action = ActionId(a as u8);
            let values: Vec<f64> = entries.iter().filter(|e| e.action == action).map(|e| e.value).collect();
            if !values.is_empty() && table.is_known(state) {
                table.set_value(state, action, values.iter().sum::<f64>() / values.len() as f64);
                table.set_origin(state, PairOrigin::LongTerm);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learners::TriedCount;
    use proptest::prelude::{prop_assert_eq, proptest};

    proptest! {
        #[test]
        fn the_greedy_pick_from_the_kept_maximum_is_the_scans(
            row in proptest::collection::vec(0usize..10, 0..40), seed: u64,
        ) {
            // Ties, NaN, infinities and zeros of both signs; rows past 8 actions as well.
            let palette = [0.0, -0.0, 1.0, 1.0, -1.0, 0.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2.0];
            let row: Vec<f64> = row.into_iter().map(|i| palette[i]).collect();
            let folded = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (mut fast, mut plain) = (Rng::from_seed(seed), Rng::from_seed(seed));
            prop_assert_eq!(greedy(&row, folded, &mut fast), greedy_by_scan(&row, &mut plain));
            // The same draws, so what follows draws alike.
            prop_assert_eq!(fast, plain);
        }
    }

    #[test]
    fn exploitation_is_k_over_g_or_the_layers_value_and_greedy_on_the_layers_last_episode() {
        let at = |k, epsilon| Training {
            layer_episode: k,
            layer_episodes: 4,
            mutation_rate: 0.0,
            epsilon,
            final_cll: false,
        };
        assert_eq!(QLearning::epsilon(&at(0, None)), 0.0);
        assert_eq!(QLearning::epsilon(&at(2, None)), 0.5);
        assert_eq!(QLearning::epsilon(&at(2, Some(0.8))), 0.8);
        assert_eq!(QLearning::epsilon(&at(3, Some(0.8))), 1.0);
        assert_eq!(QLearning::epsilon(&at(3, None)), 1.0);
    }

    #[test]
    fn the_greedy_visit_update_passes_on_no_sign_of_a_zero_successor_value() {
        // The row update's fast fold may give −0 where the plain one gives +0, or the other way
        // round: every q and r, ordinary or not, and every α and γ a scenario accepts (numbers
        // in [0, 1]) must give the same bits for both.
        let numbers = [0.0, -0.0, 1.0, -1.0, 0.5, 0.2, 0.9, -2.5, 1e-300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        let probabilities = [0.0, -0.0, 1e-300, 0.1, 0.2, 0.5, 0.9, 0.95, 1.0];
        for q in numbers {
            for r in numbers {
                for alpha in probabilities {
                    for gamma in probabilities {
                        let (plus, minus) =
                            (greedy_visit_value(q, r, 0.0, alpha, gamma), greedy_visit_value(q, r, -0.0, alpha, gamma));
                        assert_eq!(plus.to_bits(), minus.to_bits(), "q {q} r {r} alpha {alpha} gamma {gamma}");
                    }
                }
            }
        }
    }

    #[test]
    fn tried_pairs_count_distinct_pairs_over_the_met_states_actions() {
        // 3 states of 5 actions: 15 bits, in one word; state 2's pairs run past bit 9.
        let mut t = TriedPairs::new(3, 5);
        assert_eq!(t.count(), TriedCount { tried: 0, of_visited_states: 0 });
        t.mark(StateId(0), ActionId(4));
        t.mark(StateId(0), ActionId(4));
        t.mark(StateId(2), ActionId(0));
        t.mark(StateId(2), ActionId(3));
        assert_eq!(t.count(), TriedCount { tried: 3, of_visited_states: 10 });
        t.clear();
        assert_eq!(t.count(), TriedCount::default());
    }

    #[test]
    fn tried_pairs_span_words() {
        // 30 states of 7 actions: 210 bits over 4 words.
        let mut t = TriedPairs::new(30, 7);
        for s in [0u16, 9, 10, 29] {
            for a in 0..7u8 {
                t.mark(StateId(s), ActionId(a));
            }
        }
        t.mark(StateId(20), ActionId(6));
        assert_eq!(t.count(), TriedCount { tried: 29, of_visited_states: 35 });
    }

    #[test]
    fn a_training_episode_marks_exactly_the_pairs_it_takes() {
        let mut tables = vec![WorkingMemory::new(4, 3, crate::memory::TableKind::Values)];
        let mut marks = vec![vec![0u8; 4]];
        let mut trace = QTrace::new(1);
        let mut counters = DecisionCounters::default();
        let mut tried = [TriedPairs::new(4, 3)];
        let params = QParams { alpha: 0.1, gamma: 0.9, exploit: ExploitTest::Fair, update: QUpdate::OneStep };
        let mut rng = Rng::from_seed(7);
        let mut taken = std::collections::BTreeSet::new();
        let mut actor = QActor {
            tables: &mut tables,
            marks: &mut marks,
            trace: &mut trace,
            epsilon: 0.0,
            learn: true,
            params,
            ltm: None,
            counters: &mut counters,
            tried: Some(&mut tried[..]),
        };
        for s in [1u16, 1, 3, 1, 3, 1, 1, 1] {
            let a = actor.choose(AgentId(0), StateId(s), &mut rng);
            actor.reward(AgentId(0), 1.0);
            taken.insert((s, a.0));
        }
        let met = taken.iter().map(|(s, _)| s).collect::<std::collections::BTreeSet<_>>().len() as u64;
        assert_eq!(tried[0].count(), TriedCount { tried: taken.len() as u64, of_visited_states: met * 3 });
    }
}
