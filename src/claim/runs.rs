//! The runs a lesson's claims name besides the one on screen: the step's run under another
//! memory or learner (`cll.`, `q.`), or over a range of seeds (`seeds:1-10.`), each run to its
//! end and read there; a range gives the mean over its seeds. Runs are opened once and kept.

use std::collections::BTreeMap;

use super::{Claim, Pick, Term, Verdict, measure};
use crate::error::Result;
use crate::lab::Lab;
use crate::metrics::ForgettingEvent;
use crate::metrics::events::EventFinder;
use crate::scenario::Request;

/// A finished run and its forgetting events.
#[derive(Clone, Debug)]
struct Finished {
    lab: Lab,
    events: Vec<ForgettingEvent>,
}

/// The runs opened so far, by the request that opened them.
#[derive(Clone, Debug, Default)]
pub struct Runs {
    done: BTreeMap<String, Finished>,
}

/// The requests `pick` names on top of `base`: one, or one per seed of its range.
pub fn requests(base: &Request, pick: &Pick) -> Vec<Request> {
    let with = |seed: Option<u64>| {
        let mut overrides = base.overrides.clone();
        if let Some(memory) = pick.memory {
            overrides = overrides.memory(memory);
        }
        if let Some(learner) = pick.learner {
            overrides = overrides.learner(learner);
        }
        if let Some(seed) = seed {
            overrides = overrides.seed(seed);
        }
        Request { source: base.source.clone(), overrides }
    };
    match pick.seeds {
        Some((from, to)) => (from..=to).map(|s| with(Some(s))).collect(),
        None => vec![with(None)],
    }
}

impl Runs {
    /// The finished run of `request`, run now if it has not been.
    fn finished(&mut self, request: &Request) -> Result<&Finished> {
        let key = format!("{request:?}");
        if !self.done.contains_key(&key) {
            let mut lab = Lab::new(request.open()?);
            lab.count_prior_draws();
            lab.run_to_end();
            let mut finder = EventFinder::default();
            lab.update_events(&mut finder);
            let events = finder.up_to(lab.curve().len()).to_vec();
            self.done.insert(key.clone(), Finished { lab, events });
        }
        self.done.get(&key).ok_or_else(|| crate::error::Error::Failed("a run was lost".into()))
    }

    /// `term` read on the runs it names on top of `base`, at their ends: the mean over its seeds;
    /// none if a run cannot be opened or one of them has no value.
    pub fn read(&mut self, base: &Request, term: &Term) -> Option<f64> {
        let requests = requests(base, &term.pick);
        let mut sum = 0.0;
        for request in &requests {
            let run = self.finished(request).ok()?;
            sum += measure(&term.quantity, &run.lab, &run.events)?;
        }
        Some(sum / requests.len() as f64)
    }

    /// `claim` judged: a term that reads the run on screen reads `lab` now (with `events`), any
    /// other the runs it names on top of `base` (the request `lab` was opened from).
    pub fn judge(&mut self, claim: &Claim, lab: &Lab, events: &[ForgettingEvent], base: &Request) -> Verdict {
        let (memory, learner) = (lab.setup().memory(), lab.setup().learner());
        claim.judge_with(|term| {
            if term.pick.is_on_screen(memory, learner) {
                measure(&term.quantity, lab, events)
            } else {
                self.read(base, term)
            }
        })
    }

    /// Whether every run `claim` names on top of `base` opens and can measure it.
    pub fn check(claim: &Claim, lab: &Lab, base: &Request) -> std::result::Result<(), String> {
        let (memory, learner) = (lab.setup().memory(), lab.setup().learner());
        for term in claim.terms() {
            let one = Claim { pick: Pick::default(), other: None, quantity: term.quantity.clone(), ..claim.clone() };
            if term.pick.is_on_screen(memory, learner) {
                one.check_against(lab)?;
                continue;
            }
            // One run of the pick is enough to know its subtasks, agents and states.
            let Some(request) = requests(base, &term.pick).into_iter().next() else { continue };
            let other = request.open().map_err(|e| format!("the run it names does not open: {e}"))?;
            one.check_against(&Lab::new(other))?;
        }
        Ok(())
    }
}
