//! One run's part of an atlas: its selected events explained as `cll explain` explains them,
//! and for every pair they name what the atlas counts: whether it is in the smallest restoring
//! set, the share of the drop it gives back alone, and (CLL) what long-term memory did with it.

use std::collections::BTreeSet;

use crate::engine::Moment;
use crate::error::{Error, Result};
use crate::experiment::explain::{self, Visits};
use crate::ids::{StateId, SubtaskId};
use crate::lab::Lab;
use crate::learners::marks;
use crate::memory::{ActionMask, WorkingMemory};
use crate::scenario::MemoryKind;

/// The atlas' request resolved against the domain: the subtask (its index), the layer
/// (1-based) and the moment explained.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Selection {
    pub(crate) subtask: usize,
    pub(crate) layer: Option<usize>,
    pub(crate) at: crate::experiment::explain::At,
}

/// A run of a batch file, as the atlas names it (and `cll tui --from FILE --line L` opens it).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RunSource {
    pub file: String,
    /// 1-based line of the record.
    pub line: usize,
    pub run: u64,
    pub seed: u64,
}

/// One pair an event of the run names.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct NamedPair {
    /// 1-based, among all the run's events (as `cll explain --event` counts them).
    pub(crate) event: usize,
    pub(crate) agent: usize,
    pub(crate) state: u16,
    /// Its action mask at the reference moment and at the explained one (0 for no action).
    pub(crate) before: ActionMask,
    pub(crate) after: ActionMask,
    pub(crate) in_restoring_set: bool,
    /// What restoring the pair alone gives back, as a share of the drop.
    pub(crate) restored_alone: f64,
    /// CLL only: the action it had before the drop is in long-term memory (stored by a layer
    /// before the final one); after the explained moment an episode drew the state's action from
    /// long-term memory while it held that action; the pair has its reference value at the end.
    pub(crate) long_term: Option<LongTermFate>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct LongTermFate {
    pub(crate) in_ltm: bool,
    pub(crate) reintroduced: bool,
    pub(crate) recovered: bool,
}

/// What one run gives the atlas.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct RunFindings {
    pub(crate) source: RunSource,
    /// Selected events explained.
    pub(crate) events: usize,
    pub(crate) named: Vec<NamedPair>,
    /// States the subtask's evaluation visits (any agent) at the moments it is learned: each
    /// selected event's reference, or, in a run without one, the end of the selected layer (the
    /// run's end when no layer is selected).
    pub(crate) visited: BTreeSet<u16>,
    /// Agent-steps the run took (for the progress line).
    pub(crate) agent_steps: u64,
    /// The run has a long-term memory (CLL).
    pub(crate) cll: bool,
}

