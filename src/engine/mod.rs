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

mod record;
mod setup;
mod snapshot;

use std::sync::Arc;

use crate::domains::Domain;
use crate::error::{Error, Result};
use crate::learners::EaActor;
use crate::memory::{LongTermMemory, WorkingMemory};
use crate::rng::Rng;
use crate::scenario::{LearnerKind, MemoryKind};

pub use record::{Counters, EpisodeOutcome, LayerEnd, PolicySnapshot, ScoreCurve};
pub use setup::{LayerPlan, RunSetup};
pub use snapshot::{Moment, Position, Snapshot};

/// The state a checkpoint restores (everything but the append-only records).
#[derive(Clone, Debug)]
struct Core<D: Domain> {
    rng: Rng,
    parent: Vec<WorkingMemory>,
    offspring: Vec<WorkingMemory>,
    marks: Vec<Vec<u8>>,
    ltm: Vec<LongTermMemory>,
    best: Vec<f64>,
    world: D::World,
    position: Position,
    last: Option<EpisodeOutcome>,
    counters: Counters,
}

/// A saved moment of a run; restoring it and stepping again replays the run exactly.
#[derive(Clone, Debug)]
pub struct Checkpoint<D: Domain> {
    core: Core<D>,
    curve_len: usize,
    layer_ends_len: usize,
    moment: Moment,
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
    world: D::World,
}

/// One run of a scenario.
#[derive(Clone, Debug)]
pub struct Engine<D: Domain> {
    domain: D,
    setup: Arc<RunSetup>,
    core: Core<D>,
    scratch: Scratch<D>,
    curve: ScoreCurve,
    layer_ends: Vec<LayerEnd>,
    /// Checkpoints in time order: the run's start, every layer start, and any a driver added.
    checkpoints: Vec<Checkpoint<D>>,
}

impl<D: Domain> Engine<D> {
    /// A run at its start.
    pub fn new(domain: D, setup: RunSetup) -> Result<Self> {
        if setup.learner() == LearnerKind::Q {
            return Err(Error::Usage(format!(
                "{}: learner q (Q-learning) is not available for the {} domain; use --learner ea",
                setup.source,
                domain.info().kind
            )));
        }
        let info = domain.info();
        let tables = vec![WorkingMemory::new(info.states, info.actions(), false); info.agents()];
        let marks = vec![vec![0u8; info.states]; info.agents()];
        let core = Core {
            rng: Rng::from_seed(setup.seed()),
            offspring: tables.clone(),
            parent: tables.clone(),
            marks: marks.clone(),
            ltm: vec![LongTermMemory::new(info.states); info.agents()],
            best: vec![0.0; info.subtasks.len()],
            world: domain.new_world(),
            position: Position::default(),
            last: None,
            counters: Counters::default(),
        };
        let scratch = Scratch { tables, marks, world: domain.new_world() };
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
        engine.remember();
        Ok(engine)
    }

    pub fn domain(&self) -> &D {
        &self.domain
    }

    pub fn setup(&self) -> &RunSetup {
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
        if self.core.position.finished {
            return;
        }
        if !self.core.position.in_episode {
            self.begin_episode();
        }
        let plan = self.plan().clone();
        let final_layer = self.is_final_layer();
        let ea = self.setup.ea();
        let core = &mut self.core;
        let mut actor = EaActor {
            tables: &mut core.offspring,
            marks: &mut core.marks,
            rate: plan.mutation_rate,
            draw: ea.draw,
            ltm: (final_layer && self.setup.memory() == MemoryKind::Cll).then_some((&core.ltm[..], ea.ltm_probability)),
            counters: &mut core.counters.ea,
        };
        let decisions = self.domain.step(&mut core.world, &mut actor, &mut core.rng);
        core.counters.agent_steps += u64::from(decisions);
        if self.domain.is_finished(&self.core.world) {
            self.end_episode();
        }
    }

