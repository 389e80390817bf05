//! Checks of a parsed scenario, each naming the field, what is wrong and what is allowed. Every
//! rule about a scenario lives here: what passes becomes a [`ValidScenario`], the only kind of
//! scenario a run is made from, so the engine trusts what it gets. Longer than 400 lines: that is
//! every rule, the cost a run may have under the limits it is checked against included.

use super::{DomainConfig, LayerConfig, LearnerKind, Overrides, Scenario, UavConfig};
use crate::domains::lotz;
use crate::domains::uav::features::{ACTION_IDS, FEATURE_IDS, action_by_name};
use crate::error::{InputError, Problem};
use crate::ids::SubtaskId;
use crate::limits::Limits;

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
}

impl ValidScenario {
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The scenario as the user named it; outputs record it.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// How messages name the scenario (`builtin:NAME` or the path).
    pub fn label(&self) -> String {
        super::builtin::label_of(&self.source)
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
    pub fn layer_subtasks(&self) -> &[SubtaskId] {
        &self.layer_subtasks
    }

    pub fn into_inner(self) -> Scenario {
        self.scenario
    }

    /// The same scenario under another name (the label of errors stays the file's).
    pub(super) fn named(mut self, source: &str) -> Self {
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
        let scenario =
            if overrides.set.is_empty() { flagged } else { super::set::apply(&flagged, &overrides.set, &label)? };
        let mut valid = validate_within(scenario, &label, &limits)?.named(&source);
        valid.overrides = applied;
        Ok(valid)
    }

    /// The agent decisions a run may simulate, the upper estimate `--max-agent-steps` bounds
    /// (the same for every seed).
    pub fn agent_steps(&self) -> u64 {
        agent_steps(&self.scenario, subtask_ids(&self.scenario.domain).len())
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

/// Checks `scenario` under the default limits; `file` names it in errors (and is its source).
pub fn validate(scenario: Scenario, file: &str) -> Result<ValidScenario, InputError> {
    validate_within(scenario, file, &Limits::default())
}

/// Checks `scenario`, its cost under `limits`; `file` names it in errors (and is its source).
pub fn validate_within(scenario: Scenario, file: &str, limits: &Limits) -> Result<ValidScenario, InputError> {
    let problems = problems(&scenario, limits);
    if !problems.is_empty() {
        return Err(InputError { file: file.to_string(), problems });
    }
    let subtasks = subtask_ids(&scenario.domain);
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
    })
}

/// The subtasks a scenario's domain defines, in the domain's order.
fn subtask_ids(domain: &DomainConfig) -> Vec<&'static str> {
    match domain {
        DomainConfig::Lotz(_) => lotz::SUBTASK_IDS.to_vec(),
        DomainConfig::Uav(uav) => uav.tasks.defined().into_iter().map(|(id, _)| id).collect(),
    }
}

/// Longest LO*TZ bitstring (state ids are 16-bit and panels must stay readable).
pub const MAX_BITS: u32 = 4096;
/// Largest episode budget of one layer.
pub const MAX_EPISODES: u64 = 1_000_000_000;
/// Most layers in a schedule.
pub const MAX_LAYERS: usize = 64;

