//! The view model: everything a frame shows, built from the engine's snapshots and the lab's
//! state. Rendering reads only this.

use super::app::{App, Panel, SPEEDS};
use super::keymap::BINDINGS;
use crate::domains::WorldView;
use crate::domains::lotz::UNDECIDED;
use crate::engine::{LayerEnd, Snapshot};
use crate::ids::StateId;
use crate::learners::marks;
use crate::memory::{ActionMask, PairOrigin, WorkingMemory};
use crate::named::Named;
use crate::scenario::{DomainConfig, LearnerKind, MemoryKind};
use crate::text::clean;

/// One frame's worth of data.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewModel {
    pub status: Status,
    pub runs: Vec<RunView>,
    pub focus: Panel,
    pub scroll: Vec<usize>,
    /// The help overlay's lines (keys, what they do), when open.
    pub help: Option<Vec<(String, String)>>,
    pub prompt: Option<String>,
    pub color: bool,
    /// Guided mode: the narration on screen.
    pub narration: Option<Narration>,
}

/// The walkthrough's narration pane.
#[derive(Clone, Debug, PartialEq)]
pub struct Narration {
    pub title: String,
    /// 1-based step on screen (0 before the first).
    pub step: usize,
    pub steps: usize,
    pub text: String,
    /// What Enter does now.
    pub hint: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    pub scenario: String,
    pub profile: String,
    pub learner: String,
    pub memory: String,
    pub seed: u64,
    /// `2/3`.
    pub layer: String,
    pub episode: String,
    pub time_step: String,
    pub speed: String,
    /// playing, paused, finished, or what the lab is running to.
    pub activity: String,
    pub notice: Option<String>,
}

/// One run's panels.
#[derive(Clone, Debug, PartialEq)]
pub struct RunView {
    /// `LL` or `CLL`.
    pub memory: MemoryKind,
    pub world: WorldModel,
    pub agents: Vec<AgentRow>,
    pub agent_name: String,
    /// Q-learning: the short action names heading the value columns.
    pub q_actions: Option<Vec<String>>,
    pub pairs: Vec<PairRow>,
    pub ltm: Vec<LtmRow>,
    pub layer_ends: LayerEndsModel,
    pub scores: ScoresModel,
}

#[derive(Clone, Debug, PartialEq)]
pub enum WorldModel {
    Uav(UavGrid),
    Lotz(LotzStrip),
}

