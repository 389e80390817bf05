//! Checks of a parsed scenario, each naming the field, what is wrong and what is allowed.

use super::load::Problem;
use super::{DomainConfig, LayerConfig, LearnerKind, Scenario};

/// Longest LO*TZ bitstring (state ids are 16-bit and panels must stay readable).
pub const MAX_BITS: u32 = 4096;
/// Largest episode budget of one layer.
pub const MAX_EPISODES: u64 = 1_000_000_000;
/// Most layers in a schedule.
pub const MAX_LAYERS: usize = 64;

/// Every problem of the scenario, in file order.
pub fn problems(scenario: &Scenario) -> Vec<Problem> {
    let mut out = Vec::new();
    let mut fail = |path: String, message: String| out.push(Problem { location: path, message });

    if scenario.name.trim().is_empty() {
        fail("name".into(), "must not be empty".into());
    }
    let subtasks = match &scenario.domain {
        DomainConfig::Lotz(lotz) => {
            if !(1..=MAX_BITS).contains(&lotz.bits) {
                fail("domain.lotz.bits".into(), format!("must be between 1 and {MAX_BITS}, got {}", lotz.bits));
            }
            if scenario.learner == LearnerKind::Q {
                fail("learner".into(), "q (Q-learning) is not available for the lotz domain; allowed: ea".into());
            }
            vec!["lo", "tz", "lotz"]
        }
    };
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
    }
    out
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
        fail(at("subtask"), format!("unknown subtask {:?}; allowed: {}", layer.subtask, subtasks.join(", ")));
    }
    if !(1..=MAX_EPISODES).contains(&layer.episodes) {
        fail(at("episodes"), format!("must be between 1 and {MAX_EPISODES}, got {}", layer.episodes));
    }
    if let Some(halt) = layer.halt_at {
        if !halt.is_finite() || halt < 0.0 {
            fail(at("halt_at"), format!("must be a score of 0 or more, got {halt}"));
        }
    }
    if let Some(rate) = layer.mutation_rate {
        probability(fail, &at("mutation_rate"), rate);
    }
}
