//! The settings and the per-agent episode state the engine keeps for the learners and hands
//! them through [`super::Learner`]: the EA's and Q-learning's constants, the decision counts,
//! Q-learning's trace of the last decision and the pairs a layer tried. They sit below the
//! trait and its implementations, which all read them.

use serde::{Deserialize, Serialize};

use crate::ids::{ActionId, StateId};

/// How a mutation redraws an action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MutationDraw {
    /// Uniform over all actions, the current one included (the reference simulator's rule).
    #[default]
    Any,
    /// Uniform over the other actions, so a mutation always changes the pair (for two actions
    /// this is the classic bit flip).
    Other,
}

/// The EA's settings that do not vary by layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EaParams {
    pub draw: MutationDraw,
    /// Accept an offspring that ties the parent's best score (the reference rejects ties).
    pub accept_ties: bool,
    /// Probability that a final-layer CLL mutation takes its action from long-term memory.
    pub ltm_probability: f64,
}

/// Counts of how decisions were made, summed over a run (both learners).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct DecisionCounters {
    /// Unknown states that got a random action (training and evaluation episodes).
    pub random_actions: u64,
    /// Mutations that fired.
    pub mutations: u64,
    /// Changes (EA mutations, Q-learning explorations) whose action came from long-term memory.
    pub ltm_draws: u64,
    /// EA mutations in training episodes whose drawn action is one an earlier layer's end had
    /// for that state (counted when the episode ends, by engines asked to count them), whether
    /// or not it changed the pair.
    pub prior_draws: u64,
    /// Of those, the ones that changed the pair.
    pub prior_changes: u64,
}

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

/// The distinct state–action pairs one agent's training decisions took in a layer: one bit a
/// pair, so counting costs a bit set per decision.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TriedPairs {
    bits: Vec<u64>,
    actions: usize,
}

/// What [`TriedPairs`] counted: the pairs taken, and all pairs of the states met (each of their
/// actions), so that `tried / of_visited_states` is the share of the met states' pairs tried.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TriedCount {
    pub tried: u64,
    pub of_visited_states: u64,
}

impl TriedPairs {
    pub fn new(states: usize, actions: usize) -> Self {
        Self { bits: vec![0; (states * actions).div_ceil(64)], actions }
    }

    #[inline]
    pub fn mark(&mut self, state: StateId, action: ActionId) {
        let i = state.index() * self.actions + action.index();
        if let Some(word) = self.bits.get_mut(i / 64) {
            *word |= 1 << (i % 64);
        }
    }

    pub fn clear(&mut self) {
        self.bits.fill(0);
    }

    pub fn count(&self) -> TriedCount {
        let tried = self.bits.iter().map(|w| u64::from(w.count_ones())).sum();
        let bit = |i: usize| self.bits.get(i / 64).is_some_and(|w| w & (1 << (i % 64)) != 0);
        let states = (self.bits.len() * 64).checked_div(self.actions).unwrap_or(0);
        // A state is met when one of its actions was taken: every decision takes one.
        let met = (0..states).filter(|s| (0..self.actions).any(|a| bit(s * self.actions + a))).count();
        TriedCount { tried, of_visited_states: (met * self.actions) as u64 }
    }
}
