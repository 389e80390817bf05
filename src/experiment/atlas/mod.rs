//! `cll atlas`: which states forget, across a batch's runs. Every run of the batch files is run
//! again exactly and its forgetting events of one subtask (and layer) are explained as `cll
//! explain` explains them; the atlas counts, per state, the runs whose events name it, per
//! agent, how often it is in the smallest restoring set, the share of the drop it gives back
//! alone, its actions before and after, and under CLL what long-term memory did with it. The
//! states the subtask's evaluation visits and no event names are listed as never changed.

mod checks;
mod command;
pub(crate) use command::{AtlasOptions, atlas_command};
mod json;
pub(crate) use json::actions_named;
mod markdown;
pub(crate) use markdown::{counted, open_command, optional};
mod run;
mod svg;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use serde::Serialize;

pub(crate) use run::RunSource;
use run::Selection;
pub(crate) use svg::figure;

use crate::error::{Error, Result};
use crate::experiment::explain::At;
use crate::experiment::record::{self, Sourced};
use crate::lab::Lab;
use crate::memory::ActionMask;
use crate::scenario::{LearnerKind, MemoryKind, Profile, Registry};

/// Schema id of `cll atlas --format json`.
pub(crate) const ATLAS_SCHEMA: &str = "cll-atlas/1";

/// What `cll atlas` is asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Request {
    /// The subtask (its id); the first layer's subtask when `None`.
    pub subtask: Option<String>,
    /// Only events during this layer (1-based).
    pub layer: Option<usize>,
    /// The moment of each event explained.
    pub at: At,
    /// Worker threads (one per core when `None`).
    pub threads: Option<usize>,
    /// What a run may cost: the records and their scenarios are checked against them.
    pub limits: crate::limits::Limits,
}

/// The run in which a state mattered most: where restoring it alone gave back the largest share.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Strongest {
    #[serde(flatten)]
    pub source: RunSource,
    /// The event (1-based, among the run's) and the agent whose pair it was.
    pub event: usize,
    pub(crate) agent: String,
    pub(crate) restored_alone: f64,
}

/// One state some selected event names (as JSON: [`crate::experiment::explain::Printed`]).
#[derive(Clone, Debug, PartialEq)]
pub struct AtlasState {
    pub state: u16,
    pub state_label: String,
    /// Runs in which an event names the state (any agent).
    pub runs: u64,
    /// Per agent (by name), the runs in which an event names its pair in the state.
    pub(crate) agents: BTreeMap<String, u64>,
    /// Runs in which the state is in an event's smallest restoring set.
    pub(crate) in_restoring_set: u64,
    /// The mean, over every named pair (an event's agent), of the share of the drop restoring
    /// it alone gives back.
    pub(crate) mean_restored_alone: f64,
    /// Runs in which a named pair had this action mask (0: none) at the reference, and at the drop.
    pub(crate) before: BTreeMap<ActionMask, u64>,
    pub(crate) after: BTreeMap<ActionMask, u64>,
    /// CLL only (`null` under LL): runs in which a named pair's action before the drop was in
    /// long-term memory, was drawn from it after the drop, and was back at the run's end.
    pub(crate) in_ltm: Option<u64>,
    pub(crate) reintroduced: Option<u64>,
    pub(crate) recovered: Option<u64>,
    pub strongest: Strongest,
    /// The runs (indices into the atlas' `run_list`) in which an event names the state.
    pub(crate) in_runs: Vec<usize>,
    /// Per run of `in_runs`, the largest share restoring the state alone gave back.
    pub(crate) shares: Vec<f64>,
}

/// One run of the atlas: where it is, and the pairs its selected events name.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct RunSummary {
    #[serde(flatten)]
    pub(crate) source: RunSource,
    pub(crate) events: usize,
    /// Pairs named (an event's agent and state; a pair two events name counts twice).
    pub(crate) pairs: usize,
    /// CLL only: of those, the pairs whose lost action was in long-term memory, was drawn from
    /// it after the drop, and was back at the run's end.
    pub(crate) in_ltm: Option<usize>,
    pub(crate) reintroduced: Option<usize>,
    pub(crate) recovered: Option<usize>,
}

