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
    /// The layer (1-based) whose start made the change (CLL's Q-averaging), if one did: the
    /// pair then still had its old value at the end of the episode's layer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_layer_start: Option<usize>,
    /// The action (or tied greedy actions, `a|b`) before and after; `None` for no action.
    pub before: Option<String>,
    pub after: Option<String>,
    pub cause: Cause,
    /// Every subtask's recorded score after that episode, by id, in the domain's order.
    #[serde(serialize_with = "in_order")]
    pub scores: Vec<(String, f64)>,
}

/// Scores as a JSON object whose keys keep the domain's order.
fn in_order<S: serde::Serializer>(scores: &[(String, f64)], serializer: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let mut map = serializer.serialize_map(Some(scores.len()))?;
    for (id, value) in scores {
        map.serialize_entry(id, value)?;
    }
    map.end()
}

/// The pair's value at one layer end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LayerEndValue {
    /// 1-based.
    pub layer: usize,
    pub action: Option<String>,
}

/// One long-term memory entry for the pair's state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LongTermValue {
    pub action: String,
    /// The layer (1-based) that stored it.
    pub layer: usize,
}

/// Which pair, and where it stood at the layer ends and in long-term memory.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pair {
    pub agent: usize,
    pub agent_name: String,
    pub state: u16,
    pub state_label: String,
    pub layer_ends: Vec<LayerEndValue>,
    /// Long-term memory's entries for the state at the moment explained.
    pub long_term: Vec<LongTermValue>,
}

/// Every change of one agent's pair in one state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairHistory {
    pub pair: Pair,
    pub history: Vec<PairChange>,
}

/// The history of `agent`'s pair in `state` over the part of the run `lab` has done, found by
/// replaying it from its start. `None` for an agent or state the domain does not have, or when
/// the lab is ending ([`crate::interrupt::is_ending`]) before the replay is done.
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
    let pair = |policies: &[crate::memory::WorkingMemory]| -> ActionMask {
        policies.get(agent).map_or(0, |t| t.pair_mask(state_id))
    };
    let mut previous = pair(replay.snapshot().policies);
    let mut history = Vec::new();
    while !replay.is_finished() && replay.moment() < end {
        if crate::interrupt::is_ending() {
            return None;
        }
        replay.run_episode();
        let snap = replay.snapshot();
        let episode = snap.curve.len().saturating_sub(1);
        let scores: Vec<(String, f64)> =
            info.subtasks.iter().zip(snap.curve.episode(episode)).map(|(s, v)| (s.id.to_string(), *v)).collect();
        // The episode's own change, as its scores measured it; then CLL's averaging at the end
        // of the layer before the final one, which the final layer starts from.
        let measured = pair(replay.recorded_policies());
        if measured != previous {
            history.push(PairChange {
                episode,
                at_layer_start: None,
                before: info.mask_text(previous),
                after: info.mask_text(measured),
                cause: Cause::of(&replay, agent, state_id, previous),
                scores: scores.clone(),
            });
            previous = measured;
        }
        let now = pair(snap.policies);
        if now != previous && super::attribute::averaged_after(&replay, episode) {
            history.push(PairChange {
                episode,
                at_layer_start: Some(replay.position().layer + 1),
                before: info.mask_text(previous),
                after: info.mask_text(now),
                cause: Cause::Averaging,
                scores,
            });
            previous = now;
        }
    }
    let layer_ends = lab
        .layer_ends()
        .iter()
        .map(|e| LayerEndValue {
            layer: e.layer + 1,
            action: info
                .mask_text(e.policies.get(agent).and_then(|p| p.masks.get(usize::from(state))).copied().unwrap_or(0)),
        })
        .collect();
    let long_term = snap
        .ltm
        .get(agent)
        .map(|m| {
            m.entries(state_id)
                .iter()
                .map(|e| LongTermValue { action: info.mask_label(1 << e.action.0), layer: usize::from(e.layer) + 1 })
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
    Some(PairHistory { pair, history })
}
