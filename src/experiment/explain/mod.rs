//! `cll explain`: from a forgetting event to the pairs behind it. For each event of a run
//! ([`crate::metrics::events`]) the working memories at the reference moment and at the drop
//! are compared; every pair whose action changed (for Q-learning: whose greedy actions changed)
//! is named with when and why it changed and how often the dropped subtask's evaluation met its
//! state; then that evaluation is replayed at the drop, with the same random stream, once per
//! changed pair restored alone and once with all restored.
//!
//! Everything here works from the run's checkpoints and replays; the run itself does no extra
//! work for it.

mod attribute;
mod command;
mod history;
mod json;
mod markdown;

use serde::Serialize;

pub use attribute::{RestoredPair, Visits, explain_event, explain_event_at_row, explain_events};
pub use command::{ExplainOptions, explain_command};
pub use history::{HistoryReplay, LayerEndValue, LongTermValue, Pair, PairChange, PairHistory, Progress, pair_history};
pub use json::Printed;

use crate::ids::StateId;
use crate::lab::Lab;
use crate::learners::Change;
use crate::learners::marks;
use crate::memory::ActionMask;
use crate::metrics::events::Point;

/// Schema id of `cll explain --format json`.
pub(crate) const EXPLAIN_SCHEMA: &str = "cll-explain/1";

/// Why a pair changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// An EA mutation redrew the action at random.
    Mutation,
    /// The new action came from long-term memory (a CLL reintroduction).
    Ltm,
    /// Q-learning updates moved the state's greedy action.
    QUpdate,
    /// The state was met for the first time and got a random action.
    FirstVisit,
    /// CLL averaged stored Q-values back into the row before the final layer.
    Averaging,
    /// The scenario's initial policy wrote it.
    Given,
}

crate::named!(
    Cause,
    "cause",
    Cause::Mutation => "mutation",
    Cause::Ltm => "ltm",
    Cause::QUpdate => "q_update",
    Cause::FirstVisit => "first_visit",
    Cause::Averaging => "averaging",
    Cause::Given => "given",
);

impl Cause {
    /// Why `agent`'s pair in `state` changed in the episode `lab` has just run, `before` being
    /// its mask before. CLL's averaging at a layer's end is not an episode's doing: the callers
    /// tell it apart by comparing the recorded policy with the present one.
    fn of(lab: &Lab, agent: usize, state: StateId, before: ActionMask) -> Self {
        let snap = lab.snapshot();
        let flags = snap.marks.get(agent).and_then(|m| m.get(state.index())).copied().unwrap_or(0);
        if flags & marks::FROM_LTM != 0 {
            Cause::Ltm
        } else if flags & marks::NEW != 0 || before == 0 {
            Cause::FirstVisit
        } else {
            match lab.setup().learner().change() {
                Change::ValueUpdate => Cause::QUpdate,
                Change::Mutation => Cause::Mutation,
            }
        }
    }
}

/// A pair that changed between an event's reference moment and its drop (as JSON: [`Printed`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ChangedPair {
    pub agent: usize,
    pub(crate) agent_name: String,
    pub state: u16,
    pub(crate) state_label: String,
    /// The action (or tied greedy actions) at the reference moment, and at the drop; 0 where
    /// the policy held no action for the state.
    pub before: ActionMask,
    pub after: ActionMask,
    /// The episode (0-based) after which the pair last changed to its drop value.
    pub changed_at: Option<usize>,
    /// The layer (1-based) whose start made that change (CLL's Q-averaging), if one did.
    pub at_layer_start: Option<usize>,
    pub cause: Option<Cause>,
    /// Decisions in the state during the dropped subtask's evaluation at each moment.
    pub(crate) visits_reference: u32,
    pub(crate) visits_drop: u32,
    /// The drop's evaluation replayed with this pair alone restored.
    pub restored_score: f64,
}

/// Which moment of an event is explained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum At {
    /// The first episode of the drop.
    #[default]
    Drop,
    /// The drop's lowest score.
    Lowest,
}

crate::named!(At, "moment", At::Drop => "drop", At::Lowest => "lowest");

/// How a recorded score was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measured {
    /// A greedy evaluation of the policy.
    Evaluation,
    /// The score of the training episode that measured it (Q-learning's explores; the EA's is
    /// its accepted offspring's).
    Training,
}

/// A small set of pairs whose restoring ends the drop (brings the score back within the event
/// threshold of the reference): no pair of it can be left out alone.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Restoring {
    /// (agent index, state id) of each pair.
    pub pairs: Vec<(usize, u16)>,
    /// The same pairs, in the same order, by name: the agent's and the state's words.
    pub named: Vec<RestoredPair>,
    pub score: f64,
}

