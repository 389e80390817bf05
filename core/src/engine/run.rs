//! [`Run`]: an engine with its domain type erased, so a driver holds a run of any domain. It is
//! implemented once, for every `Engine<D>`; each call goes straight to the engine's own method,
//! whose stepping stays generic over the domain (no dynamic call inside an episode).

use super::{Counters, Engine, LayerEnd, Moment, Position, Probe, ScoreCurve, Setup, Snapshot};
use crate::domains::{Domain, Watch};
use crate::ids::{StateId, SubtaskId};
use crate::memory::WorkingMemory;

/// A run of some domain: the engine's methods, called through a box.
pub trait Run: Send + std::fmt::Debug {
    fn clone_run(&self) -> Box<dyn Run>;
    /// Keeps the run's state at its final layer's start, to fork from ([`Engine::keep_prefix`]).
    fn keep_prefix(&mut self);
    fn run_to_final_layer(&mut self);
    /// This prefix forked into the run of `setup` ([`Engine::fork`]).
    fn fork(&self, setup: Setup) -> Result<Box<dyn Run>, super::ForkRefused>;
    fn step(&mut self);
    fn run_episode(&mut self);
    fn finish_layer(&mut self);
    fn run_to_end(&mut self);
    fn seek(&mut self, target: Moment);
    fn fast_forward(&mut self, target: Moment);
    fn rewind(&mut self, target: Moment);
    fn navigate(&mut self);
    fn count_prior_draws(&mut self);
    fn remember(&mut self);
    fn snapshot(&self) -> Snapshot<'_>;
    /// A state in words, for panels.
    fn state_label(&self, state: StateId) -> String;
    fn setup(&self) -> &Setup;
    fn position(&self) -> Position;
    fn moment(&self) -> Moment;
    fn is_finished(&self) -> bool;
    fn curve(&self) -> &ScoreCurve;
    fn layer_ends(&self) -> &[LayerEnd];
    fn recorded_policies(&self) -> &[WorkingMemory];
    fn probe(&self, row: usize, subtask: SubtaskId) -> Option<Probe>;
    /// A probe's evaluation replayed on another policy; `watch` sees its decisions, if given.
    fn replay_probe(&self, probe: &Probe, policy: &[WorkingMemory], watch: Option<&mut dyn Watch>) -> f64;
    fn counters(&self) -> Counters;
}

/// A watch behind a reference, for the engine's generic replay.
struct Forward<'w>(&'w mut dyn Watch);

impl Watch for Forward<'_> {
    fn visit(&mut self, agent: crate::ids::AgentId, state: StateId) {
        self.0.visit(agent, state);
    }
}

impl<D: Domain + std::fmt::Debug> Run for Engine<D> {
    fn clone_run(&self) -> Box<dyn Run> {
        Box::new(self.clone())
    }

    fn keep_prefix(&mut self) {
        Engine::keep_prefix(self);
    }

    fn run_to_final_layer(&mut self) {
        Engine::run_to_final_layer(self);
    }

    fn fork(&self, setup: Setup) -> Result<Box<dyn Run>, super::ForkRefused> {
        Engine::fork(self, setup).map(|f| Box::new(f) as Box<dyn Run>)
    }

    fn step(&mut self) {
        Engine::step(self);
    }

    fn run_episode(&mut self) {
        Engine::run_episode(self);
    }

    fn finish_layer(&mut self) {
        Engine::finish_layer(self);
    }

    fn run_to_end(&mut self) {
        Engine::run_to_end(self);
    }

    fn seek(&mut self, target: Moment) {
        Engine::seek(self, target);
    }

    fn fast_forward(&mut self, target: Moment) {
        Engine::fast_forward(self, target);
    }

    fn rewind(&mut self, target: Moment) {
        Engine::rewind(self, target);
    }

    fn navigate(&mut self) {
        Engine::navigate(self);
    }

    fn count_prior_draws(&mut self) {
        Engine::count_prior_draws(self);
    }

    fn remember(&mut self) {
        Engine::remember(self);
    }

    fn snapshot(&self) -> Snapshot<'_> {
        Engine::snapshot(self)
    }

    fn state_label(&self, state: StateId) -> String {
        self.domain().state_label(state)
    }

    fn setup(&self) -> &Setup {
        Engine::setup(self)
    }

    fn position(&self) -> Position {
        Engine::position(self)
    }

    fn moment(&self) -> Moment {
        Engine::moment(self)
    }

    fn is_finished(&self) -> bool {
        Engine::is_finished(self)
    }

    fn curve(&self) -> &ScoreCurve {
        Engine::curve(self)
    }

    fn layer_ends(&self) -> &[LayerEnd] {
        Engine::layer_ends(self)
    }

    fn recorded_policies(&self) -> &[WorkingMemory] {
        Engine::recorded_policies(self)
    }

    fn probe(&self, row: usize, subtask: SubtaskId) -> Option<Probe> {
        Engine::probe(self, row, subtask)
    }

    fn replay_probe(&self, probe: &Probe, policy: &[WorkingMemory], watch: Option<&mut dyn Watch>) -> f64 {
        match watch {
            Some(watch) => Engine::replay_probe(self, probe, policy, &mut Forward(watch)),
            None => Engine::replay_probe(self, probe, policy, &mut ()),
        }
    }

    fn counters(&self) -> Counters {
        Engine::counters(self)
    }
}
