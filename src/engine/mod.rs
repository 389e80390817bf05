//! The engine: one run of a layer schedule, steppable one time step, one episode or one layer at
//! a time, with checkpoints to step back. It owns the truth (policies, memories, scores); drivers
//! read it through [`Engine::snapshot`].
//!
//! One EA episode is one generation (REFERENCE-SIM §8.3): the offspring (a copy of the parent with
//! lazy first-visit mutation) plays the layer's subtask; it replaces the parent if its score beats
//! the best so far (g = 0 is always accepted), and then every other subtask is measured on a
//! throw-away copy, so measuring never changes the policy. The best vector is recorded after every
//! episode. At the end of a non-final layer CLL stores every pair in long-term memory and the
//! parent is re-evaluated on every subtask.
//!
//! One Q-learning episode (§7.5) trains the policy in place on the layer's subtask and then plays
//! every other subtask greedily (frozen, or on a learning throw-away copy in `compat-2014`); the
//! training episode's score and those evaluations are recorded. CLL averages stored Q-values back
//! into the table before the final layer.

mod episode;
mod record;
mod setup;
mod snapshot;

use std::sync::Arc;

use crate::domains::Domain;
use crate::ids::{ActionId, StateId};
use crate::learners::QTrace;
use crate::memory::{LongTermMemory, PairOrigin, TableKind, WorkingMemory};
use crate::rng::Rng;
use crate::scenario::LearnerKind;

pub use record::{Counters, EpisodeOutcome, LayerEnd, PolicySnapshot, ScoreCurve};
pub use setup::{LayerPlan, Setup};
pub use snapshot::{Moment, Position, Snapshot};

/// The state a checkpoint restores (everything but the append-only records).
#[derive(Clone, Debug)]
struct Core<D: Domain> {
    rng: Rng,
    /// Every agent's policy (the EA's parent; Q-learning trains it in place).
    parent: Vec<WorkingMemory>,
    /// The EA's offspring of the running generation.
    offspring: Vec<WorkingMemory>,
    marks: Vec<Vec<u8>>,
    trace: QTrace,
    ltm: Vec<LongTermMemory>,
    best: Vec<f64>,
    world: D::World,
    position: Position,
    last: Option<EpisodeOutcome>,
    counters: Counters,
}

/// Most checkpoints a driver's [`Engine::remember`] keeps.
pub const DRIVER_CHECKPOINTS: usize = 48;

/// A saved moment of a run; restoring it and stepping again replays the run exactly.
#[derive(Clone, Debug)]
pub struct Checkpoint<D: Domain> {
    core: Core<D>,
    curve_len: usize,
    layer_ends_len: usize,
    moment: Moment,
    /// The run's start and layer starts are kept for good; others may be thinned out.
    pinned: bool,
}

impl<D: Domain> Checkpoint<D> {
    pub fn moment(&self) -> Moment {
        self.moment
    }
}

/// Scratch space for evaluations on throw-away copies.
#[derive(Clone, Debug)]
struct Scratch<D: Domain> {
    tables: Vec<WorkingMemory>,
    marks: Vec<Vec<u8>>,
    trace: QTrace,
    world: D::World,
}

/// One run of a scenario.
#[derive(Clone, Debug)]
pub struct Engine<D: Domain> {
    domain: D,
    setup: Arc<Setup>,
    core: Core<D>,
    scratch: Scratch<D>,
    curve: ScoreCurve,
    layer_ends: Vec<LayerEnd>,
    /// Checkpoints in time order: the run's start, every layer start, and any a driver added.
    checkpoints: Vec<Checkpoint<D>>,
}

