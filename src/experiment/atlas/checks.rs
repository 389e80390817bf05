//! What an atlas is checked for before any run is run again: its records of one condition, and
//! the subtask and layer asked for.

use super::run::Selection;
use crate::error::{Error, Result};
use crate::experiment::explain::At;
use crate::experiment::record::Sourced;
use crate::lab::Lab;

/// Every record of one condition: the atlas counts runs of one scenario, learner, memory and
/// profile with the same choices.
pub(super) fn same_condition(records: &[Sourced]) -> Result<()> {
    let key = |s: &Sourced| {
        let p = &s.record.provenance;
        (p.run.scenario_hash.clone(), p.run.learner, p.run.memory, p.run.profile, p.overrides.clone().seed(None))
    };
    let Some(first) = records.first() else { return Ok(()) };
    let describe = |s: &Sourced| {
        let p = &s.record.provenance;
        format!("{} --learner {} --memory {} --profile {}", p.run.scenario, p.run.learner, p.run.memory, p.run.profile)
    };
    let Some(other) = records.iter().find(|s| key(s) != key(first)) else { return Ok(()) };
    // Names alike: the scenario file or the choices differ, which the hashes tell.
    let (a, b) = if describe(other) == describe(first) {
        let short = |s: &Sourced| s.record.provenance.run.scenario_hash.chars().take(12).collect::<String>();
        (format!("scenario hash {}…", short(other)), format!("scenario hash {}…", short(first)))
    } else {
        (describe(other), describe(first))
    };
    Err(Error::Usage(crate::text::clean(&format!(
        "{}:{}: run {} is of another condition ({a}) than {}:{} ({b}); an atlas is of one condition: give each its own",
        other.file, other.line, other.record.run, first.file, first.line
    ))))
}

/// The subtask (its id), layer (1-based) and moment asked for, checked against the run's
/// domain and layers.
pub(super) fn select(lab: &Lab, subtask: Option<&str>, layer: Option<usize>, at: At) -> Result<Selection> {
    let info = lab.snapshot().info;
    let setup = lab.setup();
    let subtask = match subtask {
        Some(id) => info.subtask(id).map(|s| s.index()).ok_or_else(|| {
            Error::Usage(format!(
                "--subtask: unknown subtask {:?}; allowed: {}",
                crate::text::clean(id),
                info.subtask_ids().join(", ")
            ))
        })?,
        None => setup.layers.first().map_or(0, |l| l.subtask.index()),
    };
    let layers = setup.layers.len();
    if let Some(layer) = layer.filter(|l| !(1..=layers).contains(l)) {
        return Err(Error::Usage(format!("--layer: no layer {layer}; the runs have layers 1 to {layers}")));
    }
    Ok(Selection { subtask, layer, at })
}
