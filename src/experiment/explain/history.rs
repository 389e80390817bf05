//! One pair's history over a run: every change of its action, when and why, with the subtask
//! scores around it, and its value at every layer end and in long-term memory.

use super::Cause;
use crate::ids::StateId;
use crate::lab::Lab;
use crate::memory::ActionMask;
use crate::text::clean;

/// One change of the pair.
#[derive(Clone, Debug, PartialEq)]
pub struct PairChange {
    /// The episode (0-based) after which the pair had its new value.
    pub episode: usize,
    /// The layer (1-based) whose start made the change (CLL's Q-averaging), if one did: the
    /// pair then still had its old value at the end of the episode's layer.
    pub at_layer_start: Option<usize>,
    /// The action (or tied greedy actions) before and after; 0 for no action.
    pub before: ActionMask,
    pub after: ActionMask,
    pub cause: Cause,
    /// Every subtask's recorded score after that episode, by id, in the domain's order.
    pub(crate) scores: Vec<(String, f64)>,
}

/// The pair's value at one layer end.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerEndValue {
    /// 1-based.
    pub(crate) layer: usize,
    /// 0 for no action.
    pub action: ActionMask,
}

/// One long-term memory entry for the pair's state.
#[derive(Clone, Debug, PartialEq)]
pub struct LongTermValue {
    /// The stored action's bit.
    pub(crate) action: ActionMask,
    /// The layer (1-based) that stored it.
    pub(crate) layer: usize,
}

/// Which pair, and where it stood at the layer ends and in long-term memory.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    pub(crate) agent: usize,
    pub(crate) agent_name: String,
    pub(crate) state: u16,
    pub(crate) state_label: String,
    pub layer_ends: Vec<LayerEndValue>,
    /// Long-term memory's entries for the state at the moment explained.
    pub(crate) long_term: Vec<LongTermValue>,
}

/// Every change of one agent's pair in one state.
#[derive(Clone, Debug, PartialEq)]
pub struct PairHistory {
    pub pair: Pair,
    pub history: Vec<PairChange>,
}

/// How far a [`HistoryReplay`] has come: episodes replayed of those it must replay.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    pub done: u64,
    pub total: u64,
}

/// A pair's history found in slices: the run replayed from its start, a few episodes per
/// [`HistoryReplay::advance`], up to the moment the lab stood at when it was asked. Run to its
/// end in one go ([`pair_history`]) or a slice at a time (the lab, between frames): the result
/// is the same.
#[derive(Clone, Debug)]
pub struct HistoryReplay {
    replay: Box<Lab>,
    agent: usize,
    state: StateId,
    /// The moment the history ends at.
    end: crate::engine::Moment,
    /// The pair's mask as last recorded.
    previous: ActionMask,
    history: Vec<PairChange>,
    /// Where the pair stood at the layer ends and in long-term memory, read when asked.
    pair: Pair,
}

impl HistoryReplay {
    /// The replay of `lab`'s run for `agent`'s pair in `state`, not yet advanced. `None` for an
    /// agent or state the domain does not have.
    pub fn new(lab: &Lab, agent: usize, state: u16) -> Option<Self> {
        let snap = lab.snapshot();
        let info = snap.info;
        if agent >= info.agents() || usize::from(state) >= info.states {
            return None;
        }
        let state_id = StateId(state);
        let layer_ends = lab
            .layer_ends()
            .iter()
            .map(|e| LayerEndValue {
                layer: e.layer + 1,
                action: e.policies.get(agent).and_then(|p| p.masks.get(usize::from(state))).copied().unwrap_or(0),
            })
            .collect();
        let long_term = snap
            .ltm
            .get(agent)
            .map(|m| {
                m.entries(state_id)
                    .iter()
                    .map(|e| LongTermValue { action: 1 << e.action.0, layer: usize::from(e.layer) + 1 })
                    .collect()
            })
            .unwrap_or_default();
        let pair = Pair {
            agent,
            agent_name: clean(info.agent_names.get(agent).map_or("?", String::as_str)),
            state,
            state_label: clean(&lab.state_label(state_id)),
            layer_ends,
            long_term,
        };
        let end = lab.moment();
        let mut replay = Box::new(lab.clone());
        replay.rewind(crate::engine::Moment::default());
        let previous = mask_of(replay.snapshot().policies, agent, state_id);
        Some(Self { replay, agent, state: state_id, end, previous, history: Vec::new(), pair })
    }

    /// Which pair it is, with its layer ends and long-term memory.
    pub(crate) fn pair(&self) -> &Pair {
        &self.pair
    }

    /// Episodes replayed, of those to replay.
    pub(crate) fn progress(&self) -> Progress {
        Progress { done: self.replay.moment().episode, total: self.end.episode }
    }

    /// Every episode up to the end is replayed.
    pub fn is_done(&self) -> bool {
        self.replay.is_finished() || self.replay.moment() >= self.end
    }

    /// Replays up to `episodes` more episodes (fewer at the end).
    pub fn advance(&mut self, episodes: u64) -> Progress {
        for _ in 0..episodes {
            if self.is_done() {
                break;
            }
            self.episode();
        }
        self.progress()
    }

    /// One episode replayed, and the pair's changes in it recorded.
    fn episode(&mut self) {
        let (agent, state) = (self.agent, self.state);
        let replay = &mut self.replay;
        replay.run_episode();
        let snap = replay.snapshot();
        let info = snap.info;
        let episode = snap.curve.len().saturating_sub(1);
        let scores: Vec<(String, f64)> =
            info.subtasks.iter().zip(snap.curve.episode(episode)).map(|(s, v)| (s.id.to_string(), *v)).collect();
        // The episode's own change, as its scores measured it; then CLL's averaging at the end
        // of the layer before the final one, which the final layer starts from.
        let measured = mask_of(replay.recorded_policies(), agent, state);
        if measured != self.previous {
            self.history.push(PairChange {
                episode,
                at_layer_start: None,
                before: self.previous,
                after: measured,
                cause: Cause::of(replay, agent, state, self.previous),
                scores: scores.clone(),
            });
            self.previous = measured;
        }
        let now = mask_of(snap.policies, agent, state);
        if now != self.previous && super::attribute::averaged_after(replay, episode) {
            self.history.push(PairChange {
                episode,
                at_layer_start: Some(replay.position().layer + 1),
                before: self.previous,
                after: now,
                cause: Cause::Averaging,
                scores,
            });
            self.previous = now;
        }
    }

    /// The history found so far (the whole history once [`Self::is_done`]).
    pub fn finish(self) -> PairHistory {
        PairHistory { pair: self.pair, history: self.history }
    }
}

/// `agent`'s mask in `state` among `policies` (none for an agent they lack).
fn mask_of(policies: &[crate::memory::WorkingMemory], agent: usize, state: StateId) -> ActionMask {
    policies.get(agent).map_or(0, |t| t.pair_mask(state))
}

/// The history of `agent`'s pair in `state` over the part of the run `lab` has done, found by
/// replaying it from its start in one go. `None` for an agent or state the domain does not
/// have, or when the lab is ending ([`crate::interrupt::is_ending`]) before the replay is done.
pub fn pair_history(lab: &Lab, agent: usize, state: u16) -> Option<PairHistory> {
    let mut replay = HistoryReplay::new(lab, agent, state)?;
    while !replay.is_done() {
        if crate::interrupt::is_ending() {
            return None;
        }
        replay.advance(1);
    }
    Some(replay.finish())
}