/// Runs the record's scenario to its end and explains its selected events.
/// A run stopped by an ending signal is an error carrying it.
pub(super) fn findings(mut lab: Lab, source: RunSource, selection: &Selection) -> Result<RunFindings> {
    let stopped = || match crate::interrupt::ending() {
        Some(signal) => Error::Signal(signal),
        None => Error::Internal(format!("{}:{}: run {} could not be replayed", source.file, source.line, source.run)),
    };
    lab.navigate();
    lab.run_to_end();
    if crate::interrupt::is_ending() {
        return Err(stopped());
    }
    let subtask = SubtaskId(u8::try_from(selection.subtask).map_err(|_| stopped())?);
    let mut finder = crate::metrics::EventFinder::default();
    lab.update_events(&mut finder);
    let explained = explain::explain_events(&lab, &finder.events, selection.at, |_, e| {
        e.subtask == selection.subtask && selection.layer.is_none_or(|l| l == e.layer + 1)
    });
    let mut visited = BTreeSet::new();
    let mut named = Vec::new();
    let mut earliest: Option<usize> = None;
    for event in &explained {
        let reference = lab.probe(event.reference.episode, subtask).ok_or_else(stopped)?;
        let mut visits = Visits::default();
        lab.replay_probe(&reference, &reference.played, &mut visits);
        visited.extend(visits.states());
        let drop = event.reference.score - event.unrestored_score;
        let in_set: BTreeSet<(usize, u16)> =
            event.restoring.as_ref().map(|r| r.pairs.iter().copied().collect()).unwrap_or_default();
        earliest = Some(earliest.map_or(event.explained.episode, |e| e.min(event.explained.episode)));
        for pair in &event.pairs {
            named.push(NamedPair {
                event: event.index,
                agent: pair.agent,
                state: pair.state,
                before: pair.before,
                after: pair.after,
                in_restoring_set: in_set.contains(&(pair.agent, pair.state)),
                restored_alone: if drop > 0.0 { (pair.restored_score - event.unrestored_score) / drop } else { 0.0 },
                long_term: None,
            });
        }
    }
    if explained.is_empty() {
        let end = match selection.layer {
            Some(l) => lab.layer_ends().get(l - 1).map(|e| e.end_episode),
            None => Some(lab.moment().episode),
        };
        if let Some(row) = end.and_then(|e| usize::try_from(e).ok()).and_then(|e| e.checked_sub(1))
            && let Some(probe) = lab.probe(row, subtask)
        {
            let mut visits = Visits::default();
            lab.replay_probe(&probe, &probe.played, &mut visits);
            visited.extend(visits.states());
        }
    }
    let cll = lab.setup().memory() == MemoryKind::Cll;
    if cll && let Some(from) = earliest {
        long_term_fates(&lab, &explained, from, &mut named).ok_or_else(stopped)?;
    }
    if crate::interrupt::is_ending() {
        return Err(stopped());
    }
    Ok(RunFindings { source, events: explained.len(), named, visited, agent_steps: lab.counters().agent_steps, cll })
}

/// Fills in what long-term memory did with each named pair: replays the run from the earliest
/// explained moment to its end, noting the episodes that drew a named state's action from it.
fn long_term_fates(
    lab: &Lab,
    explained: &[explain::ExplainedEvent],
    from: usize,
    named: &mut [NamedPair],
) -> Option<()> {
    let snap = lab.snapshot();
    let final_layer = lab.setup().layers.len().saturating_sub(1);
    let explained_at = |event: usize| explained.iter().find(|e| e.index == event).map(|e| e.explained.episode);
    // The lost action's bits, and whether a layer before the final one stored one of them.
    let lost: Vec<(ActionMask, bool)> = named
        .iter()
        .map(|p| {
            let stored = snap.ltm.get(p.agent).is_some_and(|m| {
                m.entries(StateId(p.state))
                    .iter()
                    .any(|e| usize::from(e.layer) < final_layer && p.before & (1 << e.action.0) != 0)
            });
            (p.before, stored)
        })
        .collect();
    let mut drawn = vec![false; named.len()];
    let mut replay = lab.clone();
    replay.seek(Moment { episode: from as u64 + 1, time_step: 0 });
    while !replay.is_finished() {
        if crate::interrupt::is_ending() {
            return None;
        }
        let episode = replay.moment().episode as usize;
        replay.run_episode();
        let marks_now = replay.snapshot().marks;
        for (i, p) in named.iter().enumerate() {
            let after_moment = explained_at(p.event).is_some_and(|at| episode > at);
            let flags = marks_now.get(p.agent).and_then(|m| m.get(usize::from(p.state))).copied().unwrap_or(0);
            if after_moment && lost[i].1 && flags & marks::FROM_LTM != 0 {
                drawn[i] = true;
            }
        }
    }
    let end: &[WorkingMemory] = lab.snapshot().policies;
    for (i, p) in named.iter_mut().enumerate() {
        let now = end.get(p.agent).map_or(0, |t| t.pair_mask(StateId(p.state)));
        p.long_term =
            Some(LongTermFate { in_ltm: lost[i].1, reintroduced: drawn[i], recovered: now == lost[i].0 && now != 0 });
    }
    Some(())
}
