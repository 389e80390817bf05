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
pub const SCHEMA: &str = "cll-lab/replay-state/1";

#[derive(Debug, Serialize)]
pub struct LabState {
    pub schema: &'static str,
    pub name: String,
    pub scenario: String,
    pub seed: u64,
    pub moment: MomentState,
    pub runs: Vec<RunState>,
}

#[derive(Debug, Serialize)]
pub struct MomentState {
    /// Episodes done in the whole run.
    pub episode: u64,
    /// Time steps done in the running episode (0 between episodes).
    pub time_step: usize,
    /// The current layer, from 1.
    pub layer: usize,
    pub finished: bool,
}

#[derive(Debug, Serialize)]
pub struct RunState {
    pub memory: &'static str,
    /// Latest evaluation score of every subtask (absent before the first episode).
    pub scores: Option<BTreeMap<&'static str, f64>>,
    /// Highest recorded score of every subtask so far (absent before the first episode).
    pub best: Option<BTreeMap<&'static str, f64>>,
    /// Draws from long-term memory (EA mutations, Q-learning explorations), whether or not the
    /// pair changed.
    pub reintroductions: u64,
    pub working_memory: Vec<AgentPairs>,
    pub long_term_memory: Vec<AgentEntries>,
    pub events: Vec<EventState>,
    pub layer_ends: Vec<LayerEndState>,
}

#[derive(Debug, Serialize)]
pub struct AgentPairs {
    pub agent: String,
    /// Known states only, by state id.
    pub pairs: Vec<PairState>,
}

#[derive(Debug, Serialize)]
pub struct PairState {
    pub state: u16,
    pub label: String,
    pub action: u8,
    pub action_name: &'static str,
    pub origin: &'static str,
}

#[derive(Debug, Serialize)]
pub struct AgentEntries {
    pub agent: String,
    pub entries: Vec<EntryState>,
}

#[derive(Debug, Serialize)]
pub struct EntryState {
    pub state: u16,
    pub action: u8,
    /// The layer (from 1) whose end stored it.
    pub layer: u16,
    pub value: f64,
}

#[derive(Debug, Serialize)]
pub struct EventState {
    pub subtask: &'static str,
    /// The layer (from 1) the drop happened in.
    pub layer: usize,
    /// The score it fell from, the drop's first episode and its lowest point (episodes index
    /// the run's score curve, from 0).
    pub reference: Point,
    pub drop: Point,
    pub lowest: Point,
}

#[derive(Debug, Serialize)]
pub struct LayerEndState {
    pub layer: usize,
    pub end_episode: u64,
    pub scores: BTreeMap<&'static str, f64>,
    pub ltm_entries: Vec<usize>,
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
    pub fn of(name: &str, app: &App) -> Self {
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
