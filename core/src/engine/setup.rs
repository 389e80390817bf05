//! A run's resolved setup: the effective scenario and its layer schedule in domain terms.

use crate::ids::SubtaskId;
use crate::learners::{AnyLearner, EaParams, QParams, Settings};
use crate::scenario::profile::{Evaluation, PairStats, QCll};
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
    pub(crate) epsilon: Option<f64>,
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
    /// The scenario's learner, made from these settings.
    rule: AnyLearner,
}

impl Setup {
    /// The schedule of a validated scenario.
    pub fn new(valid: ValidScenario) -> Self {
        let source = valid.source().to_string();
        let overrides = valid.overrides().clone();
        let subtasks = valid.layer_subtasks().to_vec();
        let options = valid.options();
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
        let settings = Settings {
            ea: ea_params(&scenario),
            q: q_params(&scenario, &options),
            ltm_probability: scenario.ltm_probability,
            evaluation_learns: options.evaluation == Evaluation::Learning,
            q_samples_long_term: options.q_cll == QCll::AverageAndSample,
            q_reads_updated_rows: options.pair_stats == PairStats::UpdatedRow,
        };
        let rule = AnyLearner::new(scenario.learner, &settings);
        Self { source, hash: scenario.hash(), overrides, options, scenario, layers, rule }
    }

    /// The run's learner: everything the engine does that depends on which learner it is.
    pub fn rule(&self) -> &AnyLearner {
        &self.rule
    }

    pub fn profile(&self) -> Profile {
        self.scenario.profile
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

    /// Total episode budget over all layers.
    pub fn total_episodes(&self) -> u64 {
        self.layers.iter().map(|l| l.episodes).sum()
    }
}

fn ea_params(scenario: &Scenario) -> EaParams {
    EaParams {
        draw: scenario.ea.mutation_draw,
        accept_ties: scenario.ea.accept_ties,
        ltm_probability: scenario.ltm_probability,
    }
}

fn q_params(scenario: &Scenario, options: &Options) -> QParams {
    QParams {
        alpha: scenario.q.alpha,
        gamma: scenario.q.gamma,
        exploit: options.exploit_test,
        update: options.q_update,
    }
}
