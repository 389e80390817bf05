//! An event's pairs: which changed, when and why, and what restoring them gives back.

use super::{At, Cause, ChangedPair, ExplainedEvent, Measured, Restoring};
use crate::domains::Watch;
use crate::engine::{Moment, Probe};
use crate::ids::{AgentId, StateId, SubtaskId};
use crate::lab::Lab;
use crate::memory::{ActionMask, WorkingMemory};
use crate::metrics::ForgettingEvent;
use crate::text::clean;

/// One pair of a restoring set, named as the lab and the Markdown name it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RestoredPair {
    pub agent: usize,
    pub agent_name: String,
    pub state: u16,
    pub state_label: String,
}

/// Decisions per agent and state.
#[derive(Clone, Debug, Default)]
pub struct Visits(Vec<Vec<u32>>);

impl Watch for Visits {
    fn visit(&mut self, agent: AgentId, state: StateId) {
        let (a, s) = (agent.index(), state.index());
        if self.0.len() <= a {
            self.0.resize(a + 1, Vec::new());
        }
        let row = &mut self.0[a];
        if row.len() <= s {
            row.resize(s + 1, 0);
        }
        row[s] += 1;
    }
}

impl Visits {
    fn of(&self, agent: usize, state: usize) -> u32 {
        self.0.get(agent).and_then(|r| r.get(state)).copied().unwrap_or(0)
    }

    /// Every state some agent decided in.
    pub(crate) fn states(&self) -> impl Iterator<Item = u16> + '_ {
        self.0
            .iter()
            .flat_map(|row| row.iter().enumerate().filter(|(_, n)| **n > 0).filter_map(|(s, _)| u16::try_from(s).ok()))
    }
}

/// The events of `lab`'s run, explained; `keep` picks which (by 1-based index and event).
pub fn explain_events(
    lab: &Lab,
    events: &[ForgettingEvent],
    at: At,
    keep: impl Fn(usize, &ForgettingEvent) -> bool,
) -> Vec<ExplainedEvent> {
    events
        .iter()
        .enumerate()
        .filter(|(i, e)| keep(i + 1, e))
        .filter_map(|(i, e)| explain_event(lab, i + 1, e, at))
        .collect()
}

/// One event explained at `at`; `None` if the run has not reached that moment.
pub fn explain_event(lab: &Lab, index: usize, event: &ForgettingEvent, at: At) -> Option<ExplainedEvent> {
    let row = match at {
        At::Drop => event.drop.episode,
        At::Lowest => event.lowest.episode,
    };
    explain_event_at_row(lab, index, event, at, row)
}

/// One event explained at curve row `row` (any row after its reference: the lab's present, say),
/// `at` naming the moment it is; `None` if the run has not reached that row or `row` is not
/// after the reference.
pub fn explain_event_at_row(
    lab: &Lab,
    index: usize,
    event: &ForgettingEvent,
    at: At,
    row: usize,
) -> Option<ExplainedEvent> {
    let subtask = SubtaskId(u8::try_from(event.subtask).ok()?);
    if row <= event.reference.episode {
        return None;
    }
    let reference = lab.probe(event.reference.episode, subtask)?;
    let drop = lab.probe(row, subtask)?;
    let moment = crate::metrics::events::Point { episode: row, score: drop.recorded };
    let changed = changed_pairs(&reference.policy, &drop.policy);
    let trace = trace_changes(lab, &reference, row, &changed);
    let (mut at_reference, mut at_drop) = (Visits::default(), Visits::default());
    lab.replay_probe(&reference, &reference.played, &mut at_reference);
    let unrestored = lab.replay_probe(&drop, &drop.played, &mut at_drop);
    let snap = lab.snapshot();
    let info = snap.info;
    let mut pairs: Vec<ChangedPair> = changed
        .iter()
        .zip(&trace)
        .map(|(&(agent, state), &(changed_at, at_layer_start, cause))| {
            let mut policy = drop.played.clone();
            restore(&mut policy, &reference.policy, agent, state);
            ChangedPair {
                agent,
                agent_name: clean(info.agent_names.get(agent).map_or("?", String::as_str)),
                state: state.0,
                state_label: clean(&lab.state_label(state)),
                before: mask(&reference.policy, agent, state),
                after: mask(&drop.policy, agent, state),
                changed_at,
                at_layer_start,
                cause,
                visits_reference: at_reference.of(agent, state.index()),
                visits_drop: at_drop.of(agent, state.index()),
                restored_score: lab.replay_probe(&drop, &policy, &mut ()),
            }
        })
        .collect();
    // The pairs that give back most first; among equals, those the drop's evaluation meets.
    pairs.sort_by(|a, b| {
        b.restored_score
            .total_cmp(&a.restored_score)
            .then(b.visits_drop.cmp(&a.visits_drop))
            .then((a.agent, a.state).cmp(&(b.agent, b.state)))
    });
    let mut all = drop.played.clone();
    for &(agent, state) in &changed {
        restore(&mut all, &reference.policy, agent, state);
    }
    let max = info.subtasks.get(event.subtask).map_or(1.0, |s| s.max);
    let enough = event.reference.score - crate::metrics::events::RULE.drop * max;
    let restored_all_score = lab.replay_probe(&drop, &all, &mut ());
    let restoring = smallest_restoring(lab, &drop, &reference, &pairs, enough);
    Some(ExplainedEvent {
        index,
        subtask: info.subtasks.get(event.subtask).map_or("?", |s| s.id).to_string(),
        layer: event.layer + 1,
        reference: event.reference,
        reference_measured_by: if reference.trained() { Measured::Training } else { Measured::Evaluation },
        drop: event.drop,
        lowest: event.lowest,
        explained_at: at,
        explained: moment,
        pairs,
        restored_all_score,
        unrestored_score: unrestored,
        reference_policy_score: lab.replay_probe(&drop, &reference.policy, &mut ()),
        ended_from: enough,
        restoring,
        integral: info.subtasks.get(event.subtask).is_some_and(|s| s.integral),
    })
}