impl RunSummary {
    fn of(f: &run::RunFindings) -> Self {
        let fates: Vec<&run::LongTermFate> = f.named.iter().filter_map(|p| p.long_term.as_ref()).collect();
        let cll = f.cll;
        let counted = |test: fn(&run::LongTermFate) -> bool| cll.then(|| fates.iter().filter(|t| test(t)).count());
        Self {
            source: f.source.clone(),
            events: f.events,
            pairs: f.named.len(),
            in_ltm: counted(|t| t.in_ltm),
            reintroduced: counted(|t| t.reintroduced),
            recovered: counted(|t| t.recovered),
        }
    }
}

/// A state the subtask's evaluation visits and no selected event names.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct NeverChanged {
    pub(crate) state: u16,
    pub(crate) state_label: String,
    /// Runs in which the subtask's evaluation visits it.
    pub(crate) runs: u64,
}

/// What `cll atlas` finds; its JSON (schema `cll-atlas/1`) is [`crate::experiment::explain::Printed`].
#[derive(Clone, Debug, PartialEq)]
pub struct Atlas {
    pub(crate) schema: &'static str,
    pub(crate) version: &'static str,
    pub(crate) scenario: String,
    pub(crate) scenario_hash: String,
    pub(crate) learner: LearnerKind,
    pub(crate) memory: MemoryKind,
    pub(crate) profile: Profile,
    pub runs: usize,
    /// Selected events explained, over every run.
    pub(crate) events: usize,
    pub(crate) subtask: String,
    pub(crate) layer: Option<usize>,
    pub(crate) at: At,
    /// Every run, in the order of the files and their lines, with its seed and what its
    /// events named.
    pub(crate) run_list: Vec<RunSummary>,
    pub states: Vec<AtlasState>,
    pub(crate) never_changed: Vec<NeverChanged>,
}

/// Progress after each run: (runs done, runs, agent-steps so far, seconds).
pub type Progress<'a> = dyn FnMut(u64, u64, u64, f64) + 'a;

/// The records of a batch's runs ([`record::read_records`] reads them from its files) checked
/// (one condition, every record's scenario, opened on `registry`, the subtask and layer) and
/// ready to run: what a caller checks before it commits to the build (the lab, before it takes
/// the terminal).
pub fn prepare(registry: &Registry, records: &[Sourced], request: &Request) -> Result<Prepared> {
    let first = records.first().ok_or_else(|| Error::Usage("no records in the files given".into()))?;
    checks::same_condition(records)?;
    let scenarios = records
        .iter()
        .map(|s| record::scenario_of(registry, Path::new(&s.file), s.line, &s.record, &request.limits))
        .collect::<Result<Vec<_>>>()?;
    let probe =
        Lab::new(scenarios.first().cloned().ok_or_else(|| Error::Usage("no records in the files given".into()))?)?;
    let selection = checks::select(&probe, request.subtask.as_deref(), request.layer, request.at)?;
    let jobs: Vec<(usize, RunSource)> = records
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let source =
                RunSource { file: s.file.clone(), line: s.line, run: s.record.run, seed: s.record.provenance.run.seed };
            (i, source)
        })
        .collect();
    let p = &first.record.provenance;
    let heading = Heading {
        scenario: p.run.scenario.clone(),
        learner: p.run.learner,
        memory: p.run.memory,
        profile: p.run.profile,
        runs: records.len(),
        subtask: probe.snapshot().info.subtasks.get(selection.subtask).map_or("?", |s| s.id).to_string(),
        layer: selection.layer,
        at: selection.at,
        domain: probe.snapshot().info.clone(),
    };
    Ok(Prepared {
        scenarios,
        selection,
        jobs,
        heading,
        scenario_hash: p.run.scenario_hash.clone(),
        threads: request.threads,
        limits: request.limits,
        registry: registry.clone(),
    })
}

