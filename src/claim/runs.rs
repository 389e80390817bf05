//! The runs a lesson's claims name besides the one on screen: the step's run under another
//! memory or learner (`cll.`, `q.`), or over a range of seeds (`seeds:1-10.`), each run to its
//! end and read there; a range gives the mean over its seeds.
//!
//! A lesson plans its runs before any of them runs ([`Runs::plan`]): which runs its claims read,
//! what each is read for, and what they cost. Each run is then run once, when a claim first
//! reads it; every quantity the lesson reads on it is measured at its end and the run dropped,
//! so a lesson holds a few numbers per run, never the runs.

use std::collections::BTreeMap;

use super::{Claim, Pick, Quantity, Term, Unmeasurable, Verdict, measure};
use crate::lab::Lab;
use crate::metrics::ForgettingEvent;
use crate::metrics::events::EventFinder;
use crate::scenario::Request;

/// Most runs a lesson's claims may read (each seed of a `seeds:` range is one): a run measured is
/// kept as its values, a few bytes, but opening one costs its set-up whatever its length.
pub(crate) const MAX_RUNS: usize = 100_000;

/// The runs a lesson's claims read, by the run a claim's term starts from (the step's run with
/// the term's memory and learner, the seed left out), then by seed.
#[derive(Clone, Debug, Default)]
pub struct Runs {
    groups: BTreeMap<String, Group>,
    /// Runs planned or run, over every group.
    count: usize,
}

/// Runs that differ only in their seed.
#[derive(Clone, Debug)]
struct Group {
    /// The request of every run of the group, its seed left out.
    request: Request,
    /// Agent decisions one run may simulate, and the scenario's label, once planned.
    cost: Option<(u64, String)>,
    by_seed: BTreeMap<Option<u64>, Run>,
}

/// One run: what the lesson reads on it, and once it has run, those values at its end.
#[derive(Clone, Debug, Default)]
struct Run {
    quantities: Vec<Quantity>,
    values: Option<Vec<Option<f64>>>,
}

/// What planning a term added to a lesson's cost.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Added {
    /// Runs not planned before.
    pub(crate) runs: u64,
    /// Agent decisions each of them may simulate.
    pub(crate) each: u64,
    /// Their scenario, as messages name it.
    pub(crate) scenario: String,
}

impl Added {
    /// Agent decisions the new runs may simulate together.
    pub(crate) fn agent_steps(&self) -> u64 {
        self.runs.saturating_mul(self.each)
    }
}

/// The group `pick` names on top of `base` (its key and request) and the seeds of its runs: the
/// range's, or the base's own.
fn group_of(base: &Request, pick: &Pick) -> (String, Request, Vec<Option<u64>>) {
    let mut overrides = base.overrides.clone();
    if let Some(memory) = pick.memory {
        overrides = overrides.memory(memory);
    }
    if let Some(learner) = pick.learner {
        overrides = overrides.learner(learner);
    }
    let own = overrides.seed.take();
    let request = Request { source: base.source.clone(), overrides };
    let seeds = match pick.seeds {
        Some((from, to)) => (from..=to).map(Some).collect(),
        None => vec![own],
    };
    (format!("{request:?}"), request, seeds)
}

fn with_seed(request: &Request, seed: Option<u64>) -> Request {
    Request { source: request.source.clone(), overrides: request.overrides.clone().seed(seed) }
}

/// The requests `pick` names on top of `base`: one, or one per seed of its range.
pub(crate) fn requests(base: &Request, pick: &Pick) -> Vec<Request> {
    let (_, request, seeds) = group_of(base, pick);
    seeds.into_iter().map(|seed| with_seed(&request, seed)).collect()
}

/// `quantities` measured on the run of `request` at its end; none where it does not open.
fn run_and_measure(request: &Request, quantities: &[Quantity]) -> Vec<Option<f64>> {
    let Ok(scenario) = request.open() else { return vec![None; quantities.len()] };
    let Ok(mut lab) = Lab::new(scenario) else { return vec![None; quantities.len()] };
    lab.count_prior_draws();
    lab.run_to_end();
    let mut finder = EventFinder::default();
    lab.update_events(&mut finder);
    let events: &[ForgettingEvent] = finder.up_to(lab.curve().len());
    quantities.iter().map(|q| measure(q, &lab, events)).collect()
}