/// One event with its pairs, ranked by the score restoring each gives back (as JSON: [`Printed`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ExplainedEvent {
    /// 1-based, in the order of the run's events.
    pub index: usize,
    pub subtask: String,
    /// 1-based layer during which the drop happened.
    pub(crate) layer: usize,
    pub reference: Point,
    /// How the reference score was measured.
    pub reference_measured_by: Measured,
    pub drop: Point,
    pub(crate) lowest: Point,
    /// The moment the pairs below are compared at (`drop` or `lowest`).
    pub(crate) explained_at: At,
    /// Its curve row and recorded score.
    pub explained: Point,
    pub pairs: Vec<ChangedPair>,
    /// The drop's evaluation replayed with every named pair restored, and with none.
    pub restored_all_score: f64,
    pub unrestored_score: f64,
    /// The drop's evaluation replayed on the whole policy of the reference moment: what the
    /// reference policy scores when measured as the drop was.
    pub reference_policy_score: f64,
    /// The score from which the drop counts as ended (the reference less the event threshold).
    pub ended_from: f64,
    /// The smallest set that ends the drop; `None` when restoring every changed pair does not.
    pub restoring: Option<Restoring>,
    /// Scores are whole numbers (LO*TZ counts).
    pub(crate) integral: bool,
}

/// What `cll explain` finds; its JSON object (schema `cll-explain/1`) is [`Printed`].
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    pub schema: &'static str,
    pub(crate) version: &'static str,
    /// The scenario, seed, learner, memory and profile.
    pub(crate) run: crate::experiment::RunHeader,
    /// Every forgetting event of the run, before any filter.
    pub(crate) events_in_run: Option<usize>,
    pub events: Option<Vec<ExplainedEvent>>,
    /// With `--pair`: `pair` (the pair at the layer ends and in long-term memory) and `history`.
    pub history: Option<PairHistory>,
    /// The filters asked for, as the command line gives them (for "no event matches").
    pub(crate) filters: Vec<String>,
}

impl Explanation {
    /// The header of an explanation of `lab`'s run.
    pub(crate) fn of(lab: &Lab) -> Self {
        Self {
            schema: EXPLAIN_SCHEMA,
            version: env!("CARGO_PKG_VERSION"),
            run: crate::experiment::RunHeader::of(lab),
            events_in_run: None,
            events: None,
            history: None,
            filters: Vec::new(),
        }
    }
}

/// What `cll explain` is asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Request {
    /// Only events of this subtask (its id).
    pub subtask: Option<String>,
    /// Only events during this layer (1-based).
    pub layer: Option<usize>,
    /// Only this event (1-based, among all the run's events).
    pub event: Option<usize>,
    /// A pair's history instead of events: the agent (its name or 0-based index) and the state.
    pub pair: Option<(String, u16)>,
    /// The moment of each event to explain.
    pub at: At,
}

impl Request {
    /// The event filters as command-line options.
    fn filters(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(k) = self.event {
            out.push(format!("--event {k}"));
        }
        if let Some(s) = &self.subtask {
            out.push(format!("--subtask {}", crate::text::clean(s)));
        }
        if let Some(l) = self.layer {
            out.push(format!("--layer {l}"));
        }
        out
    }
}

/// The states `text` may name for `--pair`: its id, or every state its words name as the lab
/// shows them (any case, spaces as they come; a domain may give unreachable states the words
/// of a reachable one). An id the domain does not have is left for [`explain`] to refuse.
pub(crate) fn states_named(lab: &Lab, text: &str) -> crate::error::Result<Vec<u16>> {
    if let Ok(id) = text.trim().parse::<u16>() {
        return Ok(vec![id]);
    }
    let words = |t: &str| t.split_whitespace().map(str::to_lowercase).collect::<Vec<_>>().join(" ");
    let wanted = words(text);
    let states = u16::try_from(lab.snapshot().info.states).unwrap_or(u16::MAX);
    let labels: Vec<(u16, String)> = (0..states).map(|s| (s, lab.state_label(StateId(s)))).collect();
    let named: Vec<u16> = labels.iter().filter(|(_, l)| words(l) == wanted).map(|(s, _)| *s).collect();
    if !named.is_empty() {
        return Ok(named);
    }
    let near: Vec<String> = labels
        .iter()
        .filter(|(_, l)| words(l).contains(&wanted))
        .take(6)
        .map(|(_, l)| format!("{:?}", crate::text::clean(l)))
        .collect();
    let shown = if near.is_empty() {
        labels.iter().take(3).map(|(_, l)| format!("{:?}", crate::text::clean(l))).collect::<Vec<_>>().join(", ")
    } else {
        near.join(", ")
    };
    Err(crate::error::Error::Usage(format!(
        "--pair: no state {:?}; a state is its id (0 to {}) or its words as the lab shows them ({}{})",
        crate::text::clean(text),
        states.saturating_sub(1),
        if near.is_empty() { "such as " } else { "those with these words: " },
        shown
    )))
}

