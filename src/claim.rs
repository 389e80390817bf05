//! Claims about a run at one moment: `<quantity> <op> <value>`, as replay scripts write them
//! (`expect lo == 8`, `expect cll.ltm-size > 0`). A claim is parsed once, checked against the
//! run it will read (its subtask, agent and state exist), then measured and judged.

use std::fmt;

use crate::lab::Lab;
use crate::metrics::ForgettingEvent;
use crate::named::Named;
use crate::scenario::MemoryKind;

/// What a claim measures.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// The latest evaluation score of a subtask (`lo`, `refuel`).
    Score(String),
    /// The highest recorded score of a subtask so far (`best.lo`).
    Best(String),
    /// Episodes done in the whole run.
    Episode,
    /// The current layer, from 1.
    Layer,
    /// Entries of long-term memory, over every agent.
    LtmSize,
    /// Changed pairs that took their action from long-term memory.
    Reintroductions,
    /// Forgetting events so far.
    Events,
    /// The action index of an agent's pair (`action:0:3`); none while the state is unknown.
    Action { agent: usize, state: u16 },
    /// A subtask's score at the end of layer N, from 1 (`end:2:lo`); none before that end.
    LayerEnd { layer: usize, subtask: String },
}

/// How a measured value is compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

/// The operators as written, in the order messages list them.
const OPS: [(&str, Op); 6] =
    [("==", Op::Eq), ("!=", Op::Ne), ("<", Op::Lt), ("<=", Op::Le), (">", Op::Gt), (">=", Op::Ge)];

/// Scores are decimals: equal means within this much.
const EQUAL_WITHIN: f64 = 1e-9;

/// One claim.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// The run it reads when two are side by side (`ll.` or `cll.` before the quantity).
    pub side: Option<MemoryKind>,
    pub quantity: Quantity,
    pub op: Op,
    /// The value to compare with; `None` is written `none` (no score yet, an unknown state).
    pub value: Option<f64>,
    /// The claim as written, for messages.
    pub text: String,
}

/// Which of the three words of a claim is wrong, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimError {
    /// 0 for the quantity, 1 the operator, 2 the value.
    pub word: usize,
    pub message: String,
}

/// Every quantity's form, for messages.
pub const QUANTITIES: &str = "SUBTASK, best.SUBTASK, end:LAYER:SUBTASK, episode, layer, ltm-size, reintroductions, events, \
     action:AGENT:STATE (each may start ll. or cll.)";

fn parse_quantity(text: &str) -> Result<Quantity, String> {
    let bad = || format!("unknown quantity {text:?}; allowed: {QUANTITIES}");
    Ok(match text {
        "episode" => Quantity::Episode,
        "layer" => Quantity::Layer,
        "ltm-size" => Quantity::LtmSize,
        "reintroductions" => Quantity::Reintroductions,
        "events" => Quantity::Events,
        _ if text.starts_with("end:") => {
            let bad = || format!("{text:?} must be end:LAYER:SUBTASK (a layer from 1, a subtask id)");
            let mut parts = text.split(':').skip(1);
            let (Some(layer), Some(subtask), None) = (parts.next(), parts.next(), parts.next()) else {
                return Err(bad());
            };
            match layer.parse::<usize>() {
                Ok(layer) if layer >= 1 && is_word(subtask) => {
                    Quantity::LayerEnd { layer, subtask: subtask.to_string() }
                }
                _ => return Err(bad()),
            }
        }
        _ if text.starts_with("action:") => {
            let mut parts = text.split(':').skip(1);
            let (Some(agent), Some(state), None) = (parts.next(), parts.next(), parts.next()) else {
                return Err(format!("{text:?} must be action:AGENT:STATE (two whole numbers)"));
            };
            match (agent.parse::<usize>(), state.parse::<u16>()) {
                (Ok(agent), Ok(state)) => Quantity::Action { agent, state },
                _ => return Err(format!("{text:?} must be action:AGENT:STATE (two whole numbers)")),
            }
        }
        _ => match text.strip_prefix("best.") {
            Some(id) if is_word(id) => Quantity::Best(id.to_string()),
            None if is_word(text) => Quantity::Score(text.to_string()),
            _ => return Err(bad()),
        },
    })
}

