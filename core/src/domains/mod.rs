//! Domains: the worlds an agent learns in. A domain numbers its states and actions, runs
//! episodes one time step at a time, asking a [`Chooser`] for every decision, and scores every
//! subtask it defines.

pub mod shape;

use crate::ids::{ActionId, AgentId, StateId, SubtaskId};
use crate::memory::{ActionMask, WorkingMemory};
use crate::named::UnknownName;
use crate::rng::Rng;

pub use shape::{AgentFields, AgentReward, BitStrip, Grid, GridAgent, WorldShape};

/// What a subtask is called and how its score reads.
#[derive(Clone, Debug, PartialEq)]
pub struct SubtaskInfo {
    /// Stable id used in scenario files and outputs (`lo`, `refuel`, ...).
    pub id: &'static str,
    /// Human name for tables and panels.
    pub name: &'static str,
    /// Scores are whole numbers (raw counts) rather than fractions.
    pub integral: bool,
    /// The best score the subtask allows, for chart scales.
    pub max: f64,
}

/// The static shape of a domain: its sizes and names (its kind is its spec's, `scenario::Spec::KIND`).
#[derive(Clone, Debug, PartialEq)]
pub struct DomainInfo {
    pub agent_names: Vec<String>,
    pub states: usize,
    pub action_names: Vec<&'static str>,
    /// Short action names (at most 8 characters), for narrow panels.
    pub action_labels: Vec<&'static str>,
    pub subtasks: Vec<SubtaskInfo>,
}

impl DomainInfo {
    pub fn agents(&self) -> usize {
        self.agent_names.len()
    }

    pub fn actions(&self) -> usize {
        self.action_names.len()
    }

    /// The subtask with this id, if the domain has it.
    pub fn subtask(&self, id: &str) -> Option<SubtaskId> {
        self.subtasks.iter().position(|s| s.id == id).and_then(|i| u8::try_from(i).ok()).map(SubtaskId)
    }

    /// The short names of `mask`'s actions, in action order (bits the domain has no action for
    /// are left out).
    fn mask_names(&self, mask: ActionMask) -> Vec<&'static str> {
        (0..8).filter(|a| mask & (1 << a) != 0).filter_map(|a| self.action_labels.get(a).copied()).collect()
    }

    /// A pair's action mask printed narrow, by short action names: one name, or the first and
    /// how many more tie with it (`unvisit+6`); `·` for an unknown state.
    pub fn mask_label(&self, mask: ActionMask) -> String {
        match self.mask_names(mask).as_slice() {
            [] => "·".into(),
            [one] => one.to_string(),
            [first, rest @ ..] => format!("{first}+{}", rest.len()),
        }
    }

    /// A pair's action mask printed in full: every action by short name, joined by `|` (tied
    /// greedy actions); `None` for no action. [`Self::mask_named`] reads it back.
    pub fn mask_text(&self, mask: ActionMask) -> Option<String> {
        let names = self.mask_names(mask);
        (!names.is_empty()).then(|| names.join("|"))
    }

    /// The mask [`Self::mask_text`] printed: `None` is no action; a name that is none of the
    /// domain's short action names is an error listing them (the caller adds where it was read).
    pub fn mask_named(&self, text: Option<&str>) -> Result<ActionMask, UnknownName> {
        let Some(text) = text else { return Ok(0) };
        text.split('|').try_fold(0, |mask, name| match self.action_labels.iter().position(|l| *l == name) {
            Some(a) if a < 8 => Ok(mask | (1 << a)),
            _ => Err(UnknownName { what: "action", text: name.to_string(), allowed: self.action_labels.clone() }),
        })
    }

    pub fn subtask_ids(&self) -> Vec<&'static str> {
        self.subtasks.iter().map(|s| s.id).collect()
    }
}

/// The learner's side of an episode: picks actions and hears rewards.
pub trait Chooser {
    /// Whether [`Self::reward`] reads its rewards: a domain need not compute them for a chooser
    /// that ignores them.
    const READS_REWARDS: bool = true;
    /// The action of `agent` in `state`.
    fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId;
    /// `Some(a)` only if every later [`Self::choose`] of `agent` in `state` in this episode
    /// returns `a` and does nothing else (no draw, no record): a domain may then leave those
    /// calls out. `None` promises nothing.
    fn repeat(&self, _agent: AgentId, _state: StateId) -> Option<ActionId> {
        None
    }
    /// The reward of the action `agent` just took (only while the agent is active).
    fn reward(&mut self, _agent: AgentId, _reward: f64) {}
    /// The episode has ended.
    fn finish_episode(&mut self) {}
}

