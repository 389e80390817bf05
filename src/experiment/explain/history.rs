//! One pair's history over a run: every change of its action, when and why, with the subtask
//! scores around it, and its value at every layer end and in long-term memory.

use serde::Serialize;

use super::Cause;
use crate::ids::StateId;
use crate::lab::Lab;
use crate::memory::ActionMask;
use crate::text::clean;

/// One change of the pair.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairChange {
    /// The episode (0-based) after which the pair had its new value.
    pub episode: usize,
    pub before: String,
    pub after: String,
    pub cause: Cause,
    /// Every subtask's recorded score after that episode, by id.
    pub scores: Vec<(String, f64)>,
}

/// Every change of one agent's pair in one state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairHistory {
    pub agent: usize,
    pub agent_name: String,
    pub state: u16,
    pub state_label: String,
    pub history: Vec<PairChange>,
    /// The pair at each layer end (1-based layer, action).
    pub layer_ends: Vec<(usize, String)>,
    /// Long-term memory's entries for the state at the run's end (`action@layer`).
    pub long_term: Vec<String>,
}

/// The history of `agent`'s pair in `state` over the part of the run `lab` has done, found by
/// replaying it from its start. `None` for an agent or state the domain does not have.
pub fn pair_history(lab: &Lab, agent: usize, state: u16) -> Option<PairHistory> {
    let snap = lab.snapshot();
    let info = snap.info;
    if agent >= info.agents() || usize::from(state) >= info.states {
        return None;
    }
    let state_id = StateId(state);
    let end = lab.moment();
    let mut replay = lab.clone();
    replay.rewind(crate::engine::Moment::default());
    let pair = |lab: &Lab| -> ActionMask { lab.snapshot().policies.get(agent).map_or(0, |t| t.pair_mask(state_id)) };
    let mut previous = pair(&replay);
    let mut history = Vec::new();
    while !replay.is_finished() && replay.moment() < end {
        let ends_before = replay.layer_ends().len();
        replay.run_episode();
        let now = pair(&replay);
        if now == previous {
            continue;
        }
        let cause = Cause::of(&replay, agent, state_id, previous, replay.layer_ends().len() > ends_before);
        let snap = replay.snapshot();
        let episode = snap.curve.len().saturating_sub(1);
        let scores =
            info.subtasks.iter().zip(snap.curve.episode(episode)).map(|(s, v)| (s.id.to_string(), *v)).collect();
        history.push(PairChange {
            episode,
            before: info.mask_label(previous),
            after: info.mask_label(now),
            cause,
            scores,
        });
        previous = now;
    }
    let layer_ends = lab
        .layer_ends()
        .iter()
        .map(|e| {
            (
                e.layer + 1,
                info.mask_label(
                    e.policies.get(agent).and_then(|p| p.masks.get(usize::from(state))).copied().unwrap_or(0),
                ),
            )
        })
        .collect();
    let long_term = snap
        .ltm
        .get(agent)
        .map(|m| {
            m.entries(state_id)
                .iter()
                .map(|e| format!("{}@L{}", info.mask_label(1 << e.action.0), e.layer + 1))
                .collect()
        })
        .unwrap_or_default();
    Some(PairHistory {
        agent,
        agent_name: clean(info.agent_names.get(agent).map_or("?", String::as_str)),
        state,
        state_label: clean(&lab.state_label(state_id)),
        history,
        layer_ends,
        long_term,
    })
}
