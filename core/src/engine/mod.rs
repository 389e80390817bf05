//! The engine: one run of a layer schedule, steppable one time step, one episode or one layer at
//! a time, with checkpoints to step back. It owns the truth (policies, memories, scores); drivers
//! read it through [`Engine::snapshot`].
//!
//! One episode trains on the layer's subtask, the policy itself or a copy of it that replaces it
//! when accepted; after an accepted episode every other subtask is measured, and the best vector
//! is recorded after every episode. At the end of a non-final layer CLL stores every pair in
//! long-term memory. How each of these goes for a learner is the learner's
//! ([`crate::learners::Learner`]: the EA's in `learners/ea.rs`, Q-learning's in
//! `learners/qlearning.rs`); the engine names no learner.

mod capture;
mod core;
mod episode;
mod fork;
mod launch;
mod probe;
mod record;
mod run;
mod saved;
mod setup;
mod snapshot;
mod timeline;

use std::sync::Arc;

use self::core::{Core, Measure, Scratch};
use crate::domains::Domain;
use crate::ids::{ActionId, StateId};
use crate::learners::QTrace;
use crate::memory::{LongTermMemory, PairOrigin, WorkingMemory};
use crate::rng::Rng;

pub use fork::{ForkRefused, same_prefix};
pub use launch::launch;
pub use probe::Probe;
pub use record::{Counters, EpisodeOutcome, LayerEnd, PolicySnapshot, ScoreCurve};
pub use run::Run;
pub use saved::{Checkpoint, Tier};
pub use setup::{LayerPlan, Setup};
pub use snapshot::{Moment, Position, Snapshot};

/// One run of a scenario.
#[derive(Clone, Debug)]
pub(crate) struct Engine<D: Domain> {
    domain: D,
    setup: Arc<Setup>,
    core: Core<D>,
    scratch: Scratch<D>,
    curve: ScoreCurve,
    layer_ends: Vec<LayerEnd>,
    /// Saved moments, and the records beyond the present kept from a later point the run had
    /// reached ([`timeline`]).
    timeline: saved::Timeline<D>,
    /// Set only while a probe replays the run ([`Engine::probe`]).
    capture: Option<capture::Capture>,
    /// A prefix's tables at every non-final layer end, kept to fork it ([`fork`]).
    prefix_tables: Option<Vec<Vec<WorkingMemory>>>,
    /// Whether the EA's mutations that draw a pair an earlier layer's end had are counted
    /// (`DecisionCounters::prior_draws`): a scan of every state's marks after each episode,
    /// which drivers that read the count ask for and batches do not pay.
    prior_draws: bool,
}

impl<D: Domain> Engine<D> {
    /// A run at its start. `initial` gives, per state, the action of a hand-written policy that
    /// every agent starts from (for learners that take one; validation refuses it for others).
    pub(crate) fn new(domain: D, setup: Setup, initial: Option<Vec<Option<ActionId>>>) -> Self {
        let info = domain.info();
        let mut table = WorkingMemory::new(info.states, info.actions(), setup.rule().table_kind());
        if let Some(initial) = initial {
            for (s, action) in initial.iter().enumerate() {
                if let Some(a) = action {
                    table.set(StateId(s as u16), *a, PairOrigin::Given);
                }
            }
        }
        let tables = vec![table; info.agents()];
        let marks = vec![vec![0u8; info.states]; info.agents()];
        let core = Core {
            rng: Rng::from_seed(setup.seed()),
            offspring: tables.clone(),
            parent: tables.clone(),
            marks: marks.clone(),
            trace: QTrace::new(info.agents()),
            ltm: vec![LongTermMemory::new(info.states); info.agents()],
            best: vec![0.0; info.subtasks.len()],
            measured_at: vec![Measure::Never; info.subtasks.len()],
            recorded_measures: vec![Measure::Never; info.subtasks.len()],
            world: domain.new_world(),
            position: Position::default(),
            last: None,
            counters: Counters::default(),
            tried: if setup.learner().counts_tried_pairs() {
                vec![crate::learners::TriedPairs::new(info.states, info.actions()); info.agents()]
            } else {
                Vec::new()
            },
        };
        let scratch = Scratch { tables, marks, trace: QTrace::new(info.agents()), world: domain.new_world() };
        let curve = ScoreCurve::new(info.subtasks.len());
        let total_episodes = setup.total_episodes();
        let mut engine = Self {
            domain,
            setup: Arc::new(setup),
            core,
            scratch,
            curve,
            layer_ends: Vec::new(),
            timeline: saved::Timeline::new(total_episodes),
            capture: None,
            prefix_tables: None,
            prior_draws: false,
        };
        engine.pin();
        engine
    }