/// A small set of pairs whose restoring brings the score to `enough`, if one is found: the
/// shortest run of the ranked pairs (most useful first) that does, or all of them; then each
/// put back to its drop value in turn, least useful first, where the score stays at `enough`
/// without it (so no pair of the set can be left out alone). Restoring pairs can interfere, so
/// a run of the best may end the drop where restoring all does not.
fn smallest_restoring(
    lab: &Lab,
    drop: &Probe,
    reference: &Probe,
    ranked: &[ChangedPair],
    enough: f64,
) -> Option<Restoring> {
    let mut policy = drop.played.clone();
    let mut taken = None;
    for (i, pair) in ranked.iter().enumerate() {
        restore(&mut policy, &reference.policy, pair.agent, StateId(pair.state));
        let score = lab.replay_probe(drop, &policy, &mut ());
        if score >= enough {
            taken = Some((i + 1, score));
            break;
        }
    }
    let (len, mut score) = taken?;
    let mut kept: Vec<bool> = vec![true; len];
    for (i, pair) in ranked[..len].iter().enumerate().rev() {
        let state = StateId(pair.state);
        restore(&mut policy, &drop.played, pair.agent, state);
        let without = lab.replay_probe(drop, &policy, &mut ());
        if without >= enough {
            kept[i] = false;
            score = without;
        } else {
            restore(&mut policy, &reference.policy, pair.agent, state);
        }
    }
    let members: Vec<&ChangedPair> = ranked.iter().zip(&kept).filter(|(_, k)| **k).map(|(p, _)| p).collect();
    let pairs = members.iter().map(|p| (p.agent, p.state)).collect();
    let named = members
        .iter()
        .map(|p| RestoredPair {
            agent: p.agent,
            agent_name: p.agent_name.clone(),
            state: p.state,
            state_label: p.state_label.clone(),
        })
        .collect();
    Some(Restoring { pairs, named, score })
}

fn mask(policy: &[WorkingMemory], agent: usize, state: StateId) -> ActionMask {
    policy.get(agent).map_or(0, |t| t.pair_mask(state))
}

/// Every (agent, state) whose pair differs between two policies, in agent and state order.
fn changed_pairs(before: &[WorkingMemory], after: &[WorkingMemory]) -> Vec<(usize, StateId)> {
    let mut out = Vec::new();
    for (agent, (a, b)) in before.iter().zip(after).enumerate() {
        for s in 0..a.states().min(b.states()) {
            let state = StateId(s as u16);
            if a.pair_mask(state) != b.pair_mask(state) {
                out.push((agent, state));
            }
        }
    }
    out
}

fn restore(policy: &mut [WorkingMemory], from: &[WorkingMemory], agent: usize, state: StateId) {
    if let (Some(to), Some(from)) = (policy.get_mut(agent), from.get(agent)) {
        to.restore_state_from(from, state);
    }
}

/// Replays the run from the reference's row to `drop_row`, episode by episode, and notes for
/// each changed pair the last episode its pair changed, whether a layer's start changed it, and
/// why. Each row is compared as it was measured: where CLL averaged Q-values back at the end of
/// the layer before the final one, the layer's last episode is its own change and the averaging
/// another, at the final layer's start. Stops early when the lab is ending ([`crate::interrupt::is_ending`]).
fn trace_changes(
    lab: &Lab,
    reference: &Probe,
    drop_row: usize,
    changed: &[(usize, StateId)],
) -> Vec<(Option<usize>, Option<usize>, Option<Cause>)> {
    let mut out = vec![(None, None, None); changed.len()];
    let masks = |policies: &[WorkingMemory]| -> Vec<ActionMask> {
        changed.iter().map(|&(a, s)| mask(policies, a, s)).collect()
    };
    let mut note = |now: &[ActionMask],
                    previous: &mut [ActionMask],
                    at: (usize, Option<usize>),
                    cause: &dyn Fn(usize, ActionMask) -> Cause| {
        for (i, (&now, before)) in now.iter().zip(previous.iter_mut()).enumerate() {
            if now != *before {
                out[i] = (Some(at.0), at.1, Some(cause(i, *before)));
                *before = now;
            }
        }
    };
    let mut replay = lab.clone();
    replay.seek(Moment { episode: reference.row as u64 + 1, time_step: 0 });
    let mut previous = masks(&reference.policy);
    for episode in reference.row + 1..=drop_row {
        if crate::interrupt::is_ending() {
            break;
        }
        if averaged_after(&replay, episode - 1) {
            let layer = replay.position().layer + 1;
            note(&masks(replay.snapshot().policies), &mut previous, (episode - 1, Some(layer)), &|_, _| {
                Cause::Averaging
            });
        }
        replay.run_episode();
        let now = masks(replay.recorded_policies());
        let cause = |i: usize, before: ActionMask| Cause::of(&replay, changed[i].0, changed[i].1, before);
        note(&now, &mut previous, (episode, None), &cause);
    }
    out
}

/// Whether `lab` stands just after episode `episode` (0-based) ended the layer at which CLL
/// averaged stored Q-values back into the tables.
pub(super) fn averaged_after(lab: &Lab, episode: usize) -> bool {
    lab.layer_ends().last().is_some_and(|e| e.before_averaging.is_some() && e.end_episode == episode as u64 + 1)
        && lab.moment() == Moment { episode: episode as u64 + 1, time_step: 0 }
}
