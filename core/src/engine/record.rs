//! What a run records as it goes: the score of every subtask after every episode, and the
//! policies at every layer end.

use serde::Serialize;

use crate::ids::StateId;
use crate::learners::DecisionCounters;
use crate::memory::{ActionMask, WorkingMemory};

/// Scores of every subtask after every episode, stored row by row.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ScoreCurve {
    subtasks: usize,
    values: Vec<f64>,
}

impl ScoreCurve {
    pub fn new(subtasks: usize) -> Self {
        Self { subtasks, values: Vec::new() }
    }

    /// Appends one episode's scores (one per subtask).
    pub fn push(&mut self, scores: &[f64]) {
        self.values.extend_from_slice(scores);
    }

    /// Episodes recorded.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.subtasks).unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    pub(crate) fn subtasks(&self) -> usize {
        self.subtasks
    }

    /// The scores after one episode (0-based).
    pub fn episode(&self, episode: usize) -> &[f64] {
        let start = episode * self.subtasks;
        self.values.get(start..start + self.subtasks).unwrap_or(&[])
    }

    /// One subtask's score over all episodes.
    pub fn series(&self, subtask: usize) -> impl Iterator<Item = f64> + '_ {
        self.values.iter().skip(subtask).step_by(self.subtasks.max(1)).copied()
    }

    /// Removes the rows from `episodes` on and returns their values.
    pub(crate) fn split_off(&mut self, episodes: usize) -> Vec<f64> {
        self.values.split_off((episodes * self.subtasks).min(self.values.len()))
    }

    /// Appends whole rows of values (as [`ScoreCurve::split_off`] returned them).
    pub(crate) fn extend(&mut self, values: &[f64]) {
        self.values.extend_from_slice(values);
    }
}

/// One agent's policy at a moment: the pair of every state as an action mask (0 = unknown).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PolicySnapshot {
    pub masks: Vec<ActionMask>,
}

impl PolicySnapshot {
    pub(crate) fn of(memory: &WorkingMemory) -> Self {
        Self { masks: (0..memory.states()).map(|s| memory.pair_mask(StateId(s as u16))).collect() }
    }

    /// Known states.
    pub fn len(&self) -> usize {
        self.masks.iter().filter(|m| **m != 0).count()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The record of one finished layer.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerEnd {
    pub layer: usize,
    /// Episodes the layer ran (fewer than its budget if it halted).
    pub episodes: u64,
    /// Episodes of the whole run when the layer ended.
    pub end_episode: u64,
    /// The recorded score of every subtask at the layer's last episode.
    pub scores: Vec<f64>,
    /// The fresh scores of the re-evaluation that follows a non-final layer (for learners that
    /// re-evaluate, the EA).
    pub(crate) reevaluated: Option<Vec<f64>>,
    /// Every agent's policy at the layer's end.
    pub policies: Vec<PolicySnapshot>,
    /// CLL with a learner that merges long-term memory into its tables (Q-learning), at the end
    /// of the layer before the final one: every agent's table
    /// as the layer's last episode left it, before the stored values were averaged back into
    /// it. That is the policy the layer's last scores measured; the run goes on from the
    /// averaged one.
    pub before_averaging: Option<Vec<WorkingMemory>>,
    /// Long-term memory size of every agent after the layer's store.
    pub ltm_entries: Vec<usize>,
    /// The run's totals when the layer ended.
    pub counters: Counters,
    /// For learners that count them (Q-learning; empty for the EA): per agent, the distinct pairs the layer's training
    /// episodes took, and the pairs of the states they met.
    pub tried: Vec<crate::learners::TriedCount>,
}

/// How the last finished episode went.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EpisodeOutcome {
    pub(crate) episode: u64,
    pub(crate) layer: usize,
    /// The episode's score on its layer's subtask.
    pub score: f64,
    /// Whether the EA kept the offspring (always true for Q-learning).
    pub accepted: bool,
}

/// Running totals of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counters {
    /// Agent decisions simulated, evaluations included.
    pub agent_steps: u64,
    /// Agent decisions of training episodes.
    pub trained_steps: u64,
    pub decisions: DecisionCounters,
}
