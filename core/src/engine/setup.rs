//! A run's resolved setup: the effective scenario and its layer schedule in domain terms.

use crate::ids::SubtaskId;
use crate::learners::{EaParams, QParams};
use crate::scenario::{LearnerKind, MemoryKind, Options, Overrides, Profile, Scenario, ValidScenario};

/// One layer of the schedule, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerPlan {
    pub name: String,
    pub subtask: SubtaskId,
    pub episodes: u64,
    pub halt_at: Option<f64>,
    pub mutation_rate: f64,
    /// Q-learning's fixed exploitation parameter, if the layer sets one.
    pub epsilon: Option<f64>,
}

/// Everything a run is made from. Cheap to share; never changes during the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The scenario as the user named it (built-in name or path).
    pub source: String,
    /// The effective scenario (command-line overrides applied).
    pub scenario: Scenario,
    /// [`Scenario::hash`] of the effective scenario.
    pub hash: String,
    /// The choices applied over the scenario file's own.
    pub overrides: Overrides,
    /// The options in force (profile defaults and the scenario's choices).
    pub options: Options,
    pub layers: Vec<LayerPlan>,
}

impl Setup {
    /// The schedule of a validated scenario.
    pub fn new(valid: ValidScenario) -> Self {
        let source = valid.source().to_string();
        let overrides = valid.overrides().clone();
        let subtasks = valid.layer_subtasks().to_vec();
        let scenario = valid.into_inner();
        let layers = scenario
            .layers
            .iter()
            .zip(subtasks)
            .map(|(layer, subtask)| LayerPlan {
                name: layer.name.clone(),
                subtask,
                episodes: layer.episodes,
                halt_at: layer.halt_at,
                mutation_rate: layer.mutation_rate.unwrap_or(scenario.ea.mutation_rate),
                epsilon: layer.epsilon,
            })
            .collect();
        Self { source, hash: scenario.hash(), overrides, options: scenario.options(), scenario, layers }
    }

    pub fn profile(&self) -> Profile {
        self.scenario.profile
    }

    pub fn q(&self) -> QParams {
        QParams {
            alpha: self.scenario.q.alpha,
            gamma: self.scenario.q.gamma,
            exploit: self.options.exploit_test,
            update: self.options.q_update,
        }
    }

    pub fn seed(&self) -> u64 {
        self.scenario.seed
    }

    pub fn learner(&self) -> LearnerKind {
        self.scenario.learner
    }

    pub fn memory(&self) -> MemoryKind {
        self.scenario.memory
    }

    pub fn ea(&self) -> EaParams {
        EaParams {
            draw: self.scenario.ea.mutation_draw,
            accept_ties: self.scenario.ea.accept_ties,
            ltm_probability: self.scenario.ltm_probability,
        }
    }

    /// Total episode budget over all layers.
    pub fn total_episodes(&self) -> u64 {
        self.layers.iter().map(|l| l.episodes).sum()
    }
}
