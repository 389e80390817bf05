//! [`Lab`]: an engine over whichever domain a scenario names. Drivers (the CLI, batches,
//! the TUI) hold a `Lab`; every call goes to the same engine methods.

use crate::domains::Watch;
use crate::engine::{Counters, LayerEnd, Moment, Position, Probe, Run, ScoreCurve, Setup, Snapshot};
use crate::error::Result;
use crate::ids::SubtaskId;
use crate::memory::WorkingMemory;
use crate::metrics::events::{EventFinder, RULE, Schedule};
use crate::scenario::{Overrides, Registry, ValidScenario};

/// A run of any domain: an engine behind [`Run`].
#[derive(Debug)]
pub struct Lab {
    run: Box<dyn Run>,
}

impl Clone for Lab {
    fn clone(&self) -> Self {
        Self { run: self.run.clone_run() }
    }
}

impl Lab {
    /// A run of a validated scenario, by its domain ([`crate::engine::launch`]).
    pub fn new(scenario: ValidScenario) -> Result<Self> {
        Ok(Self { run: crate::engine::launch(scenario)? })
    }

    /// A run of a scenario by built-in name or path among `registry`'s, with `overrides`
    /// applied ([`Registry::open`]).
    pub fn open(registry: &Registry, source: &str, overrides: &Overrides) -> Result<Self> {
        Self::new(registry.open(source, overrides)?)
    }

    /// A run made to be forked at its final layer's start ([`crate::engine::Engine::fork`]).
    pub fn prefix(scenario: ValidScenario) -> Result<Self> {
        let mut lab = Self::new(scenario)?;
        lab.run.keep_prefix();
        Ok(lab)
    }

    /// Runs to the final layer's start.
    pub fn run_to_final_layer(&mut self) {
        self.run.run_to_final_layer()
    }

    /// This prefix, at its final layer's start, forked into the run of `scenario`
    /// ([`crate::engine::same_prefix`] with the prefix's scenario).
    pub fn fork(&self, scenario: ValidScenario) -> Result<Self> {
        let setup = Setup::new(scenario);
        Ok(self.run.fork(setup).map(|run| Self { run })?)
    }

    pub fn step(&mut self) {
        self.run.step()
    }

    pub fn run_episode(&mut self) {
        self.run.run_episode()
    }

    pub fn finish_layer(&mut self) {
        self.run.finish_layer()
    }

    pub fn run_to_end(&mut self) {
        self.run.run_to_end()
    }

    pub fn seek(&mut self, target: Moment) {
        self.run.seek(target)
    }

    pub(crate) fn fast_forward(&mut self, target: Moment) {
        self.run.fast_forward(target)
    }

    pub(crate) fn rewind(&mut self, target: Moment) {
        self.run.rewind(target)
    }

    /// Keeps every moment of the run close for jumps and steps back ([`crate::engine::Engine::navigate`]).
    pub fn navigate(&mut self) {
        self.run.navigate()
    }

    /// Counts the EA's mutations that draw a pair an earlier layer's end had
    /// ([`crate::engine::Engine::count_prior_draws`]); the lab and lessons turn it on, batches leave it off.
    pub(crate) fn count_prior_draws(&mut self) {
        self.run.count_prior_draws()
    }

    pub(crate) fn remember(&mut self) {
        self.run.remember()
    }

    pub fn snapshot(&self) -> Snapshot<'_> {
        self.run.snapshot()
    }

    /// A state in words, for panels.
    pub fn state_label(&self, state: crate::ids::StateId) -> String {
        self.run.state_label(state)
    }

    pub fn setup(&self) -> &Setup {
        self.run.setup()
    }

    pub fn position(&self) -> Position {
        self.run.position()
    }

    pub fn moment(&self) -> Moment {
        self.run.moment()
    }

    pub fn is_finished(&self) -> bool {
        self.run.is_finished()
    }

    pub fn curve(&self) -> &ScoreCurve {
        self.run.curve()
    }

    pub fn layer_ends(&self) -> &[LayerEnd] {
        self.run.layer_ends()
    }

    /// Every agent's policy as the latest curve row measured it ([`crate::engine::Engine::recorded_policies`]).
    pub(crate) fn recorded_policies(&self) -> &[WorkingMemory] {
        self.run.recorded_policies()
    }

    /// Brings `finder` up to date with the run's forgetting events ([`crate::metrics::events`]).
    pub fn update_events(&self, finder: &mut EventFinder) {
        let setup = self.setup();
        let layer_subtasks: Vec<usize> = setup.layers.iter().map(|l| l.subtask.index()).collect();
        let layer_ends: Vec<u64> = self.layer_ends().iter().map(|e| e.end_episode).collect();
        let maxes: Vec<f64> = self.snapshot().info.subtasks.iter().map(|s| s.max).collect();
        // With a learner that explores in training (Q-learning), a layer that halted ended on an
        // exploring training episode's score (a layer run to its budget ends on a greedy one).
        let explores = setup.learner().explores_in_training();
        let explored_ends: Vec<bool> = layer_ends
            .iter()
            .enumerate()
            .map(|(i, &end)| {
                let start = if i == 0 { 0 } else { layer_ends[i - 1] };
                explores && setup.layers.get(i).is_some_and(|l| end - start < l.episodes)
            })
            .collect();
        finder.update(
            self.curve(),
            Schedule {
                layer_subtasks: &layer_subtasks,
                layer_ends: &layer_ends,
                maxes: &maxes,
                explored_ends: &explored_ends,
            },
            RULE,
        );
    }

    /// The evaluation behind `subtask`'s recorded score at curve row `row` ([`crate::engine::Engine::probe`]).
    pub fn probe(&self, row: usize, subtask: SubtaskId) -> Option<Probe> {
        self.run.probe(row, subtask)
    }

    /// A probe's evaluation replayed on another policy ([`crate::engine::Engine::replay_probe`]).
    pub fn replay_probe<W: Watch + 'static>(&self, probe: &Probe, policy: &[WorkingMemory], watch: &mut W) -> f64 {
        // A replay nothing watches skips the watch's call per decision.
        let watched = std::any::TypeId::of::<W>() != std::any::TypeId::of::<()>();
        self.run.replay_probe(probe, policy, watched.then_some(watch as &mut dyn Watch))
    }

    pub fn counters(&self) -> Counters {
        self.run.counters()
    }
}
