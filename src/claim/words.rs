//! A claim said in words, for readers who do not read the checking notation: `end:2:lo == 0`
//! is "the lo score at the end of layer 2 is 0". A teacher's handout prints these.

use super::{Claim, Op, Pick, Quantity, Term};
use crate::named::Named;

impl Claim {
    /// The claim as a sentence, without its notation.
    pub(crate) fn sentence(&self) -> String {
        let subject = term_words(&Term { pick: self.pick.clone(), quantity: self.quantity.clone() });
        let op = match self.op {
            Op::Eq => "is",
            Op::Ne => "is not",
            Op::Lt => "is below",
            Op::Le => "is at most",
            Op::Gt => "is above",
            Op::Ge => "is at least",
        };
        let value = match (&self.other, self.value) {
            (Some(other), _) => term_words(other),
            (None, Some(v)) => super::Shown(Some(v)).to_string(),
            (None, None) => "not measured yet".to_string(),
        };
        let within =
            if self.within > 0.0 { format!(" (within {})", super::Shown(Some(self.within))) } else { String::new() };
        let mut text = format!("{subject} {op} {value}{within}");
        if let Some(first) = text.get(0..1) {
            text = first.to_uppercase() + &text[1..];
        }
        text
    }
}

/// A quantity of some runs in words.
fn term_words(term: &Term) -> String {
    let agent = |a: usize| format!("agent {a}");
    let quantity = match &term.quantity {
        Quantity::Score(id) => format!("the {id} score"),
        Quantity::Best(id) => format!("the best {id} score so far"),
        Quantity::Episode => "the episodes played".into(),
        Quantity::Layer => "the layer".into(),
        Quantity::LtmSize => "the entries of long-term memory".into(),
        Quantity::Reintroductions => "the actions taken from long-term memory".into(),
        Quantity::Events => "the forgetting events found".into(),
        Quantity::Action { agent: a, state } => format!("{}'s action in state {state}", agent(*a)),
        Quantity::LayerEnd { layer, subtask } => format!("the {subtask} score at the end of layer {layer}"),
        Quantity::LayerEndAction { layer, agent: a, state } => {
            format!("{}'s action in state {state} at the end of layer {layer}", agent(*a))
        }
        Quantity::PriorDraws => "this layer's mutations that drew a previous layer's action".into(),
        Quantity::PriorChanges => {
            "this layer's mutations that drew a previous layer's action and changed the pair".into()
        }
        Quantity::TrainedSteps => "this layer's trained agent-steps".into(),
        Quantity::PriorRate => "this layer's draws of a previous layer's action per agent-step".into(),
        Quantity::PriorChangeRate => "this layer's changing draws of a previous layer's action per agent-step".into(),
        Quantity::Eq1 => "Equation 1's prediction".into(),
        Quantity::Eq2 => "Equation 2's prediction".into(),
    };
    format!("{quantity}{}", pick_words(&term.pick))
}

/// Which runs a quantity reads, in words (nothing for the run on screen).
fn pick_words(pick: &Pick) -> String {
    let mut run = Vec::new();
    if let Some(learner) = pick.learner {
        run.push(match learner.name() {
            "ea" => "the (1+1) EA".to_string(),
            "q" => "Q-learning".to_string(),
            other => other.to_string(),
        });
    }
    if let Some(memory) = pick.memory {
        run.push(memory.name().to_uppercase());
    }
    let run = if run.is_empty() { String::new() } else { format!(" under {}", run.join(" and ")) };
    match pick.seeds {
        Some((from, to)) => format!("{run}, mean over seeds {from} to {to}"),
        None => run,
    }
}
