//! [`Lab`]: an engine over whichever domain a scenario names. Drivers (the CLI, batches,
//! the TUI) hold a `Lab`; every call goes to the same engine methods.

use crate::domains::Watch;
use crate::domains::{Domain, Lotz, Uav};
use crate::engine::{Counters, Engine, LayerEnd, Moment, Position, Probe, ScoreCurve, Setup, Snapshot};
use crate::error::Result;
use crate::ids::SubtaskId;
use crate::memory::WorkingMemory;
use crate::metrics::events::{EventFinder, RULE, Schedule};
use crate::scenario::{self, DomainConfig, Overrides, ValidScenario};

/// A run of any domain.
#[derive(Clone, Debug)]
pub enum Lab {
    Lotz(Box<Engine<Lotz>>),
    Uav(Box<Engine<Uav>>),
}

/// Calls the same method on the engine inside, whatever its domain.
macro_rules! on_engine {
    ($lab:expr, $engine:ident => $body:expr) => {
        match $lab {
            Lab::Lotz($engine) => $body,
            Lab::Uav($engine) => $body,
        }
    };
}

impl Lab {
    /// A run of a validated scenario.
    pub fn new(scenario: ValidScenario) -> Self {
        match &scenario.domain {
            DomainConfig::Lotz(config) => {
                let domain = Lotz::new(config.bits as usize);
                Self::Lotz(Box::new(Engine::new(domain, Setup::new(scenario), None)))
            }
            DomainConfig::Uav(config) => {
                let options = scenario.options();
                let domain = Uav::new(config.spec(options.scan, options.uav_identity));
                let initial = scenario.initial_policy.as_deref().map(scenario::compile_policy);
                Self::Uav(Box::new(Engine::new(domain, Setup::new(scenario), initial)))
            }
        }
    }

    /// A run of a scenario by built-in name or path, with `overrides` applied
    /// ([`scenario::open`]).
    pub fn open(source: &str, overrides: &Overrides) -> Result<Self> {
        Ok(Self::new(scenario::open(source, overrides)?))
    }

    /// A run made to be forked at its final layer's start ([`Engine::fork`]).
    pub fn prefix(scenario: ValidScenario) -> Self {
        let mut lab = Self::new(scenario);
        on_engine!(&mut lab, e => e.keep_prefix());
        lab
    }

    /// Runs to the final layer's start.
    pub fn run_to_final_layer(&mut self) {
        on_engine!(self, e => e.run_to_final_layer())
    }

    /// This prefix, at its final layer's start, forked into the run of `scenario`
    /// ([`crate::engine::same_prefix`] with the prefix's scenario).
    pub fn fork(&self, scenario: ValidScenario) -> Result<Self> {
        let setup = Setup::new(scenario);
        let fork = match self {
            Lab::Lotz(e) => e.fork(setup).map(|f| Lab::Lotz(Box::new(f))),
            Lab::Uav(e) => e.fork(setup).map(|f| Lab::Uav(Box::new(f))),
        };
        Ok(fork?)
    }

    pub fn step(&mut self) {
        on_engine!(self, e => e.step())
    }

    pub fn run_episode(&mut self) {
        on_engine!(self, e => e.run_episode())
    }

    pub fn finish_layer(&mut self) {
        on_engine!(self, e => e.finish_layer())
    }

    pub fn run_to_end(&mut self) {
        on_engine!(self, e => e.run_to_end())
    }

    pub fn seek(&mut self, target: Moment) {
        on_engine!(self, e => e.seek(target))
    }

    pub fn fast_forward(&mut self, target: Moment) {
        on_engine!(self, e => e.fast_forward(target))
    }

    pub fn rewind(&mut self, target: Moment) {
        on_engine!(self, e => e.rewind(target))
    }

    /// Keeps every moment of the run close for jumps and steps back ([`Engine::navigate`]).
    pub fn navigate(&mut self) {
        on_engine!(self, e => e.navigate())
    }

    /// Counts the EA's mutations that draw a pair an earlier layer's end had
    /// ([`Engine::count_prior_draws`]); the lab and lessons turn it on, batches leave it off.
    pub fn count_prior_draws(&mut self) {
        on_engine!(self, e => e.count_prior_draws())
    }

    pub fn remember(&mut self) {
        on_engine!(self, e => e.remember())
    }

    pub fn snapshot(&self) -> Snapshot<'_> {
        on_engine!(self, e => e.snapshot())
    }

    /// A state in words, for panels.
    pub fn state_label(&self, state: crate::ids::StateId) -> String {
        on_engine!(self, e => e.domain().state_label(state))
    }

    pub fn setup(&self) -> &Setup {
        on_engine!(self, e => e.setup())
    }

    pub fn position(&self) -> Position {
        on_engine!(self, e => e.position())
    }

    pub fn moment(&self) -> Moment {
        on_engine!(self, e => e.moment())
    }

    pub fn is_finished(&self) -> bool {
        on_engine!(self, e => e.is_finished())
    }

    pub fn curve(&self) -> &ScoreCurve {
        on_engine!(self, e => e.curve())
    }

    pub fn layer_ends(&self) -> &[LayerEnd] {
        on_engine!(self, e => e.layer_ends())
    }

    /// Every agent's policy as the latest curve row measured it ([`Engine::recorded_policies`]).
    pub fn recorded_policies(&self) -> &[WorkingMemory] {
        on_engine!(self, e => e.recorded_policies())
    }

    /// Brings `finder` up to date with the run's forgetting events ([`crate::metrics::events`]).
    pub fn update_events(&self, finder: &mut EventFinder) {
        let setup = self.setup();
        let layer_subtasks: Vec<usize> = setup.layers.iter().map(|l| l.subtask.index()).collect();
        let layer_ends: Vec<u64> = self.layer_ends().iter().map(|e| e.end_episode).collect();
        let maxes: Vec<f64> = self.snapshot().info.subtasks.iter().map(|s| s.max).collect();
        // Q-learning's layer that halted ended on an exploring training episode's score (a
        // layer run to its budget ends on a fully greedy one).
        let q = setup.learner() == crate::scenario::LearnerKind::Q;
        let explored_ends: Vec<bool> = layer_ends
            .iter()
            .enumerate()
            .map(|(i, &end)| {
                let start = if i == 0 { 0 } else { layer_ends[i - 1] };
                q && setup.layers.get(i).is_some_and(|l| end - start < l.episodes)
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

    /// The evaluation behind `subtask`'s recorded score at curve row `row` ([`Engine::probe`]).
    pub fn probe(&self, row: usize, subtask: SubtaskId) -> Option<Probe> {
        on_engine!(self, e => e.probe(row, subtask))
    }

    /// A probe's evaluation replayed on another policy ([`Engine::replay_probe`]).
    pub fn replay_probe<W: Watch>(&self, probe: &Probe, policy: &[WorkingMemory], watch: &mut W) -> f64 {
        on_engine!(self, e => e.replay_probe(probe, policy, watch))
    }

    pub fn counters(&self) -> Counters {
        on_engine!(self, e => e.counters())
    }
}
