//! Tabular Q-learning, in the textbook form (profile `paper`) and in the reference simulator's
//! form (profile `compat-2014`, REFERENCE-SIM §7.4): an integer-coin exploit test, and on every
//! greedy visit an in-place update of all actions of the state from their stored rewards and
//! every successor state ever seen.

use serde::{Deserialize, Serialize};

use super::{DecisionCounters, marks};
use crate::domains::Chooser;
use crate::ids::{ActionId, AgentId, StateId};
use crate::memory::{LongTermMemory, PairOrigin, WorkingMemory};
use crate::rng::Rng;

/// How the exploit test draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExploitTest {
    /// Exploit with probability ε.
    Fair,
    /// Exploit iff ε > 0 and a uniform integer in {0, 1} is at most ε: probability 1/2 for every
    /// 0 < ε < 1 (the reference simulator's test).
    IntegerCoin,
}

/// Which Q-values a decision updates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QUpdate {
    /// Q(s,a) += α (r + γ max Q(s',·) − Q(s,a)) for the executed pair, once its successor is known.
    OneStep,
    /// On every greedy visit, every action of the state from its stored reward and successors.
    AllActions,
}

/// Q-learning's constants for a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QParams {
    pub alpha: f64,
    pub gamma: f64,
    pub exploit: ExploitTest,
    pub update: QUpdate,
}

/// Per-agent memory of the running episode: the last decision and its reward.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QTrace {
    pub last: Vec<Option<(StateId, ActionId)>>,
    pub reward: Vec<Option<f64>>,
}

impl QTrace {
    pub fn new(agents: usize) -> Self {
        Self { last: vec![None; agents], reward: vec![None; agents] }
    }

    pub fn clear(&mut self) {
        self.last.fill(None);
        self.reward.fill(None);
    }
}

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
}

/// The greedy actions of a row: every action whose value equals the maximum exactly.
fn greedy(row: &[f64], rng: &mut Rng) -> ActionId {
    let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ties = row.iter().filter(|v| **v == best).count();
    let pick = rng.index(ties.max(1));
    let index = row.iter().enumerate().filter(|(_, v)| **v == best).nth(pick).map_or(0, |(a, _)| a);
    ActionId(index as u8)
}

impl QActor<'_> {
    fn exploit(&self, rng: &mut Rng) -> bool {
        match self.params.exploit {
            ExploitTest::Fair => rng.chance(self.epsilon),
            ExploitTest::IntegerCoin => self.epsilon > 0.0 && f64::from(rng.below(2)) <= self.epsilon,
        }
    }

    /// The one-step update of the agent's previous pair, now that its successor is `next`
    /// (`None`: the episode ended, so no bootstrap).
    fn settle(&mut self, agent: usize, next: Option<StateId>) {
        let (Some(Some((s, a))), Some(reward)) =
            (self.trace.last.get(agent).copied(), self.trace.reward.get_mut(agent).and_then(Option::take))
        else {
            return;
        };
        let Some(table) = self.tables.get_mut(agent) else { return };
        let future = next.map_or(0.0, |n| table.max_value(n));
        let q = table.value(s, a);
        let target = reward + self.params.gamma * future;
        table.set_value(s, a, q + self.params.alpha * (target - q));
    }
}

/// The reference's greedy-visit update (REFERENCE-SIM §7.4): every action of `s`, in canonical
/// order and in place, from its stored reward and the best value of any successor ever seen.
/// The arithmetic order (γ·m, + r, − Q, · α, Q +) is the reference's, so exact ties stay ties.
pub fn update_all_actions(table: &mut WorkingMemory, s: StateId, alpha: f64, gamma: f64) {
    for a in 0..table.num_actions() {
        let a = ActionId(a as u8);
        let m = table.max_over_successors(s, a);
        let q = table.value(s, a);
        let r = table.stored_reward(s, a);
        table.set_value(s, a, q + alpha * ((gamma * m + r) - q));
    }
}

impl Chooser for QActor<'_> {
    fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        let k = agent.index();
        let compat = self.params.update == QUpdate::AllActions;
        if self.learn {
            if let Some(table) = self.tables.get_mut(k) {
                if !table.is_known(state) {
                    table.set(state, ActionId(0), PairOrigin::Random);
                    self.counters.random_actions += 1;
                }
            }
            if !compat {
                self.settle(k, Some(state));
            }
        }
        let action = if self.exploit(rng) {
            if self.learn && compat {
                if let Some(table) = self.tables.get_mut(k) {
                    update_all_actions(table, state, self.params.alpha, self.params.gamma);
                }
            }
            let zeros = [0.0; crate::memory::MAX_ACTIONS];
            let n = self.tables.get(k).map_or(0, WorkingMemory::num_actions);
            match self.tables.get(k) {
                Some(t) if t.is_known(state) => greedy(t.values(state), rng),
                _ => greedy(&zeros[..n.max(1)], rng),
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
                _ => {
                    let n = self.tables.get(k).map_or(1, WorkingMemory::num_actions);
                    ActionId(rng.below(n as u32) as u8)
                }
            }
        };
        if self.learn && compat {
            if let (Some(Some((ps, pa))), Some(table)) = (self.trace.last.get(k).copied(), self.tables.get_mut(k)) {
                table.link_successor(ps, pa, state);
            }
        }
        if let Some(last) = self.trace.last.get_mut(k) {
            *last = Some((state, action));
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
                self.settle(k, None);
            }
        }
    }
}

/// CLL's Q averaging before the final layer (REFERENCE-SIM §9.3): every action stored in a
/// state's long-term memory gets the mean of its stored values.
pub fn average_from_long_term(table: &mut WorkingMemory, ltm: &LongTermMemory) {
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