#[derive(Clone, Debug, PartialEq)]
pub struct UavGrid {
    pub width: usize,
    pub height: usize,
    /// Row-major: cells any UAV occupied in this episode.
    pub visited: Vec<bool>,
    pub visited_count: usize,
    pub depots: Vec<(i32, i32)>,
    pub uavs: Vec<UavMark>,
    pub task: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct UavMark {
    pub letter: char,
    pub x: i32,
    pub y: i32,
    pub grounded: bool,
    pub active: bool,
    pub target: Option<(i32, i32)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LotzStrip {
    /// The policy's bit for every position (`None`: not yet met).
    pub policy: Vec<Option<u8>>,
    /// The running (or last) episode's bits; [`UNDECIDED`] for bits not reached yet.
    pub episode: Vec<u8>,
    /// Bits whose pair mutated in this episode.
    pub mutated: Vec<bool>,
    pub lo: usize,
    pub tz: usize,
    /// Long-term memory: per layer of origin, the stored bit of every position.
    pub stored: Vec<(u16, Vec<Option<u8>>)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AgentRow {
    pub name: String,
    pub selected: bool,
    /// e.g. `air`, `ground`, `out`; empty for LO*TZ.
    pub condition: String,
    pub fuel: Option<f64>,
    pub state: String,
    pub action: String,
    pub reward: Option<f64>,
}

/// One known state of the selected agent's working memory.
#[derive(Clone, Debug, PartialEq)]
pub struct PairRow {
    pub state: u16,
    pub label: String,
    /// The action (EA) or the greedy actions (Q-learning), by short name.
    pub action: String,
    /// Q-learning: the row of values; the greedy ones are in `greedy`.
    pub values: Option<Vec<f64>>,
    pub greedy: ActionMask,
    /// Differs from the pair at the start of the layer.
    pub changed: bool,
    /// Back to an earlier layer end's pair after a later layer end had changed it.
    pub reverted: bool,
    /// Mutated (or redrawn) in the running episode.
    pub mutated: bool,
    /// Differs from the other run's pair (`--memory both`).
    pub differs: bool,
    pub origin: char,
    /// The selected agent's latest state.
    pub current: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LtmRow {
    pub label: String,
    /// `action@layer` per stored entry, in storing order.
    pub entries: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct LayerEndsModel {
    /// `L1`, `L2`, ... for the layer ends so far.
    pub headers: Vec<String>,
    pub rows: Vec<(String, Vec<EndCell>)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct EndCell {
    pub action: String,
    pub changed: bool,
    pub reverted: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ScoresModel {
    /// Subtask ids, in curve order.
    pub subtasks: Vec<String>,
    /// Per subtask, (episode, score as a fraction of the subtask's highest).
    pub series: Vec<Vec<(f64, f64)>>,
    /// Episodes at which a layer ends (planned, from the schedule and the layers run so far).
    pub boundaries: Vec<f64>,
    /// (episode, subtask, fraction) of every forgetting event.
    pub events: Vec<(f64, usize, f64)>,
    pub total_episodes: f64,
    /// The running layer, as `L2 Take-off and survey`.
    pub layer: String,
    /// The latest recorded score of every subtask, as shown (raw counts for LO*TZ).
    pub latest: Vec<String>,
}

/// The origin letter of a pair.
pub fn origin_char(origin: Option<PairOrigin>) -> char {
    match origin {
        Some(PairOrigin::Random) => 'r',
        Some(PairOrigin::Mutation) => 'm',
        Some(PairOrigin::LongTerm) => 'L',
        Some(PairOrigin::Given) => 'g',
        None => ' ',
    }
}

/// Most points a score series keeps (the chart is never wider).
const MAX_POINTS: usize = 400;

impl ViewModel {
    pub fn build(app: &App) -> Self {
        let runs: Vec<RunView> = app.runs.iter().map(|run| run_view(app, &run.lab, &run.events.events)).collect();
        let runs = mark_differences(runs);
        Self {
            status: status(app),
            runs,
            focus: app.focus,
            scroll: app.scroll.to_vec(),
            help: app
                .help
                .then(|| BINDINGS.iter().map(|b| (b.label.to_string(), b.help.to_string())).collect::<Vec<_>>()),
            prompt: app.prompt.clone(),
            color: app.color,
            narration: app.guide.as_ref().map(|g| {
                let text = g.shown.and_then(|i| g.lesson.steps.get(i)).map_or(String::new(), |s| clean(&s.say));
                let hint = if app.goal.is_some() {
                    "running to the next step…".to_string()
                } else if app.lesson_done() {
                    "the lesson is over · q quits".to_string()
                } else {
                    "Enter: next step · the usual keys still work".to_string()
                };
                Narration {
                    title: clean(&g.lesson.title),
                    step: g.shown.map_or(0, |i| i + 1),
                    steps: g.lesson.steps.len(),
                    text,
                    hint,
                }
            }),
        }
    }

    pub fn scroll_of(&self, panel: Panel) -> usize {
        self.scroll.get(super::app::PANELS.iter().position(|p| *p == panel).unwrap_or(0)).copied().unwrap_or(0)
    }
}

/// How many lines a panel's content has (for clamping its scroll).
pub fn content_lines(app: &App, panel: Panel) -> usize {
    // The panels of every run scroll together, so the longest one sets the limit.
    app.runs.iter().map(|run| run_content_lines(app, &run.lab, panel)).max().unwrap_or(0)
}

fn run_content_lines(app: &App, lab: &crate::lab::Lab, panel: Panel) -> usize {
    let snap = lab.snapshot();
    let agent = app.agent.min(snap.policies.len().saturating_sub(1));
    match panel {
        Panel::WorkingMemory => shown_policy(&snap, agent).map_or(0, WorkingMemory::len),
        // Two lines a state: the state, then its entries.
        Panel::LongTermMemory => snap.ltm.get(agent).map_or(0, |m| 2 * m.states().count()),
        Panel::LayerEnds => layer_end_states(snap.layer_ends, agent).len(),
        Panel::Agents => snap.info.agents(),
        Panel::World => match snap.world {
            WorldView::Lotz(_) => snap.ltm.get(agent).map_or(0, |m| m.len() / snap.info.states.max(1)) + 4,
            WorldView::Uav(_) => 0,
        },
        Panel::Scores => 0,
    }
}

fn status(app: &App) -> Status {
    let lab = app.lead();
    let snap = lab.snapshot();
    let setup = snap.setup;
    let p = snap.position;
    let layers = setup.layers.len();
    let memory = if app.runs.len() > 1 { "ll | cll".to_string() } else { setup.memory().name().to_string() };
    let activity = if let Some(goal) = app.goal {
        format!("{}…", goal.label())
    } else if app.all_finished() {
        "finished".into()
    } else if app.playing {
        "playing".into()
    } else {
        "paused".into()
    };
    Status {
        scenario: clean(&setup.scenario.name),
        profile: setup.profile().name().to_string(),
        learner: setup.learner().name().to_string(),
        memory,
        seed: setup.seed(),
        layer: format!("{}/{}", p.layer + 1, layers),
        episode: format!("{}/{}", p.episode, setup.total_episodes()),
        time_step: format!("{}/{}", snap.time_step, snap.episode_length),
        speed: SPEEDS[app.speed].label(),
        activity,
        notice: app.notice.as_deref().map(clean),
    }
}

/// The policy the selected agent is playing: the offspring during an EA episode, else the parent.
fn shown_policy<'a>(snap: &Snapshot<'a>, agent: usize) -> Option<&'a WorkingMemory> {
    snap.candidate.and_then(|c| c.get(agent)).or_else(|| snap.policies.get(agent))
}

fn label_mask(labels: &[&str], mask: ActionMask) -> String {
    let names: Vec<&str> = (0..8).filter(|a| mask & (1 << a) != 0).filter_map(|a| labels.get(a).copied()).collect();
    match names.len() {
        0 => "·".into(),
        1 => names[0].to_string(),
        n => format!("{}+{}", names[0], n - 1),
    }
}

/// Whether `now` returns to an earlier layer end's pair that a later layer end had changed.
fn is_reversion(history: &[ActionMask], now: ActionMask) -> bool {
    if now == 0 {
        return false;
    }
    history.iter().enumerate().any(|(i, &then)| then == now && history[i + 1..].iter().any(|&later| later != then))
}

fn run_view(app: &App, lab: &crate::lab::Lab, events: &[crate::metrics::ForgettingEvent]) -> RunView {
    let snap = lab.snapshot();
    let info = snap.info;
    let agent = app.agent.min(info.agents().saturating_sub(1));
    let labels = &info.action_labels;
    let q = snap.setup.learner() == LearnerKind::Q;
    let ends = snap.layer_ends;
    let history = |s: usize| -> Vec<ActionMask> {
        ends.iter().map(|e| e.policies.get(agent).and_then(|p| p.masks.get(s)).copied().unwrap_or(0)).collect()
    };
    let current_state = match snap.world {
        WorldView::Uav(w) => w.uavs.get(agent).and_then(|u| u.last_state),
        WorldView::Lotz(w) => (w.t > 0).then(|| StateId((w.t - 1) as u16)),
    };
    let mut pairs = Vec::new();
    if let Some(policy) = shown_policy(&snap, agent) {
        for s in policy.known_states() {
            let mask = policy.pair_mask(s);
            let past = history(s.index());
            let start = past.last().copied().unwrap_or(0);
            let m = snap.marks.get(agent).and_then(|m| m.get(s.index())).copied().unwrap_or(0);
            pairs.push(PairRow {
                state: s.0,
                label: clean(&lab.state_label(s)),
                action: label_mask(labels, mask),
                values: q.then(|| policy.values(s).to_vec()),
                greedy: mask,
                changed: start != 0 && start != mask,
                reverted: is_reversion(&past, mask),
                mutated: m & (marks::MUTATED | marks::FROM_LTM) != 0,
                differs: false,
                origin: origin_char(policy.origin(s)),
                current: current_state == Some(s),
            });
        }
    }
    let ltm = snap
        .ltm
        .get(agent)
        .map(|memory| {
            memory
                .states()
                .map(|s| LtmRow {
                    label: clean(&lab.state_label(s)),
                    entries: memory
                        .entries(s)
                        .iter()
                        .map(|e| format!("{}@L{}", labels.get(e.action.index()).copied().unwrap_or("?"), e.layer + 1))
                        .collect(),
                })
                .collect()
        })
        .unwrap_or_default();
    RunView {
        memory: snap.setup.memory(),
        world: world_model(&snap, agent),
        agents: agent_rows(lab, &snap, agent),
        agent_name: clean(info.agent_names.get(agent).map_or("", String::as_str)),
        q_actions: q.then(|| labels.iter().map(|l| l.to_string()).collect()),
        pairs,
        ltm,
        layer_ends: layer_ends_model(lab, ends, agent, labels),
        scores: scores_model(&snap, events),
    }
}

fn world_model(snap: &Snapshot<'_>, agent: usize) -> WorldModel {
    match snap.world {
        WorldView::Uav(w) => {
            let depots = match &snap.setup.scenario.domain {
                DomainConfig::Uav(c) => c.depots.iter().map(|d| (d.x, d.y)).collect(),
                DomainConfig::Lotz(_) => Vec::new(),
            };
            let mut visited = vec![false; w.width * w.height];
            for y in 0..w.height {
                for x in 0..w.width {
                    visited[y * w.width + x] = w.visited.contains(x, y);
                }
            }
            let names = &snap.info.agent_names;
            WorldModel::Uav(UavGrid {
                width: w.width,
                height: w.height,
                visited,
                visited_count: w.visited_count,
                depots,
                uavs: w
                    .uavs
                    .iter()
                    .enumerate()
                    .map(|(k, u)| UavMark {
                        letter: names.get(k).and_then(|n| n.chars().next()).unwrap_or('?'),
                        x: u.x,
                        y: u.y,
                        grounded: u.grounded,
                        active: u.active,
                        target: u.destination,
                    })
                    .collect(),
                task: snap.info.subtasks.get(w.subtask.index()).map_or("", |s| s.name).to_string(),
            })
        }
        WorldView::Lotz(w) => {
            let n = w.bits.len();
            let policy_memory = shown_policy(snap, agent);
            let policy: Vec<Option<u8>> =
                (0..n).map(|i| policy_memory.and_then(|p| p.action(StateId(i as u16))).map(|a| a.0)).collect();
            let lo = policy.iter().take_while(|b| **b == Some(1)).count();
            let tz = policy.iter().rev().take_while(|b| **b == Some(0)).count();
            let marks = snap.marks.get(agent);
            let mutated =
                (0..n).map(|i| marks.and_then(|m| m.get(i)).is_some_and(|m| m & marks::MUTATED != 0)).collect();
            let mut stored: Vec<(u16, Vec<Option<u8>>)> = Vec::new();
            if let Some(memory) = snap.ltm.get(agent) {
                for s in memory.states() {
                    for e in memory.entries(s) {
                        let row = match stored.iter().position(|(l, _)| *l == e.layer) {
                            Some(i) => i,
                            None => {
                                stored.push((e.layer, vec![None; n]));
                                stored.len() - 1
                            }
                        };
                        if let Some(cell) = stored[row].1.get_mut(s.index()) {
                            *cell = Some(e.action.0);
                        }
                    }
                }
            }
            stored.sort_by_key(|(l, _)| *l);
            WorldModel::Lotz(LotzStrip { policy, episode: w.bits.clone(), mutated, lo, tz, stored })
        }
    }
}

fn agent_rows(lab: &crate::lab::Lab, snap: &Snapshot<'_>, selected: usize) -> Vec<AgentRow> {
    let labels = &snap.info.action_labels;
    match snap.world {
        WorldView::Uav(w) if w.uavs.is_empty() => snap
            .info
            .agent_names
            .iter()
            .enumerate()
            .map(|(k, name)| AgentRow {
                name: clean(name),
                selected: k == selected,
                condition: String::new(),
                fuel: None,
                state: "waiting for the first episode".into(),
                action: "-".into(),
                reward: None,
            })
            .collect(),
        WorldView::Uav(w) => w
            .uavs
            .iter()
            .enumerate()
            .map(|(k, u)| AgentRow {
                name: clean(snap.info.agent_names.get(k).map_or("?", String::as_str)),
                selected: k == selected,
                condition: if !u.active {
                    "out".into()
                } else if u.grounded {
                    "gnd".into()
                } else {
                    "air".into()
                },
                fuel: Some(u.fuel),
                state: u.last_state.map_or_else(|| "-".into(), |s| clean(&lab.state_label(s))),
                action: u.last_action.map_or("-", |a| labels.get(a.index()).copied().unwrap_or("?")).to_string(),
                reward: u.last_reward,
            })
            .collect(),
        WorldView::Lotz(w) => {
            let decided = w.bits.iter().filter(|b| **b != UNDECIDED).count();
            vec![AgentRow {
                name: clean(snap.info.agent_names.first().map_or("?", String::as_str)),
                selected: true,
                condition: String::new(),
                fuel: None,
                state: format!("{decided}/{} bits decided", w.bits.len()),
                action: w.t.checked_sub(1).and_then(|i| w.bits.get(i)).map_or("-".into(), |b| b.to_string()),
                reward: snap.last.map(|o| o.score),
            }]
        }
    }
}

/// The states known at any layer end of `agent`, in id order.
fn layer_end_states(ends: &[LayerEnd], agent: usize) -> Vec<usize> {
    let states = ends.first().and_then(|e| e.policies.get(agent)).map_or(0, |p| p.masks.len());
    (0..states).filter(|&s| ends.iter().any(|e| e.policies.get(agent).is_some_and(|p| p.masks[s] != 0))).collect()
}

fn layer_ends_model(lab: &crate::lab::Lab, ends: &[LayerEnd], agent: usize, labels: &[&str]) -> LayerEndsModel {
    let headers = ends.iter().map(|e| format!("L{}", e.layer + 1)).collect();
    let rows = layer_end_states(ends, agent)
        .into_iter()
        .map(|s| {
            let history: Vec<ActionMask> =
                ends.iter().map(|e| e.policies.get(agent).map_or(0, |p| p.masks[s])).collect();
            let cells = history
                .iter()
                .enumerate()
                .map(|(j, &mask)| EndCell {
                    action: label_mask(labels, mask),
                    changed: j > 0 && history[j - 1] != 0 && history[j - 1] != mask,
                    reverted: is_reversion(&history[..j], mask),
                })
                .collect();
            (clean(&lab.state_label(StateId(s as u16))), cells)
        })
        .collect();
    LayerEndsModel { headers, rows }
}

fn scores_model(snap: &Snapshot<'_>, events: &[crate::metrics::ForgettingEvent]) -> ScoresModel {
    let curve = snap.curve;
    let subtasks = &snap.info.subtasks;
    let len = curve.len();
    let bucket = len.div_ceil(MAX_POINTS).max(1);
    let series = subtasks
        .iter()
        .enumerate()
        .map(|(j, st)| {
            let scale = if st.max > 0.0 { st.max } else { 1.0 };
            let values: Vec<f64> = curve.series(j).collect();
            values
                .iter()
                .enumerate()
                .filter(|(i, _)| (i + 1) % bucket == 0 || i + 1 == len)
                .map(|(i, v)| ((i + 1) as f64, v / scale))
                .collect()
        })
        .collect();
    // Layer ends so far, then the planned ends of the layers still to run, up to the first
    // layer that may halt early (its end is not known in advance).
    let mut boundaries: Vec<f64> = snap.layer_ends.iter().map(|e| e.end_episode as f64).collect();
    let mut end = snap.layer_ends.last().map_or(0, |e| e.end_episode);
    let mut open_ended = false;
    for plan in snap.setup.layers.iter().skip(snap.layer_ends.len()) {
        if plan.halt_at.is_some() {
            open_ended = true;
            break;
        }
        end += plan.episodes;
        boundaries.push(end as f64);
    }
    if !open_ended {
        boundaries.pop();
    }
    let total = if open_ended { (end as f64).max((len as f64 * 1.25).ceil()).max(10.0) } else { end as f64 };
    let latest = match len.checked_sub(1) {
        Some(last) => curve
            .episode(last)
            .iter()
            .zip(subtasks)
            .map(|(v, st)| if st.integral { format!("{v:.0}") } else { format!("{v:.3}") })
            .collect(),
        None => vec!["-".to_string(); subtasks.len()],
    };
    ScoresModel {
        subtasks: subtasks.iter().map(|s| s.id.to_string()).collect(),
        series,
        boundaries,
        events: events
            .iter()
            .map(|e| {
                let max = subtasks.get(e.subtask).map_or(1.0, |s| if s.max > 0.0 { s.max } else { 1.0 });
                ((e.episode + 1) as f64, e.subtask, e.score / max)
            })
            .collect(),
        total_episodes: total,
        layer: snap
            .setup
            .layers
            .get(snap.position.layer)
            .map_or(String::new(), |l| format!("L{} {}", snap.position.layer + 1, clean(&l.name))),
        latest,
    }
}

/// With two runs, marks the pairs on which they differ.
fn mark_differences(mut runs: Vec<RunView>) -> Vec<RunView> {
    if runs.len() != 2 {
        return runs;
    }
    let other: Vec<(u16, ActionMask)> = runs[1].pairs.iter().map(|p| (p.state, p.greedy)).collect();
    let first: Vec<(u16, ActionMask)> = runs[0].pairs.iter().map(|p| (p.state, p.greedy)).collect();
    let differs = |set: &[(u16, ActionMask)], state: u16, mask: ActionMask| {
        set.iter().find(|(s, _)| *s == state).is_none_or(|(_, m)| *m != mask)
    };
    for p in &mut runs[0].pairs {
        p.differs = differs(&other, p.state, p.greedy);
    }
    for p in &mut runs[1].pairs {
        p.differs = differs(&first, p.state, p.greedy);
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reversion_needs_a_change_in_between() {
        assert!(is_reversion(&[1, 2], 1));
        assert!(!is_reversion(&[1, 1], 1));
        assert!(!is_reversion(&[2], 2));
        assert!(is_reversion(&[0, 4, 8, 8], 4));
        assert!(!is_reversion(&[1, 2], 0));
    }
}
