//! Checks of a parsed scenario, each naming the field, what is wrong and what is allowed. Every
//! rule about a scenario lives here: what passes becomes a [`ValidScenario`], the only kind of
//! scenario a run is made from, so the engine trusts what it gets. Longer than 400 lines: that is
//! every rule, the cost a run may have under the limits it is checked against included.

use super::Registry;
use crate::error::{InputError, Problem};
use crate::ids::SubtaskId;
use crate::limits::Limits;
use crate::scenario::profile::{DomainOption, LEARNER_OPTIONS};
use crate::scenario::{LayerConfig, Options, Overrides, Scenario};

/// A scenario that passed every check, with what the checks found out: each layer's subtask
/// as the domain numbers it. Only [`validate`] makes one.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidScenario {
    scenario: Scenario,
    /// The scenario as the user named it (a built-in name or a path).
    source: String,
    /// The choices applied over the file's own.
    overrides: Overrides,
    /// The limits it was checked under, which its run's records are read under.
    limits: Limits,
    layer_subtasks: Vec<SubtaskId>,
    /// The domains it was read with, to read it again with settings written in.
    registry: Registry,
}

impl ValidScenario {
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The scenario as the user named it; outputs record it.
    pub(crate) fn source(&self) -> &str {
        &self.source
    }

    /// How messages name the scenario (`builtin:NAME` or the path).
    pub fn label(&self) -> String {
        self.registry.label_of(&self.source)
    }

    /// The choices applied over the file's own (the seed of a batch's run apart).
    pub fn overrides(&self) -> &Overrides {
        &self.overrides
    }

    /// The limits the scenario was checked under (its run's records are read under them).
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Each layer's subtask, in training order.
    pub(crate) fn layer_subtasks(&self) -> &[SubtaskId] {
        &self.layer_subtasks
    }

    /// The options in force: the profile's defaults with the scenario's own choices on top, for
    /// the learners and every domain it was read with.
    pub fn options(&self) -> Options {
        Options::resolve(self.scenario.profile, &self.scenario.options, &self.registry.options())
    }

    pub fn into_inner(self) -> Scenario {
        self.scenario
    }

    /// The same scenario under another name (the label of errors stays the file's).
    pub(in crate::scenario) fn named(mut self, source: &str) -> Self {
        self.source = source.to_string();
        self
    }

    /// The scenario with `overrides` applied, checked again.
    pub fn with_overrides(self, overrides: &Overrides) -> Result<Self, InputError> {
        if *overrides == Overrides::default() {
            return Ok(self);
        }
        // Errors name the settings with the file, since either may be at fault.
        let label = super::set::label_with(&self.label(), &overrides.set);
        let source = self.source.clone();
        let limits = overrides.limits.unwrap_or(self.limits);
        let applied = self.overrides.then(&overrides.choices());
        let flagged = self.scenario.with_overrides(overrides);
        let scenario = if overrides.set.is_empty() {
            flagged
        } else {
            super::set::apply(&flagged, &overrides.set, &label, &self.registry)?
        };
        let mut valid = validate_in(scenario, &label, &self.registry, &limits)?.named(&source);
        valid.overrides = applied;
        Ok(valid)
    }

    /// The agent decisions a run may simulate, the upper estimate `--max-agent-steps` bounds
    /// (the same for every seed).
    pub fn agent_steps(&self) -> u64 {
        agent_steps(&self.scenario, subtask_ids(&self.scenario).len())
    }

    /// The same scenario with another seed (no rule depends on the seed).
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.scenario.seed = seed;
        self
    }
}

impl std::ops::Deref for ValidScenario {
    type Target = Scenario;

    fn deref(&self) -> &Scenario {
        &self.scenario
    }
}

