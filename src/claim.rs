//! Claims about a run at one moment: `<quantity> <op> <value>`, as replay scripts write them
//! (`expect lo == 8`, `expect cll.ltm-size > 0`). A claim is parsed once, checked against the
//! run it will read (its subtask, agent and state exist), then measured and judged.
//!
//! The value may be another quantity (`cll.end:3:lotz >= ll.end:3:lotz`), and either side may
//! name runs besides the one on screen: another learner or memory (`q.`, `ea.`, `ll.`, `cll.`)
//! and a mean over seeds (`seeds:1-10.`). `==` and `!=` take a tolerance (`eq1+-0.01`).
//! [`runs`] opens and measures the runs a lesson's claims name.

mod measure;
pub(crate) mod runs;
#[cfg(test)]
mod tests;
mod words;

use measure::check_quantity;
pub(crate) use measure::measure;

use std::fmt;

use crate::lab::Lab;
use crate::named::Named;
use crate::scenario::{LearnerKind, MemoryKind};

/// What a claim measures.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Quantity {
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
    /// The action index of an agent's pair at the end of layer N (`end:1:action:0:49`); none
    /// before that end or while the state was unknown then (the lowest of tied actions).
    LayerEndAction { layer: usize, agent: usize, state: u16 },
    /// The (1+1) EA's mutations in the current layer's training episodes whose drawn action is
    /// one an earlier layer's end had for that state (a previous layer's pair drawn again).
    PriorDraws,
    /// Of those, the ones that changed the pair.
    PriorChanges,
    /// Agent decisions (steps) of the current layer's training episodes.
    TrainedSteps,
    /// `prior-draws` per trained step; none before the first.
    PriorRate,
    /// `prior-changes` per trained step; none before the first.
    PriorChangeRate,
    /// The paper's Equation 1 for the current layer: M·E/|A| (mutation rate, layers ended before
    /// it, actions).
    Eq1,
    /// Equation 2: M·E/|A| + T (T the long-term memory probability).
    Eq2,
}

/// Which runs a quantity reads, besides the one on screen: its memory, its learner, and a mean
/// over seeds `from..=to`.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Pick {
    pub(crate) memory: Option<MemoryKind>,
    pub(crate) learner: Option<LearnerKind>,
    pub(crate) seeds: Option<(u64, u64)>,
}

/// Most seeds a claim may average over.
pub(crate) const MAX_SEEDS: u64 = 100;

impl Pick {
    /// Whether the run on screen (of this memory and learner) is the one read.
    pub(crate) fn is_on_screen(&self, memory: MemoryKind, learner: LearnerKind) -> bool {
        self.seeds.is_none() && self.memory.is_none_or(|m| m == memory) && self.learner.is_none_or(|l| l == learner)
    }

    /// Whether it names a learner or seeds: runs a replay does not have on screen.
    pub(crate) fn names_other_runs(&self) -> bool {
        self.learner.is_some() || self.seeds.is_some()
    }
}

/// A quantity of some runs.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Term {
    pub(crate) pick: Pick,
    pub(crate) quantity: Quantity,
}

/// How a measured value is compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Op {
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
    /// The runs the quantity reads (`side` is its memory).
    pub(crate) pick: Pick,
    pub(crate) quantity: Quantity,
    pub(crate) op: Op,
    /// The value to compare with; `None` is written `none` (no score yet, an unknown state).
    pub(crate) value: Option<f64>,
    /// A quantity to compare with instead of `value`.
    pub(crate) other: Option<Term>,
    /// With `==` and `!=`: equal means within this much (`+-TOL` after the value).
    pub(crate) within: f64,
    /// The claim as written, for messages.
    pub(crate) text: String,
}

/// Which of the three words of a claim is wrong, and why.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ClaimError {
    /// 0 for the quantity, 1 the operator, 2 the value.
    pub(crate) word: usize,
    pub(crate) message: String,
}

/// Why a claim cannot be measured on a run, or the runs it reads cannot be planned.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub(crate) struct Unmeasurable(pub String);

/// Every quantity's form, for messages.
pub(crate) const QUANTITIES: &str = "SUBTASK, best.SUBTASK, end:LAYER:SUBTASK, episode, layer, ltm-size, reintroductions, events, \
     action:AGENT:STATE, end:LAYER:action:AGENT:STATE, prior-draws, prior-changes, trained-steps, prior-rate, prior-change-rate, eq1, eq2 \
     (each may start with runs: ll. cll. ea. q. seeds:FROM-TO.)";

