//! What each quantity of a claim measures on a run, and whether a run can measure it.

use super::{Quantity, Unmeasurable};
use crate::lab::Lab;
use crate::metrics::ForgettingEvent;

/// Whether `quantity` can be measured on `lab`.
pub(super) fn check_quantity(quantity: &Quantity, lab: &Lab) -> Result<(), Unmeasurable> {
    let snap = lab.snapshot();
    let mutates = lab.setup().learner().mutates();
    match quantity {
        Quantity::PriorDraws
        | Quantity::PriorChanges
        | Quantity::PriorRate
        | Quantity::PriorChangeRate
        | Quantity::Eq1
        | Quantity::Eq2
            if !mutates =>
        {
            Err(Unmeasurable(
                "prior draws and the equations read the (1+1) EA's mutations; this run learns by Q-learning".into(),
            ))
        }
        Quantity::Score(id) | Quantity::Best(id) | Quantity::LayerEnd { subtask: id, .. }
            if snap.info.subtask(id).is_none() =>
        {
            Err(Unmeasurable(format!("unknown subtask {id:?}; allowed: {}", snap.info.subtask_ids().join(", "))))
        }
        Quantity::LayerEnd { layer, .. } | Quantity::LayerEndAction { layer, .. }
            if *layer > lab.setup().layers.len() =>
        {
            Err(Unmeasurable(format!(
                "layer {layer} does not exist; the run has layers 1 to {}",
                lab.setup().layers.len()
            )))
        }
        Quantity::Action { agent, state } | Quantity::LayerEndAction { agent, state, .. } => {
            let (agents, states) = (snap.info.agents(), snap.info.states);
            if *agent >= agents {
                Err(Unmeasurable(format!(
                    "agent {agent} does not exist; the run has agents 0 to {}",
                    agents.saturating_sub(1)
                )))
            } else if usize::from(*state) >= states {
                Err(Unmeasurable(format!(
                    "state {state} does not exist; the run has states 0 to {}",
                    states.saturating_sub(1)
                )))
            } else {
                Ok(())
            }
        }
        _ => Ok(()),
    }
}

/// The layer's share of a run total: the counters since the current layer began.
fn this_layer(lab: &Lab) -> crate::engine::Counters {
    let snap = lab.snapshot();
    let now = snap.counters;
    let layer = snap.position.layer;
    let base = snap.layer_ends.iter().find(|e| e.layer + 1 == layer).map(|e| e.counters).unwrap_or_default();
    let d = |a: u64, b: u64| a.saturating_sub(b);
    let mut out = now;
    out.trained_steps = d(now.trained_steps, base.trained_steps);
    out.decisions.prior_draws = d(now.decisions.prior_draws, base.decisions.prior_draws);
    out.decisions.prior_changes = d(now.decisions.prior_changes, base.decisions.prior_changes);
    out
}

/// `quantity` on `lab` now; `events` are the run's forgetting events so far.
pub(crate) fn measure(quantity: &Quantity, lab: &Lab, events: &[ForgettingEvent]) -> Option<f64> {
    let snap = lab.snapshot();
    let subtask = |id: &str| snap.info.subtask(id).map(|j| j.index());
    let per_step = |count: u64, steps: u64| (steps > 0).then(|| count as f64 / steps as f64);
    let equation = || {
        let layer = snap.position.layer;
        let m = lab.setup().layers.get(layer)?.mutation_rate;
        Some(m * layer as f64 / snap.info.actions() as f64)
    };
    match quantity {
        Quantity::Score(id) => {
            let last = snap.curve.len().checked_sub(1)?;
            subtask(id).map(|j| snap.curve.episode(last)[j])
        }
        Quantity::Best(id) => subtask(id).and_then(|j| super::highest(snap.curve, j)),
        Quantity::Episode => Some(snap.position.episode as f64),
        Quantity::Layer => Some((snap.position.layer + 1) as f64),
        Quantity::LtmSize => Some(snap.ltm.iter().map(|m| m.len()).sum::<usize>() as f64),
        Quantity::Reintroductions => Some(snap.counters.decisions.ltm_draws as f64),
        Quantity::Events => Some(events.len() as f64),
        Quantity::Action { agent, state } => {
            snap.policies.get(*agent)?.action(crate::ids::StateId(*state)).map(|a| f64::from(a.0))
        }
        Quantity::LayerEnd { layer, subtask: id } => {
            let j = subtask(id)?;
            snap.layer_ends.iter().find(|end| end.layer + 1 == *layer).and_then(|end| end.scores.get(j).copied())
        }
        Quantity::LayerEndAction { layer, agent, state } => {
            let end = snap.layer_ends.iter().find(|end| end.layer + 1 == *layer)?;
            let mask = *end.policies.get(*agent)?.masks.get(usize::from(*state))?;
            (mask != 0).then(|| f64::from(mask.trailing_zeros()))
        }
        Quantity::PriorDraws => Some(this_layer(lab).decisions.prior_draws as f64),
        Quantity::PriorChanges => Some(this_layer(lab).decisions.prior_changes as f64),
        Quantity::TrainedSteps => Some(this_layer(lab).trained_steps as f64),
        Quantity::PriorRate => {
            let c = this_layer(lab);
            per_step(c.decisions.prior_draws, c.trained_steps)
        }
        Quantity::PriorChangeRate => {
            let c = this_layer(lab);
            per_step(c.decisions.prior_changes, c.trained_steps)
        }
        Quantity::Eq1 => equation(),
        Quantity::Eq2 => equation().map(|p| p + lab.setup().scenario.ltm_probability),
    }
}