/// Checks `scenario`, read with `registry`, its cost under `limits`; `file` names it in errors
/// (and is its source).
pub fn validate_in(
    mut scenario: Scenario,
    file: &str,
    registry: &Registry,
    limits: &Limits,
) -> Result<ValidScenario, InputError> {
    let problems = problems(&scenario, registry, limits);
    if !problems.is_empty() {
        return Err(InputError { file: file.to_string(), problems });
    }
    scenario.options.settle(&registry.options());
    let subtasks = subtask_ids(&scenario);
    let layer_subtasks = scenario
        .layers
        .iter()
        .map(|l| {
            let index = subtasks.iter().position(|id| *id == l.subtask).unwrap_or(0);
            SubtaskId(u8::try_from(index).unwrap_or(u8::MAX))
        })
        .collect();
    Ok(ValidScenario {
        scenario,
        source: file.to_string(),
        overrides: Overrides::default(),
        limits: *limits,
        layer_subtasks,
        registry: registry.clone(),
    })
}

/// The subtasks a scenario's domain defines, in the domain's order.
fn subtask_ids(scenario: &Scenario) -> Vec<&'static str> {
    scenario.domain.spec().subtask_ids(scenario.domain.config())
}
/// Largest episode budget of one layer.
pub const MAX_EPISODES: u64 = 1_000_000_000;
/// Most layers in a schedule.
pub const MAX_LAYERS: usize = 64;

/// Every problem of the scenario, in file order.
fn problems(scenario: &Scenario, registry: &Registry, limits: &Limits) -> Vec<Problem> {
    let mut out = Vec::new();
    let mut fail = |path: String, message: String| out.push(Problem { location: path, message });

    if scenario.name.trim().is_empty() {
        fail("name".into(), "must not be empty".into());
    }
    option_problems(&mut fail, scenario, &registry.options());
    let spec = scenario.domain.spec();
    spec.problems(scenario.domain.config(), &mut fail);
    if scenario.initial_policy.is_some() && !spec.takes_initial_policy() {
        fail("initial_policy".into(), policy_domains(registry));
    }
    let subtasks = subtask_ids(scenario);
    if scenario.initial_policy.is_some() && !scenario.learner.takes_initial_policy() {
        fail("initial_policy".into(), "seeds the EA's policy; Q-learning starts from zero values".into());
    }
    if !(scenario.q.alpha > 0.0 && scenario.q.alpha <= 1.0) {
        fail("q.alpha".into(), format!("must be above 0 and at most 1, got {}", scenario.q.alpha));
    }
    probability(&mut fail, "q.gamma", scenario.q.gamma);
    if let Some(rules) = &scenario.initial_policy {
        spec.policy_problems(rules, &mut fail);
    }
    probability(&mut fail, "ltm_probability", scenario.ltm_probability);
    probability(&mut fail, "ea.mutation_rate", scenario.ea.mutation_rate);
    if scenario.layers.is_empty() {
        fail("layers".into(), "must list at least one layer".into());
    }
    if scenario.layers.len() > MAX_LAYERS {
        fail("layers".into(), format!("may list at most {MAX_LAYERS} layers, got {}", scenario.layers.len()));
    }
    for (i, layer) in scenario.layers.iter().enumerate() {
        layer_problems(&mut fail, i, layer, &subtasks);
        if let (Some(halt), Some(max)) = (layer.halt_at, spec.score_max(scenario.domain.config(), &layer.subtask))
            && halt > max
        {
            fail(
                format!("layers[{i}].halt_at"),
                format!("is {halt}, above the best score {} allows ({max}); the layer would never halt", layer.subtask),
            );
        }
    }
    // A scenario's cost is judged only once its sizes are valid.
    if out.is_empty() {
        cost_problems(
            &mut |location, message| out.push(Problem { location, message }),
            scenario,
            subtasks.len(),
            limits,
        );
    }
    out
}

/// What a run of the scenario would cost, against `limits` (docs/limits.md).
fn cost_problems(fail: &mut impl FnMut(String, String), scenario: &Scenario, subtasks: usize, limits: &Limits) {
    let episodes: u64 = scenario.layers.iter().map(|l| l.episodes).sum();
    let curve = episodes.saturating_mul(subtasks as u64).saturating_mul(8);
    if curve > limits.curve_bytes {
        fail(
            "layers[].episodes".into(),
            format!(
                "{episodes} episodes of {subtasks} subtasks record {} MB of scores, over the limit of {} MB (--max-curve-mb raises it)",
                curve >> 20,
                limits.curve_bytes >> 20
            ),
        );
    }
    let decisions = agent_steps(scenario, subtasks);
    if decisions > limits.agent_steps {
        fail(
            "layers[].episodes".into(),
            format!(
                "a run may simulate up to {decisions} agent decisions, over the limit of {} (--max-agent-steps raises it)",
                limits.agent_steps
            ),
        );
    }
    let Some(cost) = scenario.domain.spec().cost(scenario.domain.config()).setup else { return };
    let (cells, depots, field) = (cost.cells, cost.depots, cost.field);
    let setup = cells.saturating_mul(depots);
    if setup > limits.setup {
        fail(
            field.into(),
            format!(
                "{cells} cells times {depots} depots is {setup} to set up, over the limit of {} (--max-setup raises it)",
                limits.setup
            ),
        );
    }
}