/// Of the states `text` named ([`states_named`]), the one the run met: the only one, or the
/// only one any agent's policy held at a layer end or holds now.
pub(crate) fn state_met(lab: &Lab, text: &str, named: &[u16]) -> crate::error::Result<u16> {
    if let [only] = named {
        return Ok(*only);
    }
    let snap = lab.snapshot();
    let met = |s: u16| {
        snap.policies.iter().any(|t| t.pair_mask(StateId(s)) != 0)
            || lab
                .layer_ends()
                .iter()
                .any(|e| e.policies.iter().any(|p| p.masks.get(usize::from(s)).is_some_and(|m| *m != 0)))
    };
    let met: Vec<u16> = named.iter().copied().filter(|&s| met(s)).collect();
    match met.as_slice() {
        [only] => Ok(*only),
        _ => Err(crate::error::Error::Usage(format!(
            "--pair: {:?} names states {} ({}); give the id",
            crate::text::clean(text),
            named.iter().map(u16::to_string).collect::<Vec<_>>().join(", "),
            if met.is_empty() {
                "the run met none of them".to_string()
            } else {
                format!("the run met {}", met.iter().map(u16::to_string).collect::<Vec<_>>().join(", "))
            }
        ))),
    }
}

/// Runs `lab` to its end and explains it; `pair` (agent, state id or words) asks for a pair's
/// history. Words that name no state are refused before the run, those that name several
/// states the run met after it.
pub(crate) fn run_and_explain(
    mut lab: Lab,
    mut request: Request,
    pair: Option<(String, String)>,
) -> crate::error::Result<Explanation> {
    let named = match &pair {
        Some((_, state)) => states_named(&lab, state)?,
        None => Vec::new(),
    };
    lab.navigate();
    lab.run_to_end();
    if let Some((agent, state)) = pair {
        request.pair = Some((agent, state_met(&lab, &state, &named)?));
    }
    explain(&lab, &request)
}

/// The explanation of a finished run's events (or of one pair's history).
pub fn explain(lab: &Lab, request: &Request) -> crate::error::Result<Explanation> {
    use crate::error::Error;
    let snap = lab.snapshot();
    let info = snap.info;
    let mut out = Explanation::of(lab);
    if let Some((agent, state)) = &request.pair {
        let index = info
            .agent_names
            .iter()
            .position(|n| n == agent)
            .or_else(|| agent.parse::<usize>().ok().filter(|&i| i < info.agents()))
            .ok_or_else(|| {
                Error::Usage(format!(
                    "--pair: no agent {agent:?}; the run's agents are {} (or 0 to {})",
                    info.agent_names.join(", "),
                    info.agents().saturating_sub(1)
                ))
            })?;
        out.history = Some(pair_history(lab, index, *state).ok_or_else(|| {
            Error::Usage(format!(
                "--pair: no state {state}; the domain's states are 0 to {}",
                info.states.saturating_sub(1)
            ))
        })?);
        return Ok(out);
    }
    let subtask = match &request.subtask {
        Some(id) => Some(info.subtask(id).ok_or_else(|| {
            Error::Usage(format!("--subtask: unknown subtask {id:?}; allowed: {}", info.subtask_ids().join(", ")))
        })?),
        None => None,
    };
    let layers = lab.setup().layers.len();
    if let Some(layer) = request.layer.filter(|l| !(1..=layers).contains(l)) {
        return Err(Error::Usage(format!("--layer: no layer {layer}; the run has layers 1 to {layers}")));
    }
    let mut finder = crate::metrics::EventFinder::default();
    lab.update_events(&mut finder);
    let events = finder.events;
    if let Some(k) = request.event.filter(|k| *k == 0 || *k > events.len()) {
        return Err(Error::Usage(match events.len() {
            0 => format!("--event {k}: the run has no forgetting event"),
            n => format!("--event {k}: the run has {n} forgetting events (1 to {n})"),
        }));
    }
    out.events_in_run = Some(events.len());
    out.filters = request.filters();
    out.events = Some(explain_events(lab, &events, request.at, |index, e| {
        request.event.is_none_or(|k| k == index)
            && subtask.is_none_or(|j| j.index() == e.subtask)
            && request.layer.is_none_or(|l| l == e.layer + 1)
    }));
    Ok(out)
}