impl Runs {
    /// Runs planned so far.
    #[cfg(test)]
    pub(crate) fn count(&self) -> usize {
        self.count
    }

    fn group(&mut self, key: String, request: Request) -> &mut Group {
        self.groups.entry(key).or_insert_with(|| Group { request, cost: None, by_seed: BTreeMap::new() })
    }

    /// Plans the runs `term` reads on top of `base` (none is run): what they add to the lesson's
    /// cost, or why they cannot be planned (a run that does not open, more than [`MAX_RUNS`]).
    pub(crate) fn plan(&mut self, base: &Request, term: &Term) -> Result<Added, Unmeasurable> {
        let (key, request, seeds) = group_of(base, &term.pick);
        let group = self.group(key, request);
        let (each, scenario) = match &group.cost {
            Some(cost) => cost.clone(),
            None => {
                let valid =
                    group.request.open().map_err(|e| Unmeasurable(format!("the run it names does not open: {e}")))?;
                let cost = (valid.agent_steps(), valid.label());
                group.cost = Some(cost.clone());
                cost
            }
        };
        let mut runs = 0;
        for seed in seeds {
            let run = group.by_seed.entry(seed).or_insert_with(|| {
                runs += 1;
                Run::default()
            });
            if !run.quantities.contains(&term.quantity) {
                run.quantities.push(term.quantity.clone());
            }
        }
        self.count += runs;
        if self.count > MAX_RUNS {
            return Err(Unmeasurable(format!(
                "the lesson's claims would read {} runs or more (each seed of seeds:FROM-TO is one), over the {MAX_RUNS} a lesson may read",
                self.count
            )));
        }
        Ok(Added { runs: runs as u64, each, scenario })
    }

    /// `quantity` at the end of the run of `request` with `seed`: run now (with every quantity
    /// planned on it) if it has not been, then dropped.
    fn value(&mut self, key: String, request: Request, seed: Option<u64>, quantity: &Quantity) -> Option<f64> {
        let group = self.group(key, request);
        let fresh = !group.by_seed.contains_key(&seed);
        let run = group.by_seed.entry(seed).or_default();
        if !run.quantities.contains(quantity) {
            // Not planned (a caller that did not plan): measured with the rest, on a run again.
            run.quantities.push(quantity.clone());
            run.values = None;
        }
        if run.values.is_none() {
            run.values = Some(run_and_measure(&with_seed(&group.request, seed), &run.quantities));
        }
        let at = run.quantities.iter().position(|q| q == quantity)?;
        let value = run.values.as_ref().and_then(|v| v.get(at).copied().flatten());
        self.count += usize::from(fresh);
        value
    }

    /// `term` read on the runs it names on top of `base`, at their ends: the mean over its seeds;
    /// none if a run cannot be opened or one of them has no value.
    pub(crate) fn read(&mut self, base: &Request, term: &Term) -> Option<f64> {
        let (key, request, seeds) = group_of(base, &term.pick);
        let n = seeds.len();
        let mut sum = 0.0;
        for seed in seeds {
            sum += self.value(key.clone(), request.clone(), seed, &term.quantity)?;
        }
        Some(sum / n as f64)
    }

    /// `claim` judged: a term that reads the run on screen reads `lab` now (with `events`), any
    /// other the runs it names on top of `base` (the request `lab` was opened from).
    pub(crate) fn judge(&mut self, claim: &Claim, lab: &Lab, events: &[ForgettingEvent], base: &Request) -> Verdict {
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
    pub(crate) fn check(claim: &Claim, lab: &Lab, base: &Request) -> std::result::Result<(), Unmeasurable> {
        let (memory, learner) = (lab.setup().memory(), lab.setup().learner());
        for term in claim.terms() {
            let one = Claim { pick: Pick::default(), other: None, quantity: term.quantity.clone(), ..claim.clone() };
            if term.pick.is_on_screen(memory, learner) {
                one.check_against(lab)?;
                continue;
            }
            // One run of the pick is enough to know its subtasks, agents and states.
            let Some(request) = requests(base, &term.pick).into_iter().next() else { continue };
            let other = request.open().map_err(|e| Unmeasurable(format!("the run it names does not open: {e}")))?;
            one.check_against(
                &Lab::new(other).map_err(|e| Unmeasurable(format!("the run it names does not open: {e}")))?,
            )?;
        }
        Ok(())
    }
}