/// A quantity with the runs it reads before it (`seeds:1-10.cll.prior-rate`).
fn parse_term(text: &str) -> Result<Term, String> {
    let mut pick = Pick::default();
    let mut rest = text;
    while let Some((word, after)) = rest.split_once('.') {
        match word {
            "ll" | "cll" if pick.memory.is_none() => pick.memory = MemoryKind::from_name(word).ok(),
            _ if pick.learner.is_none() && LearnerKind::from_name(word).is_ok() => {
                pick.learner = LearnerKind::from_name(word).ok();
            }
            _ if word.starts_with("seeds:") && pick.seeds.is_none() => {
                let range = word.trim_start_matches("seeds:");
                let seeds = range
                    .split_once('-')
                    .and_then(|(a, b)| Some((a.parse::<u64>().ok()?, b.parse::<u64>().ok()?)))
                    .filter(|(a, b)| a <= b && b - a < MAX_SEEDS);
                pick.seeds =
                    Some(seeds.ok_or_else(|| {
                        format!("{word:?} must be seeds:FROM-TO, FROM <= TO, at most {MAX_SEEDS} seeds")
                    })?);
            }
            "ll" | "cll" | "ea" | "q" => return Err(format!("{text:?} names a memory or a learner twice")),
            _ => break,
        }
        rest = after;
    }
    Ok(Term { pick, quantity: parse_quantity(rest, text)? })
}