/// What an atlas is of, known before it is built.
#[derive(Clone, Debug, PartialEq)]
pub struct Heading {
    pub(crate) scenario: String,
    pub(crate) learner: LearnerKind,
    pub(crate) memory: MemoryKind,
    pub(crate) profile: Profile,
    pub(crate) runs: usize,
    pub(crate) subtask: String,
    pub(crate) layer: Option<usize>,
    pub(crate) at: At,
    /// The runs' domain, whose names print the atlas' action masks.
    pub(crate) domain: crate::domains::DomainInfo,
}

/// Records checked by [`prepare`], ready for [`Prepared::build`].
#[derive(Clone, Debug)]
pub struct Prepared {
    scenarios: Vec<crate::scenario::ValidScenario>,
    selection: Selection,
    jobs: Vec<(usize, RunSource)>,
    heading: Heading,
    scenario_hash: String,
    threads: Option<usize>,
    /// The limits the records were checked under (a run the lab opens is read under them).
    pub limits: crate::limits::Limits,
    /// The domains the records' scenarios were opened on (a run the lab opens is too).
    pub registry: Registry,
}

impl Prepared {
    pub fn heading(&self) -> &Heading {
        &self.heading
    }

    /// Runs every run again and gathers the atlas. `cancel` is looked at before each run: once
    /// set, no run starts and the build ends with an error saying so.
    pub fn build(&self, progress: &mut Progress<'_>, cancel: &AtomicBool) -> Result<Atlas> {
        let probe = Lab::new(
            self.scenarios.first().cloned().ok_or_else(|| Error::Usage("no records in the files given".into()))?,
        )?;
        let start = std::time::Instant::now();
        let total = self.jobs.len() as u64;
        progress(0, total, 0, 0.0);
        let (mut found, mut steps) = (Vec::with_capacity(self.jobs.len()), 0u64);
        let work = |(i, source): &(usize, RunSource)| -> Result<run::RunFindings> {
            if cancel.load(Ordering::Relaxed) {
                return Err(Error::Stopped("the atlas was stopped before its end".into()));
            }
            let scenario =
                self.scenarios.get(*i).cloned().ok_or_else(|| Error::Internal("a run without its scenario".into()))?;
            run::findings(Lab::new(scenario)?, source.clone(), &self.selection)
        };
        crate::experiment::in_order::run_in_order(&self.jobs, self.threads, work, |_, f| {
            steps += f.agent_steps;
            found.push(f);
            progress(found.len() as u64, total, steps, start.elapsed().as_secs_f64());
            Ok(())
        })?;
        let h = &self.heading;
        Ok(Atlas {
            schema: ATLAS_SCHEMA,
            version: env!("CARGO_PKG_VERSION"),
            scenario: h.scenario.clone(),
            scenario_hash: self.scenario_hash.clone(),
            learner: h.learner,
            memory: h.memory,
            profile: h.profile,
            runs: found.len(),
            events: found.iter().map(|f| f.events).sum(),
            subtask: h.subtask.clone(),
            layer: self.selection.layer,
            at: self.selection.at,
            states: states(&probe, &found),
            never_changed: never_changed(&probe, &found),
            run_list: found.iter().map(RunSummary::of).collect(),
        })
    }
}