/// Every problem of the scenario, in file order.
fn problems(scenario: &Scenario, limits: &Limits) -> Vec<Problem> {
    let mut out = Vec::new();
    let mut fail = |path: String, message: String| out.push(Problem { location: path, message });

    if scenario.name.trim().is_empty() {
        fail("name".into(), "must not be empty".into());
    }
    match &scenario.domain {
        DomainConfig::Lotz(lotz) => {
            if !(1..=MAX_BITS).contains(&lotz.bits) {
                fail("domain.lotz.bits".into(), format!("must be between 1 and {MAX_BITS}, got {}", lotz.bits));
            }
            if scenario.initial_policy.is_some() {
                fail("initial_policy".into(), "is only available for the uav domain".into());
            }
        }
        DomainConfig::Uav(uav) => uav_problems(&mut fail, uav),
    }
    let subtasks = subtask_ids(&scenario.domain);
    if scenario.initial_policy.is_some() && scenario.learner == LearnerKind::Q {
        fail("initial_policy".into(), "seeds the EA's policy; Q-learning starts from zero values".into());
    }
    if !(scenario.q.alpha > 0.0 && scenario.q.alpha <= 1.0) {
        fail("q.alpha".into(), format!("must be above 0 and at most 1, got {}", scenario.q.alpha));
    }
    probability(&mut fail, "q.gamma", scenario.q.gamma);
    for (i, rule) in scenario.initial_policy.iter().flatten().enumerate() {
        for (j, feature) in rule.when.iter().enumerate() {
            if !FEATURE_IDS.contains(&feature.strip_prefix('!').unwrap_or(feature)) {
                fail(
                    format!("initial_policy[{i}].when[{j}]"),
                    format!(
                        "unknown feature {feature:?}; allowed: {} (each may start with one !)",
                        FEATURE_IDS.join(", ")
                    ),
                );
            }
        }
        if action_by_name(&rule.action).is_none() {
            fail(
                format!("initial_policy[{i}].action"),
                format!("unknown action {:?}; allowed: {}", rule.action, ACTION_IDS.join(", ")),
            );
        }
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
        if let (Some(halt), Some(max)) = (layer.halt_at, score_max(&scenario.domain, &layer.subtask))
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

/// The best score of a subtask; `None` where the domain's sizes are invalid (their own lines
/// say so).
fn score_max(domain: &DomainConfig, subtask: &str) -> Option<f64> {
    match domain {
        DomainConfig::Lotz(l) if !(1..=MAX_BITS).contains(&l.bits) => None,
        DomainConfig::Lotz(l) => {
            let index = lotz::SUBTASK_IDS.iter().position(|id| *id == subtask)?;
            Some(lotz::score_max(l.bits as usize, index))
        }
        DomainConfig::Uav(u) => {
            let kind = crate::domains::uav::TaskKind::ALL.into_iter().find(|k| k.id() == subtask)?;
            let task = u.tasks.defined().into_iter().find(|(id, _)| *id == subtask)?.1;
            (1..=MAX_TIME_STEPS).contains(&task.time_steps).then(|| kind.score_max(task.time_steps as usize))
        }
    }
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
    let (cells, depots) = match &scenario.domain {
        DomainConfig::Lotz(_) => (0, 0),
        DomainConfig::Uav(u) => (u64::from(u.width) * u64::from(u.height), u.depots.len() as u64),
    };
    let setup = cells.saturating_mul(depots);
    if setup > limits.setup {
        fail(
            "domain.uav.depots".into(),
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
    let (agents, steps) = match &scenario.domain {
        DomainConfig::Lotz(l) => (1, u64::from(l.bits)),
        DomainConfig::Uav(u) => {
            let tasks = u.tasks.defined();
            let steps = tasks.iter().map(|(_, t)| u64::from(t.time_steps)).max().unwrap_or(0);
            (tasks.first().map_or(0, |(_, t)| t.uavs.len() as u64), steps)
        }
    };
    episodes.saturating_mul(1 + subtasks as u64).saturating_mul(agents).saturating_mul(steps)
}

/// Largest grid side.
pub const MAX_SIDE: u32 = 1000;
/// Most UAVs.
pub const MAX_UAVS: usize = 64;
/// Longest episode.
pub const MAX_TIME_STEPS: u32 = 1_000_000;

fn uav_problems(fail: &mut impl FnMut(String, String), uav: &UavConfig) {
    let (w, h) = (uav.width, uav.height);
    let mut grid_valid = true;
    for (field, side) in [("width", w), ("height", h)] {
        if !(1..=MAX_SIDE).contains(&side) {
            fail(format!("domain.uav.{field}"), format!("must be between 1 and {MAX_SIDE}, got {side}"));
            grid_valid = false;
        }
    }
    // Positions are only judged against a valid grid; otherwise the side's own line says it all.
    let on_grid = |x: i32, y: i32| !grid_valid || (x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h);
    let grid = format!("x 0..={}, y 0..={}", w.saturating_sub(1), h.saturating_sub(1));
    if uav.depots.is_empty() {
        fail("domain.uav.depots".into(), "must list at least one depot".into());
    }
    for (i, d) in uav.depots.iter().enumerate() {
        if !on_grid(d.x, d.y) {
            fail(format!("domain.uav.depots[{i}]"), format!("({}, {}) is outside the grid ({grid})", d.x, d.y));
        }
    }
    let tasks = uav.tasks.defined();
    if tasks.is_empty() {
        fail("domain.uav.tasks".into(), "must define at least one of refuel, takeoff_survey, survey".into());
    }
    let uav_count = tasks.first().map_or(0, |(_, t)| t.uavs.len());
    for (id, task) in tasks {
        let at = |field: &str| format!("domain.uav.tasks.{id}.{field}");
        if !(1..=MAX_TIME_STEPS).contains(&task.time_steps) {
            fail(at("time_steps"), format!("must be between 1 and {MAX_TIME_STEPS}, got {}", task.time_steps));
        }
        if task.uavs.is_empty() || task.uavs.len() > MAX_UAVS {
            fail(at("uavs"), format!("must list 1 to {MAX_UAVS} UAVs, got {}", task.uavs.len()));
        } else if task.uavs.len() != uav_count {
            fail(
                at("uavs"),
                format!("must list as many UAVs as every other task ({uav_count}), got {}", task.uavs.len()),
            );
        }
        for (k, u) in task.uavs.iter().enumerate() {
            let at = |field: &str| format!("domain.uav.tasks.{id}.uavs[{k}]{field}");
            if !on_grid(u.x, u.y) {
                fail(at(""), format!("starts at ({}, {}), outside the grid ({grid})", u.x, u.y));
            }
            if !(u.max_fuel.is_finite() && u.max_fuel > 0.0) {
                fail(at(".max_fuel"), format!("must be above 0, got {}", u.max_fuel));
            }
            if !(u.fuel.is_finite() && u.fuel >= 0.0 && u.fuel <= u.max_fuel) {
                fail(at(".fuel"), format!("must be between 0 and max_fuel ({}), got {}", u.max_fuel, u.fuel));
            }
            if !(u.depletion.is_finite() && u.depletion > 0.0) {
                fail(at(".depletion"), format!("must be above 0, got {}", u.depletion));
            }
            if !(u.refuel_rate.is_finite() && u.refuel_rate >= 0.0) {
                fail(at(".refuel_rate"), format!("must be 0 or more, got {}", u.refuel_rate));
            }
            if !(-1000..=1000).contains(&u.z) {
                fail(at(".z"), format!("must be between -1000 and 1000, got {}", u.z));
            }
            if let Some(id) = &u.id
                && let Some(message) = uav_id_problem(id)
            {
                fail(at(".id"), message);
            }
        }
    }
}

/// Longest UAV id, in characters.
pub const MAX_UAV_ID: usize = 64;

/// What is wrong with a UAV's id, if anything.
fn uav_id_problem(id: &str) -> Option<String> {
    let allowed = format!("allowed: 1 to {MAX_UAV_ID} characters, none of them a control character");
    let length = id.chars().count();
    if id.trim().is_empty() {
        Some(format!("must not be empty or blank; {allowed}"))
    } else if length > MAX_UAV_ID {
        Some(format!("is {length} characters long; {allowed}"))
    } else {
        id.chars().find(|c| c.is_control()).map(|c| format!("contains the control character {c:?}; {allowed}"))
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