    /// Runs to the end of the current (or next) episode.
    pub fn run_episode(&mut self) {
        let episode = self.core.position.episode;
        while !self.core.position.finished && self.core.position.episode == episode {
            self.step();
        }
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
        Snapshot {
            setup: &self.setup,
            info: self.domain.info(),
            position: core.position,
            time_step: if core.position.in_episode { self.domain.time_step(&core.world) } else { 0 },
            episode_length: self.domain.episode_length(self.plan().subtask),
            policies: &core.parent,
            candidate: core.position.in_episode.then_some(&core.offspring[..]),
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

    /// Saves the current moment so that [`Engine::seek`] can return to it quickly.
    pub fn remember(&mut self) {
        let moment = self.moment();
        self.checkpoints.retain(|c| c.moment() < moment);
        self.checkpoints.push(self.checkpoint());
    }

    /// The current moment as a checkpoint.
    pub fn checkpoint(&self) -> Checkpoint<D> {
        Checkpoint {
            core: self.core.clone(),
            curve_len: self.curve.len(),
            layer_ends_len: self.layer_ends.len(),
            moment: self.moment(),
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

    /// Moves the run to `target` (backwards by restoring the latest checkpoint not after it and
    /// replaying, forwards by stepping). Stops early at the end of the run.
    pub fn seek(&mut self, target: Moment) {
        if target < self.moment() {
            let start = self.checkpoints.iter().rev().find(|c| c.moment() <= target).cloned();
            if let Some(start) = start {
                self.restore(&start);
            }
        }
        while !self.core.position.finished && self.moment() < target {
            if target.episode > self.core.position.episode && !self.core.position.in_episode {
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

    fn begin_episode(&mut self) {
        let subtask = self.plan().subtask;
        let core = &mut self.core;
        core.offspring.clone_from(&core.parent);
        core.marks.iter_mut().for_each(|m| m.fill(0));
        self.domain.reset(&mut core.world, subtask, &mut core.rng);
        core.position.in_episode = true;
    }

    /// Scores `tables` on `subtask` in a throw-away copy, without mutation.
    fn evaluate(&mut self, use_parent: bool, subtask: crate::ids::SubtaskId) -> f64 {
        let core = &mut self.core;
        let source = if use_parent { &core.parent } else { &core.offspring };
        let scratch = &mut self.scratch;
        scratch.tables.clone_from(source);
        scratch.marks.iter_mut().for_each(|m| m.fill(0));
        self.domain.reset(&mut scratch.world, subtask, &mut core.rng);
        let mut actor = EaActor {
            tables: &mut scratch.tables,
            marks: &mut scratch.marks,
            rate: 0.0,
            draw: self.setup.ea().draw,
            ltm: None,
            counters: &mut core.counters.ea,
        };
        core.counters.agent_steps += self.domain.run_to_end(&mut scratch.world, &mut actor, &mut core.rng);
        self.domain.score(&scratch.world)
    }

    fn end_episode(&mut self) {
        let plan = self.plan().clone();
        let current = plan.subtask.index();
        let score = self.domain.score(&self.core.world);
        let best = self.core.best.get(current).copied().unwrap_or(0.0);
        let accepted =
            self.core.position.episode == 0 || score > best || (self.setup.ea().accept_ties && score >= best);
        if accepted {
            let mut scores = self.core.best.clone();
            for (j, slot) in scores.iter_mut().enumerate() {
                *slot = if j == current { score } else { self.evaluate(false, subtask_id(j)) };
            }
            std::mem::swap(&mut self.core.parent, &mut self.core.offspring);
            self.core.best = scores;
        }
        self.curve.push(&self.core.best);
        let position = &mut self.core.position;
        self.core.last = Some(EpisodeOutcome { episode: position.episode, layer: position.layer, score, accepted });
        position.episode += 1;
        position.layer_episode += 1;
        position.in_episode = false;
        let halted = plan.halt_at.is_some_and(|h| self.core.best.get(current).is_some_and(|b| *b >= h));
        if position.layer_episode >= plan.episodes || halted {
            self.end_layer();
        }
    }

    fn end_layer(&mut self) {
        let layer = self.core.position.layer;
        let final_layer = self.is_final_layer();
        let policies = self.core.parent.iter().map(PolicySnapshot::of).collect();
        let scores = self.core.best.clone();
        if self.setup.memory() == MemoryKind::Cll && !final_layer {
            let tag = u16::try_from(layer).unwrap_or(u16::MAX);
            for (ltm, table) in self.core.ltm.iter_mut().zip(&self.core.parent) {
                ltm.store_layer(table, tag);
            }
        }
        let reevaluated = (!final_layer).then(|| {
            let fresh: Vec<f64> = (0..self.core.best.len()).map(|j| self.evaluate(true, subtask_id(j))).collect();
            self.core.best.clone_from(&fresh);
            fresh
        });
        self.layer_ends.push(LayerEnd {
            layer,
            episodes: self.core.position.layer_episode,
            end_episode: self.core.position.episode,
            scores,
            reevaluated,
            policies,
            ltm_entries: self.core.ltm.iter().map(LongTermMemory::len).collect(),
        });
        let position = &mut self.core.position;
        if final_layer {
            position.finished = true;
        } else {
            position.layer += 1;
            position.layer_episode = 0;
            self.remember();
        }
    }
}

fn subtask_id(index: usize) -> crate::ids::SubtaskId {
    crate::ids::SubtaskId(u8::try_from(index).unwrap_or(u8::MAX))
}