/// The agent decisions a run of `scenario` (of `subtasks` subtasks) may simulate: every episode
/// trains once and may evaluate every subtask, an upper estimate.
fn agent_steps(scenario: &Scenario, subtasks: usize) -> u64 {
    let episodes: u64 = scenario.layers.iter().map(|l| l.episodes).sum();
    let cost = scenario.domain.spec().cost(scenario.domain.config());
    let (agents, steps) = (cost.agents, cost.steps);
    episodes.saturating_mul(1 + subtasks as u64).saturating_mul(agents).saturating_mul(steps)
}

/// The domains' options a scenario chooses, against `options`: unknown ones and unknown values.
fn option_problems(fail: &mut impl FnMut(String, String), scenario: &Scenario, options: &[DomainOption]) {
    for (name, value) in &scenario.options.domain {
        let at = format!("options.{name}");
        let Some(option) = options.iter().find(|o| o.name == name) else {
            let (leading, trailing): (Vec<&DomainOption>, Vec<_>) = options.iter().partition(|o| o.leads);
            let names: Vec<&str> = leading
                .iter()
                .map(|o| o.name)
                .chain(LEARNER_OPTIONS.iter().copied())
                .chain(trailing.iter().map(|o| o.name))
                .collect();
            fail(at, format!("is not a known field (allowed: {})", crate::scenario::read::one_of(&names)));
            continue;
        };
        let expected = crate::scenario::read::one_of(option.values);
        match value.as_str() {
            Some(text) if option.values.contains(&text) => {}
            Some(text) => fail(at, format!("unknown variant `{text}`, expected {expected}")),
            None if value.is_null() => {}
            None => fail(at, format!("is {value}, expected the name {expected}")),
        }
    }
}

/// Which domains an `initial_policy` is for, as the message to a scenario of another.
fn policy_domains(registry: &Registry) -> String {
    match registry.taking_initial_policy().as_slice() {
        [] => "is not available for any domain".into(),
        [one] => format!("is only available for the {one} domain"),
        many => format!("is only available for the {} domains", many.join(", ")),
    }
}

fn probability(fail: &mut impl FnMut(String, String), path: &str, value: f64) {
    if !(0.0..=1.0).contains(&value) {
        fail(path.into(), format!("must be a probability between 0 and 1, got {value}"));
    }
}

fn layer_problems(fail: &mut impl FnMut(String, String), i: usize, layer: &LayerConfig, subtasks: &[&str]) {
    let at = |field: &str| format!("layers[{i}].{field}");
    if layer.name.trim().is_empty() {
        fail(at("name"), "must not be empty".into());
    }
    if !subtasks.contains(&layer.subtask.as_str()) {
        fail(
            at("subtask"),
            format!(
                "unknown subtask {:?}; allowed: {} (the subtasks this scenario defines)",
                layer.subtask,
                subtasks.join(", ")
            ),
        );
    }
    if !(1..=MAX_EPISODES).contains(&layer.episodes) {
        fail(at("episodes"), format!("must be between 1 and {MAX_EPISODES}, got {}", layer.episodes));
    }
    if let Some(halt) = layer.halt_at
        && (!halt.is_finite() || halt < 0.0)
    {
        fail(at("halt_at"), format!("must be a score of 0 or more, got {halt}"));
    }
    if let Some(rate) = layer.mutation_rate {
        probability(fail, &at("mutation_rate"), rate);
    }
    if let Some(epsilon) = layer.epsilon {
        probability(fail, &at("epsilon"), epsilon);
    }
}