    pub(crate) fn domain(&self) -> &D {
        &self.domain
    }

    pub(crate) fn setup(&self) -> &Setup {
        &self.setup
    }

    pub(crate) fn position(&self) -> Position {
        self.core.position
    }

    /// The current moment (episode and time step).
    pub(crate) fn moment(&self) -> Moment {
        self.core.position.at(self.domain.time_step(&self.core.world))
    }

    pub(crate) fn is_finished(&self) -> bool {
        self.core.position.finished
    }

    pub(crate) fn curve(&self) -> &ScoreCurve {
        &self.curve
    }

    pub(crate) fn layer_ends(&self) -> &[LayerEnd] {
        &self.layer_ends
    }

    /// Every agent's policy as the latest curve row measured it: the present one, but right
    /// after the layer end at which CLL averaged Q-values back into the tables, the tables
    /// before that averaging ([`LayerEnd::before_averaging`]).
    pub(crate) fn recorded_policies(&self) -> &[WorkingMemory] {
        let position = self.core.position;
        self.layer_ends
            .last()
            .filter(|e| e.end_episode == position.episode && !position.in_episode)
            .and_then(|e| e.before_averaging.as_deref())
            .unwrap_or(&self.core.parent)
    }

    /// Counts the mutations that draw a pair an earlier layer's end had, from now on.
    pub(crate) fn count_prior_draws(&mut self) {
        self.prior_draws = true;
    }

    pub(crate) fn counters(&self) -> Counters {
        self.core.counters
    }

    /// Runs one time step of the current episode (starting the next episode first if none is
    /// running). Finishes the episode, and the layer, when that step was their last.
    pub(crate) fn step(&mut self) {
        self.advance(false);
    }

    /// Runs to the end of the current (or next) episode.
    pub(crate) fn run_episode(&mut self) {
        self.advance(true);
    }

    /// Runs to the end of the current layer (stopping early if the lab is ending,
    /// [`crate::interrupt::is_ending`]).
    pub(crate) fn finish_layer(&mut self) {
        let layer = self.core.position.layer;
        while !self.core.position.finished && self.core.position.layer == layer && !crate::interrupt::is_ending() {
            self.run_episode();
        }
    }

    /// Runs every remaining layer (stopping early if the lab is ending).
    pub(crate) fn run_to_end(&mut self) {
        while !self.core.position.finished && !crate::interrupt::is_ending() {
            self.run_episode();
        }
    }

    /// A value drivers read: borrowed, so taking it costs nothing.
    pub(crate) fn snapshot(&self) -> Snapshot<'_> {
        let core = &self.core;
        let learner = self.setup.learner();
        Snapshot {
            setup: &self.setup,
            info: self.domain.info(),
            position: core.position,
            time_step: if core.position.in_episode { self.domain.time_step(&core.world) } else { 0 },
            episode_length: self.domain.episode_length(self.plan().subtask),
            policies: &core.parent,
            candidate: (learner.trains_copy() && core.position.in_episode).then_some(&core.offspring[..]),
            marks: &core.marks,
            ltm: &core.ltm,
            best: &core.best,
            world: crate::domains::WorldRef::new(&self.domain, &core.world),
            last: core.last,
            curve: &self.curve,
            layer_ends: &self.layer_ends,
            counters: core.counters,
            scored_in_training: if learner.explores_in_training() {
                core.recorded_measures.iter().position(|m| matches!(m, core::Measure::Trained(_)))
            } else {
                None
            },
        }
    }

    fn plan(&self) -> &LayerPlan {
        let last = self.setup.layers.len().saturating_sub(1);
        &self.setup.layers[self.core.position.layer.min(last)]
    }

    fn is_final_layer(&self) -> bool {
        self.core.position.layer + 1 >= self.setup.layers.len()
    }
}