impl<D: Domain> Engine<D> {
    /// A run at its start. `initial` gives, per state, the action of a hand-written policy that
    /// every agent starts from (EA only; validation refuses it for Q-learning).
    pub fn new(domain: D, setup: Setup, initial: Option<Vec<Option<ActionId>>>) -> Self {
        let info = domain.info();
        let kind = match (setup.learner(), setup.options.q_update) {
            (LearnerKind::Ea, _) => TableKind::Actions,
            (LearnerKind::Q, crate::learners::QUpdate::OneStep) => TableKind::Values,
            (LearnerKind::Q, crate::learners::QUpdate::AllActions) => TableKind::LinkedValues,
        };
        let mut table = WorkingMemory::new(info.states, info.actions(), kind);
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
            world: domain.new_world(),
            position: Position::default(),
            last: None,
            counters: Counters::default(),
        };
        let scratch = Scratch { tables, marks, trace: QTrace::new(info.agents()), world: domain.new_world() };
        let curve = ScoreCurve::new(info.subtasks.len());
        let mut engine = Self {
            domain,
            setup: Arc::new(setup),
            core,
            scratch,
            curve,
            layer_ends: Vec::new(),
            checkpoints: Vec::new(),
        };
        engine.pin();
        engine
    }

    pub fn domain(&self) -> &D {
        &self.domain
    }

    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    pub fn position(&self) -> Position {
        self.core.position
    }

    /// The current moment (episode and time step).
    pub fn moment(&self) -> Moment {
        self.core.position.at(self.domain.time_step(&self.core.world))
    }

    pub fn is_finished(&self) -> bool {
        self.core.position.finished
    }

    pub fn curve(&self) -> &ScoreCurve {
        &self.curve
    }

    pub fn layer_ends(&self) -> &[LayerEnd] {
        &self.layer_ends
    }

    pub fn counters(&self) -> Counters {
        self.core.counters
    }

    /// Runs one time step of the current episode (starting the next episode first if none is
    /// running). Finishes the episode, and the layer, when that step was their last.
    pub fn step(&mut self) {
        self.advance(false);
    }

    /// Runs to the end of the current (or next) episode.
    pub fn run_episode(&mut self) {
        self.advance(true);
    }

    /// Runs to the end of the current layer.
    pub fn finish_layer(&mut self) {
        let layer = self.core.position.layer;
        while !self.core.position.finished && self.core.position.layer == layer {
            self.run_episode();
        }
    }

    /// Runs every remaining layer.
    pub fn run_to_end(&mut self) {
        while !self.core.position.finished {
            self.run_episode();
        }
    }

    /// A value drivers read: borrowed, so taking it costs nothing.
    pub fn snapshot(&self) -> Snapshot<'_> {
        let core = &self.core;
        let ea = self.setup.learner() == LearnerKind::Ea;
        Snapshot {
            setup: &self.setup,
            info: self.domain.info(),
            position: core.position,
            time_step: if core.position.in_episode { self.domain.time_step(&core.world) } else { 0 },
            episode_length: self.domain.episode_length(self.plan().subtask),
            policies: &core.parent,
            candidate: (ea && core.position.in_episode).then_some(&core.offspring[..]),
            marks: &core.marks,
            ltm: &core.ltm,
            best: &core.best,
            world: self.domain.view(&core.world),
            last: core.last,
            curve: &self.curve,
            layer_ends: &self.layer_ends,
            counters: core.counters,
        }
    }

    /// Saves the current moment so that [`Engine::seek`] can return to it quickly. Of the
    /// moments a driver saves, at most [`DRIVER_CHECKPOINTS`] are kept: when there are more,
    /// every other one of the older half goes, so recent moments stay dense and old ones sparse.
    pub fn remember(&mut self) {
        self.save_checkpoint(false);
        let unpinned = self.checkpoints.iter().filter(|c| !c.pinned).count();
        if unpinned > DRIVER_CHECKPOINTS {
            let mut seen = 0;
            self.checkpoints.retain(|c| {
                if c.pinned {
                    return true;
                }
                seen += 1;
                seen > unpinned / 2 || seen % 2 == 0
            });
        }
    }

    /// Saves the current moment for good (the run's start, a layer's start).
    pub(crate) fn pin(&mut self) {
        self.save_checkpoint(true);
    }

    fn save_checkpoint(&mut self, pinned: bool) {
        let moment = self.moment();
        self.checkpoints.retain(|c| c.moment() < moment);
        let mut checkpoint = self.checkpoint();
        checkpoint.pinned = pinned;
        self.checkpoints.push(checkpoint);
    }

    /// The current moment as a checkpoint.
    pub fn checkpoint(&self) -> Checkpoint<D> {
        Checkpoint {
            core: self.core.clone(),
            curve_len: self.curve.len(),
            layer_ends_len: self.layer_ends.len(),
            moment: self.moment(),
            pinned: false,
        }
    }

    /// Returns the run to a checkpoint taken from it.
    pub fn restore(&mut self, checkpoint: &Checkpoint<D>) {
        self.core = checkpoint.core.clone();
        self.curve.truncate(checkpoint.curve_len);
        self.layer_ends.truncate(checkpoint.layer_ends_len);
    }

    /// Checkpoints kept, in time order.
    pub fn checkpoints(&self) -> &[Checkpoint<D>] {
        &self.checkpoints
    }

    /// Returns the run to the latest checkpoint not after `target` (if `target` is earlier than
    /// now); stepping forward from there reaches `target` exactly.
    pub fn rewind(&mut self, target: Moment) {
        if target < self.moment() {
            let start = self.checkpoints.iter().rev().find(|c| c.moment() <= target).cloned();
            if let Some(start) = start {
                self.restore(&start);
            }
        }
    }

    /// Moves the run to `target` (backwards by restoring the latest checkpoint not after it and
    /// replaying, forwards by stepping). Stops early at the end of the run.
    pub fn seek(&mut self, target: Moment) {
        self.rewind(target);
        while !self.core.position.finished && self.moment() < target {
            if target.episode > self.core.position.episode {
                self.run_episode();
            } else {
                self.step();
            }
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
