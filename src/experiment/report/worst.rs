//! The runs of a condition that forgot most, with the command that opens each in the lab at
//! its event, explained at the moment the line reports (`--at lowest`): the largest drop of a learned subtask (a forgetting event, from its reference to
//! its lowest score, as a fraction of the subtask's range) and the lowest MFM-Even per run.

use super::tables::WorstRun;
use crate::engine::ScoreCurve;
use crate::experiment::record::Sourced;
use crate::metrics::events::{EventFinder, RULE, Schedule};

/// How many runs of each kind a condition lists.
const LISTED: usize = 3;

/// A run's largest drop: its event's 1-based index, words, and size as a fraction of range.
fn largest_drop(s: &Sourced) -> Option<(usize, String, f64)> {
    let r = &s.record;
    let decoded = r.curve.decode()?;
    let ids: Vec<&str> = r.curve.series.iter().map(|e| e.subtask.as_str()).collect();
    let maxes: Vec<f64> = r.curve.series.iter().map(|e| e.max).collect();
    let mut curve = ScoreCurve::new(decoded.len());
    for row in 0..r.curve.episodes {
        let values: Vec<f64> = decoded.iter().map(|series| series.get(row).copied().unwrap_or(0.0)).collect();
        curve.push(&values);
    }
    let layers = &r.outcome.layers;
    let layer_subtasks: Option<Vec<usize>> =
        layers.iter().map(|l| ids.iter().position(|id| *id == l.subtask)).collect();
    let layer_ends: Vec<u64> = layers
        .iter()
        .scan(0, |end, l| {
            *end += l.episodes;
            Some(*end)
        })
        .collect();
    let explored = explored_ends(s);
    let schedule =
        Schedule { layer_subtasks: &layer_subtasks?, layer_ends: &layer_ends, maxes: &maxes, explored_ends: &explored };
    let events = EventFinder::all(&curve, schedule, RULE);
    events
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let max = maxes.get(e.subtask).copied().filter(|m| *m > 0.0).unwrap_or(1.0);
            let size = (e.reference.score - e.lowest.score) / max;
            // As the lab and `cll explain` tell an event: its onset and its lowest point.
            let words = format!(
                "{} {:.2} → {:.2}, from ep {}, lowest ep {} (L{})",
                ids.get(e.subtask).unwrap_or(&"?"),
                e.reference.score,
                e.lowest.score,
                e.drop.episode,
                e.lowest.episode,
                e.layer + 1
            );
            (i + 1, words, size)
        })
        .max_by(|a, b| a.2.total_cmp(&b.2))
}

/// Per layer of a run whose learner explores in training (Q-learning): it halted before its budget, so its last row scored its
/// subtask by an exploring training episode (as [`crate::lab::Lab::update_events`] tells them
/// apart, so that the report's events are the lab's and its links open the event they name).
/// A record holds the episodes each layer ran, not its budget: that is the scenario's, opened
/// as `cll tui --from` opens it. Empty (every layer-end score a reference) where it cannot be
/// opened or has changed since.
fn explored_ends(s: &Sourced) -> Vec<bool> {
    let p = &s.record.provenance;
    if !p.run.learner.explores_in_training() {
        return Vec::new();
    }
    let overrides =
        p.overrides.clone().seed(p.run.seed).learner(p.run.learner).memory(p.run.memory).profile(p.run.profile);
    let source = crate::experiment::record::scenario_near(&p.run.scenario, std::path::Path::new(&s.file));
    let Ok(scenario) = crate::scenario::open(&source, &overrides) else { return Vec::new() };
    if scenario.hash() != p.run.scenario_hash {
        return Vec::new();
    }
    let budgets = &scenario.scenario().layers;
    s.record.outcome.layers.iter().zip(budgets).map(|(ran, layer)| ran.episodes < layer.episodes).collect()
}

/// The runs of one condition (with their MFM-Even per run, in the same order) that forgot most:
/// by the largest drop, ties broken by the lower MFM-Even per run, then the run index, and said
/// to be ties; then by the lowest MFM-Even per run.
pub(crate) fn worst_runs(runs: &[&Sourced], mfm_per_run: &[f64]) -> Vec<WorstRun> {
    let open = |s: &Sourced| format!("cll tui --from {} --run {}", s.file, s.record.run);
    let mfm = |i: usize| mfm_per_run.get(i).copied().unwrap_or(f64::NAN);
    let mut drops: Vec<(&Sourced, usize, String, f64, f64)> = runs
        .iter()
        .enumerate()
        .filter_map(|(i, s)| largest_drop(s).map(|(k, words, size)| (*s, k, words, size, mfm(i))))
        .collect();
    drops.sort_by(|a, b| b.3.total_cmp(&a.3).then(a.4.total_cmp(&b.4)).then(a.0.record.run.cmp(&b.0.record.run)));
    // How many runs share each listed size: the printed percentage, as it reads.
    let percent = |size: f64| format!("{:.0}", size * 100.0);
    let tied = |size: f64| drops.iter().filter(|d| percent(d.3) == percent(size)).count();
    let mut out: Vec<WorstRun> = drops
        .iter()
        .take(LISTED)
        .map(|(s, k, words, size, mfm)| {
            let ties = tied(*size);
            let tie = if ties > 1 {
                format!(", a tie of {ties} runs at that size, ranked by MFM-Even per run {mfm:.4}")
            } else {
                String::new()
            };
            WorstRun {
                file: s.file.clone(),
                run: s.record.run,
                seed: s.record.provenance.run.seed,
                why: format!("largest drop: {words} ({} % of range{tie})", percent(*size)),
                // The size is the lowest point's: the link opens the event explained there.
                command: format!("{} --event {k} --at lowest", open(s)),
            }
        })
        .collect();
    let mut by_mfm: Vec<(&Sourced, f64)> = runs.iter().copied().zip(mfm_per_run.iter().copied()).collect();
    by_mfm.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.record.run.cmp(&b.0.record.run)));
    out.extend(by_mfm.into_iter().take(LISTED).map(|(s, mfm)| WorstRun {
        file: s.file.clone(),
        run: s.record.run,
        seed: s.record.provenance.run.seed,
        why: format!("lowest MFM-Even per run: {mfm:.4}"),
        command: open(s),
    }));
    out
}