/// Every state the runs' events name, most implicated first.
fn states(lab: &Lab, found: &[run::RunFindings]) -> Vec<AtlasState> {
    let info = lab.snapshot().info;
    let cll = lab.setup().memory() == MemoryKind::Cll;
    let named_states: BTreeSet<u16> = found.iter().flat_map(|f| f.named.iter().map(|p| p.state)).collect();
    let agent_name = |a: usize| info.agent_names.get(a).cloned().unwrap_or_else(|| a.to_string());
    let mut out: Vec<AtlasState> = named_states
        .into_iter()
        .filter_map(|state| {
            let mut s = AtlasState {
                state,
                state_label: crate::text::clean(&lab.state_label(crate::ids::StateId(state))),
                runs: 0,
                agents: BTreeMap::new(),
                in_restoring_set: 0,
                mean_restored_alone: 0.0,
                before: BTreeMap::new(),
                after: BTreeMap::new(),
                in_ltm: cll.then_some(0),
                reintroduced: cll.then_some(0),
                recovered: cll.then_some(0),
                strongest: Strongest {
                    source: found.first()?.source.clone(),
                    event: 0,
                    agent: String::new(),
                    restored_alone: f64::NEG_INFINITY,
                },
                in_runs: Vec::new(),
                shares: Vec::new(),
            };
            let (mut sum, mut count) = (0.0, 0u64);
            let mut strongest_in_set = false;
            for (i, f) in found.iter().enumerate() {
                let pairs: Vec<&run::NamedPair> = f.named.iter().filter(|p| p.state == state).collect();
                if pairs.is_empty() {
                    continue;
                }
                s.runs += 1;
                s.in_runs.push(i);
                let mut best = f64::NEG_INFINITY;
                count_once(&mut s.agents, pairs.iter().map(|p| agent_name(p.agent)).collect());
                count_once(&mut s.before, pairs.iter().map(|p| p.before).collect());
                count_once(&mut s.after, pairs.iter().map(|p| p.after).collect());
                s.in_restoring_set += u64::from(pairs.iter().any(|p| p.in_restoring_set));
                let any =
                    |test: fn(&run::LongTermFate) -> bool| pairs.iter().any(|p| p.long_term.as_ref().is_some_and(test));
                for (field, test) in [
                    (&mut s.in_ltm, (|t: &run::LongTermFate| t.in_ltm) as fn(&run::LongTermFate) -> bool),
                    (&mut s.reintroduced, |t| t.reintroduced),
                    (&mut s.recovered, |t| t.recovered),
                ] {
                    if let Some(n) = field.as_mut() {
                        *n += u64::from(any(test));
                    }
                }
                for p in &pairs {
                    sum += p.restored_alone;
                    count += 1;
                    best = best.max(p.restored_alone);
                    // The largest share; among equals, a pair of the smallest restoring set.
                    let held = (p.restored_alone, p.in_restoring_set);
                    if held.0 > s.strongest.restored_alone
                        || (held.0 == s.strongest.restored_alone && held.1 && !strongest_in_set)
                    {
                        strongest_in_set = held.1;
                        s.strongest = Strongest {
                            source: f.source.clone(),
                            event: p.event,
                            agent: agent_name(p.agent),
                            restored_alone: p.restored_alone,
                        };
                    }
                }
                s.shares.push(best);
            }
            s.mean_restored_alone = if count > 0 { sum / count as f64 } else { 0.0 };
            Some(s)
        })
        .collect();
    out.sort_by(|a, b| {
        b.runs
            .cmp(&a.runs)
            .then(b.in_restoring_set.cmp(&a.in_restoring_set))
            .then(b.mean_restored_alone.total_cmp(&a.mean_restored_alone))
            .then(a.state.cmp(&b.state))
    });
    out
}

/// One more run for each of `keys` (each counted once however often the run has it).
fn count_once<K: Ord>(counts: &mut BTreeMap<K, u64>, keys: BTreeSet<K>) {
    keys.into_iter().for_each(|k| *counts.entry(k).or_default() += 1);
}

/// The states the subtask's evaluation visits in some run that no selected event names,
/// visited in most runs first.
fn never_changed(lab: &Lab, found: &[run::RunFindings]) -> Vec<NeverChanged> {
    let named: BTreeSet<u16> = found.iter().flat_map(|f| f.named.iter().map(|p| p.state)).collect();
    let mut visited: BTreeMap<u16, u64> = BTreeMap::new();
    for f in found {
        for &s in f.visited.iter().filter(|s| !named.contains(s)) {
            *visited.entry(s).or_default() += 1;
        }
    }
    let mut out: Vec<NeverChanged> = visited
        .into_iter()
        .map(|(state, runs)| NeverChanged {
            state,
            state_label: crate::text::clean(&lab.state_label(crate::ids::StateId(state))),
            runs,
        })
        .collect();
    out.sort_by(|a, b| b.runs.cmp(&a.runs).then(a.state.cmp(&b.state)));
    out
}
