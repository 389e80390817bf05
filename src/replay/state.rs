//! The lab's state as data, for `snapshot-json NAME`: the moment, and for every run on screen
//! its scores, working and long-term memories, forgetting events and layer ends. The schema is
//! documented in docs/lessons.md ("snapshot-json"); `SCHEMA` changes with any change to it.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::ids::StateId;
use crate::memory::PairOrigin;
use crate::metrics::ForgettingEvent;
use crate::metrics::events::Point;
use crate::named::Named;
use crate::ui::App;

/// The schema's name and version.
pub(crate) const SCHEMA: &str = "cll-lab/replay-state/1";

#[derive(Debug, Serialize)]
pub(crate) struct LabState {
    pub(crate) schema: &'static str,
    pub(crate) name: String,
    pub(crate) scenario: String,
    pub(crate) seed: u64,
    pub(crate) moment: MomentState,
    pub(crate) runs: Vec<RunState>,
}

#[derive(Debug, Serialize)]
pub(crate) struct MomentState {
    /// Episodes done in the whole run.
    pub(crate) episode: u64,
    /// Time steps done in the running episode (0 between episodes).
    pub(crate) time_step: usize,
    /// The current layer, from 1.
    pub(crate) layer: usize,
    pub(crate) finished: bool,
}

#[derive(Debug, Serialize)]
pub(crate) struct RunState {
    pub(crate) memory: &'static str,
    /// Latest evaluation score of every subtask (absent before the first episode).
    pub(crate) scores: Option<BTreeMap<&'static str, f64>>,
    /// Highest recorded score of every subtask so far (absent before the first episode).
    pub(crate) best: Option<BTreeMap<&'static str, f64>>,
    /// Draws from long-term memory (EA mutations, Q-learning explorations), whether or not the
    /// pair changed.
    pub(crate) reintroductions: u64,
    pub(crate) working_memory: Vec<AgentPairs>,
    pub(crate) long_term_memory: Vec<AgentEntries>,
    pub(crate) events: Vec<EventState>,
    pub(crate) layer_ends: Vec<LayerEndState>,
}

#[derive(Debug, Serialize)]
pub(crate) struct AgentPairs {
    pub(crate) agent: String,
    /// Known states only, by state id.
    pub(crate) pairs: Vec<PairState>,
}

#[derive(Debug, Serialize)]
pub(crate) struct PairState {
    pub(crate) state: u16,
    pub(crate) label: String,
    pub(crate) action: u8,
    pub(crate) action_name: &'static str,
    pub(crate) origin: &'static str,
}

#[derive(Debug, Serialize)]
pub(crate) struct AgentEntries {
    pub(crate) agent: String,
    pub(crate) entries: Vec<EntryState>,
}

#[derive(Debug, Serialize)]
pub(crate) struct EntryState {
    pub(crate) state: u16,
    pub(crate) action: u8,
    /// The layer (from 1) whose end stored it.
    pub(crate) layer: u16,
    pub(crate) value: f64,
}

#[derive(Debug, Serialize)]
pub(crate) struct EventState {
    pub(crate) subtask: &'static str,
    /// The layer (from 1) the drop happened in.
    pub(crate) layer: usize,
    /// The score it fell from, the drop's first episode and its lowest point (episodes index
    /// the run's score curve, from 0).
    pub(crate) reference: Point,
    pub(crate) drop: Point,
    pub(crate) lowest: Point,
}

#[derive(Debug, Serialize)]
pub(crate) struct LayerEndState {
    pub(crate) layer: usize,
    pub(crate) end_episode: u64,
    pub(crate) scores: BTreeMap<&'static str, f64>,
    pub(crate) ltm_entries: Vec<usize>,
}

fn origin_name(origin: PairOrigin) -> &'static str {
    match origin {
        PairOrigin::Random => "random",
        PairOrigin::Mutation => "mutation",
        PairOrigin::LongTerm => "long-term",
        PairOrigin::Given => "given",
    }
}

impl LabState {
    /// The state of every run of `app`, under `name`.
    pub(crate) fn of(name: &str, app: &App) -> Self {
        let lead = app.lead().snapshot();
        let moment = MomentState {
            episode: lead.position.episode,
            time_step: lead.moment().time_step,
            layer: lead.position.layer + 1,
            finished: lead.position.finished,
        };
        let runs = app.sides().iter().map(|side| run_state(&side.lab, side.events_now())).collect();
        Self {
            schema: SCHEMA,
            name: name.to_string(),
            scenario: lead.setup.source.clone(),
            seed: lead.setup.scenario.seed,
            moment,
            runs,
        }
    }
}

fn run_state(lab: &crate::lab::Lab, events: &[ForgettingEvent]) -> RunState {
    let snap = lab.snapshot();
    let ids: Vec<&'static str> = snap.info.subtasks.iter().map(|s| s.id).collect();
    let by_id =
        |values: &[f64]| -> BTreeMap<&'static str, f64> { ids.iter().copied().zip(values.iter().copied()).collect() };
    let scores = snap.curve.len().checked_sub(1).map(|last| by_id(snap.curve.episode(last)));
    let agent = |i: usize| snap.info.agent_names.get(i).cloned().unwrap_or_else(|| i.to_string());
    let working_memory = snap
        .policies
        .iter()
        .enumerate()
        .map(|(i, memory)| AgentPairs {
            agent: agent(i),
            pairs: memory
                .known_states()
                .filter_map(|state| {
                    let action = memory.action(state)?;
                    Some(PairState {
                        state: state.0,
                        label: lab.state_label(state),
                        action: action.0,
                        action_name: snap.info.action_names.get(usize::from(action.0)).copied().unwrap_or("?"),
                        origin: memory.origin(state).map_or("random", origin_name),
                    })
                })
                .collect(),
        })
        .collect();
    let long_term_memory = snap
        .ltm
        .iter()
        .enumerate()
        .map(|(i, ltm)| AgentEntries {
            agent: agent(i),
            entries: ltm
                .states()
                .flat_map(|state: StateId| {
                    ltm.entries(state).iter().map(move |e| EntryState {
                        state: state.0,
                        action: e.action.0,
                        layer: e.layer + 1,
                        value: e.value,
                    })
                })
                .collect(),
        })
        .collect();
    let events = events
        .iter()
        .map(|e| EventState {
            subtask: ids.get(e.subtask).copied().unwrap_or("?"),
            layer: e.layer + 1,
            reference: e.reference,
            drop: e.drop,
            lowest: e.lowest,
        })
        .collect();
    let layer_ends = snap
        .layer_ends
        .iter()
        .map(|end| LayerEndState {
            layer: end.layer + 1,
            end_episode: end.end_episode,
            scores: by_id(&end.scores),
            ltm_entries: end.ltm_entries.clone(),
        })
        .collect();
    RunState {
        memory: snap.setup.memory().name(),
        scores,
        best: (!snap.curve.is_empty())
            .then(|| (0..ids.len()).filter_map(|j| Some((ids[j], crate::claim::highest(snap.curve, j)?))).collect()),
        reintroductions: snap.counters.decisions.ltm_draws,
        working_memory,
        long_term_memory,
        events,
        layer_ends,
    }
}