/// Sees every decision of an episode: which agent decided in which state. Drivers that count
/// visits wrap a chooser in [`Watched`]; `()` watches nothing and costs nothing.
pub trait Watch {
    fn visit(&mut self, agent: AgentId, state: StateId);
    /// False for a watch that ignores [`Self::visit`]: decisions it would not see may be left
    /// out ([`Chooser::repeat`]).
    fn sees_visits(&self) -> bool {
        true
    }
}

impl Watch for () {
    #[inline(always)]
    fn sees_visits(&self) -> bool {
        false
    }

    #[inline(always)]
    fn visit(&mut self, _agent: AgentId, _state: StateId) {}
}

/// A chooser whose decisions a [`Watch`] sees.
pub(crate) struct Watched<'w, C, W> {
    pub(crate) chooser: C,
    pub(crate) watch: &'w mut W,
}

impl<C: Chooser, W: Watch> Chooser for Watched<'_, C, W> {
    const READS_REWARDS: bool = C::READS_REWARDS;

    fn choose(&mut self, agent: AgentId, state: StateId, rng: &mut Rng) -> ActionId {
        self.watch.visit(agent, state);
        self.chooser.choose(agent, state, rng)
    }

    /// A decision left out is a visit unseen: only for a watch that sees none.
    #[inline(always)]
    fn repeat(&self, agent: AgentId, state: StateId) -> Option<ActionId> {
        if self.watch.sees_visits() { None } else { self.chooser.repeat(agent, state) }
    }

    fn reward(&mut self, agent: AgentId, reward: f64) {
        self.chooser.reward(agent, reward);
    }

    fn finish_episode(&mut self) {
        self.chooser.finish_episode();
    }
}

/// A world borrowed for drawing: its domain and the world, read as a [`WorldShape`] when a
/// panel asks (snapshots stay free to take).
#[derive(Clone, Copy)]
pub struct WorldRef<'a> {
    domain: &'a dyn DrawWorld,
    world: &'a dyn std::any::Any,
}

impl<'a> WorldRef<'a> {
    pub(crate) fn new<D: Domain>(domain: &'a D, world: &'a D::World) -> Self {
        Self { domain, world }
    }

    /// The world's shapes, with the bit strip's regions measured on `policy`.
    pub fn shape(&self, policy: Option<&WorkingMemory>) -> WorldShape {
        self.domain.draw(self.world, policy)
    }
}

impl std::fmt::Debug for WorldRef<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("WorldRef").field(&self.shape(None)).finish()
    }
}

impl PartialEq for WorldRef<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.shape(None) == other.shape(None)
    }
}

/// A domain that draws a world handed over as `Any` (the world of a [`WorldRef`]).
trait DrawWorld {
    fn draw(&self, world: &dyn std::any::Any, policy: Option<&WorkingMemory>) -> WorldShape;
}

impl<D: Domain> DrawWorld for D {
    fn draw(&self, world: &dyn std::any::Any, policy: Option<&WorkingMemory>) -> WorldShape {
        world.downcast_ref::<D::World>().map(|w| self.shape(w, policy)).unwrap_or_default()
    }
}

/// A world in which agents learn.
pub trait Domain: Clone + Send + Sync + 'static {
    /// The state of one episode.
    type World: Clone + Send + PartialEq + std::fmt::Debug + 'static;

    fn info(&self) -> &DomainInfo;

    /// A world ready for [`Domain::reset`].
    fn new_world(&self) -> Self::World;

    /// Starts a fresh episode of `subtask` in `world`.
    fn reset(&self, world: &mut Self::World, subtask: SubtaskId, rng: &mut Rng);

    /// Runs one time step (every active agent decides once). Returns the number of agent
    /// decisions made.
    fn step<C: Chooser>(&self, world: &mut Self::World, chooser: &mut C, rng: &mut Rng) -> u32;

    /// True once the episode has run all its time steps.
    fn is_finished(&self, world: &Self::World) -> bool;

    /// The time steps completed in the current episode.
    fn time_step(&self, world: &Self::World) -> usize;

    /// The time steps an episode of `subtask` lasts.
    fn episode_length(&self, subtask: SubtaskId) -> usize;

    /// The score of the finished episode on the subtask it was run for.
    fn score(&self, world: &Self::World) -> f64;

    /// A state in words, for panels.
    fn state_label(&self, state: StateId) -> String;

    /// What the panels draw of `world`; `policy` is the policy shown beside it.
    fn shape(&self, world: &Self::World, policy: Option<&WorkingMemory>) -> WorldShape;

    /// Runs the rest of the episode; returns the agent decisions made.
    fn run_to_end<C: Chooser>(&self, world: &mut Self::World, chooser: &mut C, rng: &mut Rng) -> u64 {
        let mut decisions = 0u64;
        while !self.is_finished(world) {
            decisions += u64::from(self.step(world, chooser, rng));
        }
        decisions
    }
}