fn parse_quantity(text: &str, whole: &str) -> Result<Quantity, String> {
    let bad = || format!("unknown quantity {whole:?}; allowed: {QUANTITIES}");
    Ok(match text {
        "prior-draws" => Quantity::PriorDraws,
        "prior-changes" => Quantity::PriorChanges,
        "trained-steps" => Quantity::TrainedSteps,
        "prior-rate" => Quantity::PriorRate,
        "prior-change-rate" => Quantity::PriorChangeRate,
        "eq1" => Quantity::Eq1,
        "eq2" => Quantity::Eq2,
        "episode" => Quantity::Episode,
        "layer" => Quantity::Layer,
        "ltm-size" => Quantity::LtmSize,
        "reintroductions" => Quantity::Reintroductions,
        "events" => Quantity::Events,
        _ if text.starts_with("end:") && text.split(':').nth(2) == Some("action") => {
            let bad = || format!("{text:?} must be end:LAYER:action:AGENT:STATE (a layer from 1, two whole numbers)");
            let parts: Vec<&str> = text.split(':').collect();
            let [_, layer, _, agent, state] = parts.as_slice() else { return Err(bad()) };
            match (layer.parse::<usize>(), agent.parse::<usize>(), state.parse::<u16>()) {
                (Ok(layer), Ok(agent), Ok(state)) if layer >= 1 => Quantity::LayerEndAction { layer, agent, state },
                _ => return Err(bad()),
            }
        }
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
    pub(crate) fn parse(quantity: &str, op: &str, value: &str) -> Result<Self, ClaimError> {
        let term = parse_term(quantity).map_err(|message| ClaimError { word: 0, message })?;
        let op_value = OPS.iter().find(|(name, _)| *name == op).map(|(_, o)| *o).ok_or_else(|| {
            let names: Vec<&str> = OPS.iter().map(|(n, _)| *n).collect();
            ClaimError { word: 1, message: format!("unknown comparison {op:?}; allowed: {}", names.join(" ")) }
        })?;
        let bad = |message: String| ClaimError { word: 2, message };
        let (base, within) = match value.rsplit_once("+-") {
            Some(_) if !matches!(op_value, Op::Eq | Op::Ne) => {
                return Err(bad("a tolerance (+-TOL) goes only with == or !=".into()));
            }
            Some((base, tol)) => {
                let tol = tol.parse::<f64>().ok().filter(|t| t.is_finite() && *t >= 0.0);
                (base, tol.ok_or_else(|| bad(format!("tolerance must be a number from 0, got {value:?}")))?)
            }
            None => (value, 0.0),
        };
        let (number, other) = match base {
            "none" if within > 0.0 => return Err(bad("`none` takes no tolerance".into())),
            "none" if matches!(op_value, Op::Eq | Op::Ne) => (None, None),
            "none" => return Err(bad("`none` compares only with == or !=".into())),
            _ => match base.parse::<f64>() {
                Ok(v) if v.is_finite() => (Some(v), None),
                Ok(_) => return Err(bad(format!("value must be a finite number, got {value:?}"))),
                Err(_) => match parse_term(base) {
                    Ok(term) => (None, Some(term)),
                    Err(m) => return Err(bad(format!("value must be a number, none or a quantity ({m})"))),
                },
            },
        };
        let text = format!("{quantity} {op} {value}");
        Ok(Self {
            side: term.pick.memory,
            pick: term.pick,
            quantity: term.quantity,
            op: op_value,
            value: number,
            other,
            within,
            text,
        })
    }

    /// Every term the claim reads: its quantity, and the one it compares with.
    pub(crate) fn terms(&self) -> Vec<Term> {
        let mut terms = vec![Term { pick: self.pick.clone(), quantity: self.quantity.clone() }];
        terms.extend(self.other.clone());
        terms
    }

    /// Whether the claim reads runs other than those a replay shows (a learner, seeds).
    pub(crate) fn names_other_runs(&self) -> bool {
        self.terms().iter().any(|t| t.pick.names_other_runs())
    }

    /// Whether the claim can be measured on `lab`: its subtask, agent and state exist.
    pub(crate) fn check_against(&self, lab: &Lab) -> Result<(), Unmeasurable> {
        self.terms().iter().try_for_each(|t| check_quantity(&t.quantity, lab))
    }

    /// The claim's quantity on `lab` now; `events` are the run's forgetting events so far.
    #[cfg(test)]
    pub(crate) fn measure(&self, lab: &Lab, events: &[crate::metrics::ForgettingEvent]) -> Option<f64> {
        measure(&self.quantity, lab, events)
    }

    /// The claim measured on `lab` now (its other quantity too), and judged.
    #[cfg(test)]
    pub(crate) fn judge(&self, lab: &Lab, events: &[crate::metrics::ForgettingEvent]) -> Verdict {
        self.judge_with(|term| measure(&term.quantity, lab, events))
    }

    /// The claim judged on the values `read` gives its terms.
    pub(crate) fn judge_with(&self, mut read: impl FnMut(&Term) -> Option<f64>) -> Verdict {
        let terms = self.terms();
        let measured = read(&terms[0]);
        let against = terms.get(1).map(&mut read);
        let holds = self.compare(measured, against.unwrap_or(self.value));
        Verdict { claim: self.text.clone(), measured, against, holds, on_screen: true }
    }

    /// Whether `measured` satisfies the claim.
    #[cfg(test)]
    pub(crate) fn holds(&self, measured: Option<f64>) -> bool {
        self.compare(measured, self.value)
    }

    fn compare(&self, measured: Option<f64>, want: Option<f64>) -> bool {
        let (Some(got), Some(want)) = (measured, want) else {
            // A comparison with a quantity that has no value fails, whatever the operator.
            if self.other.is_some() {
                return false;
            }
            let same = measured.is_none() && want.is_none();
            return match self.op {
                Op::Eq => same,
                Op::Ne => !same,
                _ => false,
            };
        };
        let equal = (got - want).abs() <= EQUAL_WITHIN.max(self.within + EQUAL_WITHIN);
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

/// A claim with the value it was measured at (and the value of the quantity it compares with).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Verdict {
    pub(crate) claim: String,
    pub(crate) measured: Option<f64>,
    pub(crate) against: Option<Option<f64>>,
    pub(crate) holds: bool,
    /// Whether every run the claim reads is the one on screen (a lesson's judge says; others
    /// take it as so).
    pub(crate) on_screen: bool,
}

impl Verdict {
    /// The measured values as messages show them: `8`, or `16 vs 12` for a comparison.
    pub(crate) fn values(&self) -> String {
        match self.against {
            None => Shown(self.measured).to_string(),
            Some(other) => format!("{} vs {}", Shown(self.measured), Shown(other)),
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mark = if self.holds { "holds" } else { "FAILS" };
        write!(f, "{mark}  {}  (measured {})", self.claim, self.values())
    }
}

/// The highest recorded score of subtask `j` so far; none before the first episode.
pub(crate) fn highest(curve: &crate::engine::ScoreCurve, j: usize) -> Option<f64> {
    curve.series(j).max_by(f64::total_cmp)
}

/// A measured value as messages show it: `none`, or the shortest decimal that reads back.
pub(crate) struct Shown(pub Option<f64>);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            None => write!(f, "none"),
            Some(v) => write!(f, "{v}"),
        }
    }
}