fn is_word(text: &str) -> bool {
    !text.is_empty() && text.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl Claim {
    /// A claim from its three words.
    pub fn parse(quantity: &str, op: &str, value: &str) -> Result<Self, ClaimError> {
        let (side, rest) = match quantity.split_once('.') {
            Some((side, rest)) if side == "ll" || side == "cll" => (MemoryKind::from_name(side).ok(), rest),
            _ => (None, quantity),
        };
        let quantity_value = parse_quantity(rest).map_err(|message| ClaimError { word: 0, message })?;
        let op_value = OPS.iter().find(|(name, _)| *name == op).map(|(_, o)| *o).ok_or_else(|| {
            let names: Vec<&str> = OPS.iter().map(|(n, _)| *n).collect();
            ClaimError { word: 1, message: format!("unknown comparison {op:?}; allowed: {}", names.join(" ")) }
        })?;
        let number = match value {
            "none" if matches!(op_value, Op::Eq | Op::Ne) => None,
            "none" => return Err(ClaimError { word: 2, message: "`none` compares only with == or !=".into() }),
            _ => Some(value.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| ClaimError {
                word: 2,
                message: format!("value must be a number or none, got {value:?}"),
            })?),
        };
        let text = format!("{quantity} {op} {value}");
        Ok(Self { side, quantity: quantity_value, op: op_value, value: number, text })
    }

    /// Whether the claim can be measured on `lab`: its subtask, agent and state exist.
    pub fn check_against(&self, lab: &Lab) -> Result<(), String> {
        let snap = lab.snapshot();
        match &self.quantity {
            Quantity::Score(id) | Quantity::Best(id) | Quantity::LayerEnd { subtask: id, .. }
                if snap.info.subtask(id).is_none() =>
            {
                Err(format!("unknown subtask {id:?}; allowed: {}", snap.info.subtask_ids().join(", ")))
            }
            Quantity::LayerEnd { layer, .. } if *layer > lab.setup().layers.len() => {
                Err(format!("layer {layer} does not exist; the run has layers 1 to {}", lab.setup().layers.len()))
            }
            Quantity::Action { agent, state } => {
                let (agents, states) = (snap.info.agents(), snap.info.states);
                if *agent >= agents {
                    Err(format!("agent {agent} does not exist; the run has agents 0 to {}", agents.saturating_sub(1)))
                } else if usize::from(*state) >= states {
                    Err(format!("state {state} does not exist; the run has states 0 to {}", states.saturating_sub(1)))
                } else {
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }

    /// The claim's quantity on `lab` now; `events` are the run's forgetting events so far.
    pub fn measure(&self, lab: &Lab, events: &[ForgettingEvent]) -> Option<f64> {
        let snap = lab.snapshot();
        let subtask = |id: &str| snap.info.subtask(id).map(|j| j.index());
        match &self.quantity {
            Quantity::Score(id) => {
                let last = snap.curve.len().checked_sub(1)?;
                subtask(id).map(|j| snap.curve.episode(last)[j])
            }
            Quantity::Best(id) => subtask(id).and_then(|j| highest(snap.curve, j)),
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
        }
    }

    /// The claim measured on `lab` now, and judged.
    pub fn judge(&self, lab: &Lab, events: &[ForgettingEvent]) -> Verdict {
        let measured = self.measure(lab, events);
        Verdict { claim: self.text.clone(), measured, holds: self.holds(measured) }
    }

    /// Whether `measured` satisfies the claim.
    pub fn holds(&self, measured: Option<f64>) -> bool {
        let (Some(got), Some(want)) = (measured, self.value) else {
            let same = measured.is_none() && self.value.is_none();
            return match self.op {
                Op::Eq => same,
                Op::Ne => !same,
                _ => false,
            };
        };
        let equal = (got - want).abs() <= EQUAL_WITHIN;
        match self.op {
            Op::Eq => equal,
            Op::Ne => !equal,
            Op::Lt => got < want && !equal,
            Op::Le => got <= want || equal,
            Op::Gt => got > want && !equal,
            Op::Ge => got >= want || equal,
        }
    }
}

/// A claim with the value it was measured at.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub claim: String,
    pub measured: Option<f64>,
    pub holds: bool,
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mark = if self.holds { "holds" } else { "FAILS" };
        write!(f, "{mark}  {}  (measured {})", self.claim, Shown(self.measured))
    }
}

/// The highest recorded score of subtask `j` so far; none before the first episode.
pub fn highest(curve: &crate::engine::ScoreCurve, j: usize) -> Option<f64> {
    curve.series(j).max_by(f64::total_cmp)
}

/// A measured value as messages show it: `none`, or the shortest decimal that reads back.
pub struct Shown(pub Option<f64>);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            None => write!(f, "none"),
            Some(v) => write!(f, "{v}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(q: &str, op: &str, v: &str) -> Claim {
        Claim::parse(q, op, v).unwrap()
    }

    #[test]
    fn claims_parse_and_judge() {
        let c = claim("cll.lo", ">=", "8");
        assert_eq!((c.side, &c.quantity), (Some(MemoryKind::Cll), &Quantity::Score("lo".into())));
        assert!(c.holds(Some(8.0)) && !c.holds(Some(7.0)) && !c.holds(None));
        assert!(claim("refuel", "<", "0.1").holds(Some(0.05)));
        assert!(!claim("refuel", "<", "0.1").holds(Some(0.1)));
        assert!(claim("action:0:3", "==", "none").holds(None));
        assert!(claim("action:0:3", "!=", "none").holds(Some(1.0)));
        assert_eq!(claim("action:1:7", "==", "1").quantity, Quantity::Action { agent: 1, state: 7 });
        assert_eq!(claim("best.tz", "==", "3").quantity, Quantity::Best("tz".into()));
        assert_eq!(claim("end:2:lo", "==", "0").quantity, Quantity::LayerEnd { layer: 2, subtask: "lo".into() });
        assert_eq!(Claim::parse("end:0:lo", "==", "0").unwrap_err().word, 0);
    }

    #[test]
    fn bad_claims_name_the_wrong_word() {
        assert_eq!(Claim::parse("lo", "=", "8").unwrap_err().word, 1);
        assert_eq!(Claim::parse("lo", "==", "eight").unwrap_err().word, 2);
        assert_eq!(Claim::parse("lo", "<", "none").unwrap_err().word, 2);
        let e = Claim::parse("action:x:3", "==", "1").unwrap_err();
        assert_eq!(e.word, 0);
        assert!(Claim::parse("lo lo", "==", "1").unwrap_err().message.contains("allowed"));
    }

    #[test]
    fn claims_are_checked_against_the_run() {
        let lab = Lab::open("lotz-8", &crate::scenario::Overrides::default()).unwrap();
        assert!(claim("lo", "==", "8").check_against(&lab).is_ok());
        assert!(claim("refuel", "==", "1").check_against(&lab).unwrap_err().contains("lo, tz, lotz"));
        assert!(claim("action:0:8", "==", "1").check_against(&lab).unwrap_err().contains("states 0 to 7"));
        assert_eq!(claim("lo", "==", "none").measure(&lab, &[]), None);
        assert_eq!(claim("layer", "==", "1").measure(&lab, &[]), Some(1.0));
        assert!(claim("end:4:lo", "==", "1").check_against(&lab).unwrap_err().contains("layers 1 to 3"));
        let mut lab = lab;
        lab.finish_layer();
        assert_eq!(claim("end:1:lo", "==", "8").judge(&lab, &[]).to_string(), "holds  end:1:lo == 8  (measured 8)");
        assert_eq!(claim("end:2:lo", "==", "8").judge(&lab, &[]).to_string(), "FAILS  end:2:lo == 8  (measured none)");
    }
}
