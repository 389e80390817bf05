//! `cll report`: batch files grouped by condition (scenario, learner, memory, profile) into the
//! paper's tables: layer-end scores, the final task with its tests, forgetting metrics, pair
//! changes, and transfer metrics of CLL against LL. The Markdown and CSV forms are written by
//! `markdown.rs` and `csv.rs`.

mod cells;
mod compare;
mod csv;
mod document;
mod family;
mod intervals;
mod markdown;
mod pairing;
mod references;
mod sweep;
mod sweep_markdown;
mod tables;
mod transfer;
mod worst;

pub use crate::experiment::record::{Sourced, read_records};
pub use compare::{Comparison, EffectSize, NamedTest};
pub use document::Report;
pub use family::{Family, Multiplicity};
pub use sweep::{AgainstReference, SweepAxis, SweepRow, SweepSection, number, path_of};
pub use tables::{
    Condition, ConditionReport, ContinualRow, Design, ForgettingRow, Interval, LayerForgetting, LayerRow, PairsRow,
    Summary,
};

use compare::{Sample, compare};
use references::References;
use tables::summary;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::averages;
use super::record::BatchRecord;
use crate::error::Result;
use crate::fsio::{self, Replace};
use crate::metrics::stats::{self, BootstrapMethod};
use crate::metrics::{CurveMean, ForgettingSummary, forgetting_series};
use crate::named::Named;
use crate::scenario::{MemoryKind, Registry};

fn condition_of(r: &BatchRecord) -> Condition {
    let p = &r.provenance;
    let mut condition = Condition::of_run(&p.run, &p.crate_version, r.outcome.layers.len() == 1);
    condition.settings = p.overrides.set.iter().map(ToString::to_string).collect();
    condition
}

/// The continual-learning metrics of `runs`, over runs.
fn continual_row(runs: &[&BatchRecord], subtasks: &[String]) -> ContinualRow {
    let of = |f: &dyn Fn(&BatchRecord) -> Option<f64>| -> Option<Summary> {
        let values: Vec<f64> = runs.iter().filter_map(|r| f(r)).collect();
        (!values.is_empty()).then(|| summary(&values))
    };
    ContinualRow {
        average_accuracy: summary(&runs.iter().map(|r| r.outcome.continual.average_accuracy).collect::<Vec<_>>()),
        bwt: of(&|r| r.outcome.continual.bwt),
        fwt: of(&|r| r.outcome.continual.fwt),
        average_forgetting: of(&|r| r.outcome.continual.average_forgetting),
        forgetting: subtasks
            .iter()
            .enumerate()
            .filter_map(|(l, id)| {
                of(&|r| r.outcome.continual.forgetting.get(l).copied().flatten()).map(|forgetting| LayerForgetting {
                    layer: l + 1,
                    subtask: id.clone(),
                    forgetting,
                })
            })
            .collect(),
    }
}

/// What tells each condition of `keys` from the other conditions of its name, where there are
/// others: the settings not every condition of the name has, when they alone tell it from the
/// others; else the scenario hash and crate version too. Each name's settings are counted once.
fn distinctions(keys: &[&Condition]) -> Vec<Option<String>> {
    let mut by_name: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (i, c) in keys.iter().enumerate() {
        by_name.entry(c.name()).or_default().push(i);
    }
    let mut out = vec![None; keys.len()];
    for members in by_name.values().filter(|m| m.len() > 1) {
        // How many conditions of the name have each setting.
        let mut holders: BTreeMap<&str, usize> = BTreeMap::new();
        for &i in members {
            let distinct: BTreeSet<&str> = keys[i].settings.iter().map(String::as_str).collect();
            for s in distinct {
                *holders.entry(s).or_default() += 1;
            }
        }
        let own: Vec<String> = members
            .iter()
            .map(|&i| {
                let words: Vec<&str> = keys[i]
                    .settings
                    .iter()
                    .map(String::as_str)
                    .filter(|s| holders.get(s).copied().unwrap_or(0) < members.len())
                    .collect();
                words.join(" ")
            })
            .collect();
        let mut told: BTreeMap<&str, usize> = BTreeMap::new();
        for words in &own {
            *told.entry(words.as_str()).or_default() += 1;
        }
        for (&i, words) in members.iter().zip(&own) {
            let alone = !words.is_empty() && told.get(words.as_str()).copied().unwrap_or(0) == 1;
            let c = keys[i];
            out[i] = Some(match (alone, words.is_empty()) {
                (true, _) => words.clone(),
                (false, true) => c.provenance_words(),
                (false, false) => format!("{words}, {}", c.provenance_words()),
            });
        }
    }
    out
}

fn condition_report(
    registry: &Registry,
    condition: Condition,
    sourced: &[&Sourced],
    method: BootstrapMethod,
) -> ConditionReport {
    let runs: Vec<&BatchRecord> = sourced.iter().map(|s| &s.record).collect();
    let first = runs[0];
    let first_layers = &first.outcome.layers;
    let layers = first_layers
        .iter()
        .enumerate()
        .map(|(l, layer)| {
            let mut scores = BTreeMap::new();
            for score in &layer.scores.0 {
                let id = &score.subtask;
                let values: Vec<f64> = runs.iter().filter_map(|r| r.outcome.layers.get(l)?.scores.get(id)).collect();
                scores.insert(id.clone(), summary(&values));
            }
            LayerRow { layer: l + 1, name: layer.name.clone(), scores }
        })
        .collect();
    let final_subtask = first_layers.last().map_or(String::new(), |l| l.subtask.clone());
    let (finals, final_seeds): (Vec<f64>, Vec<u64>) = runs
        .iter()
        .filter_map(|r| {
            r.outcome.layers.last().and_then(|l| l.scores.get(&final_subtask)).map(|v| (v, r.provenance.run.seed))
        })
        .unzip();
    // Run-averaged curves, over the episodes every run has; one run's curve decoded at a time.
    let ids: Vec<String> = first.curve.series.iter().map(|s| s.subtask.clone()).collect();
    let length = first.curve.episodes;
    let mut mean = CurveMean::default();
    let mut final_layer_runs = Vec::new();
    let mut same_length = true;
    for r in &runs {
        let Some(c) = r.curve.decode() else { continue };
        // Each run's final layer from its own start: a layer that halted early moves it.
        let layers = &r.outcome.layers;
        let own_start = layers.iter().rev().skip(1).map(|l| l.episodes).sum::<u64>() as usize;
        let own_subtask = layers.last().map(|l| l.subtask.as_str());
        let position = r.curve.series.iter().position(|s| Some(s.subtask.as_str()) == own_subtask);
        if let Some(curve) = position.and_then(|j| c.get(j)?.get(own_start..)) {
            final_layer_runs.push((r.provenance.run.seed, curve.to_vec()));
        }
        // A run of another length (a layer halted early) has no place in the run-averaged curve.
        if r.curve.episodes == length {
            mean.add(&c);
        } else {
            same_length = false;
        }
    }
    // One source for MFM-Even per run: each record's own, from its exact scores.
    let (mfm_per_run, mfm_seeds): (Vec<f64>, Vec<u64>) =
        runs.iter().map(|r| (r.outcome.forgetting.mfm_even.mean, r.provenance.run.seed)).unzip();
    let common_curve = length > 0 && mean.runs() == runs.len();
    let no_forgetting_curve_because = (!common_curve).then(|| {
        if same_length {
            "no run-averaged curve: a run's curve could not be read".to_string()
        } else {
            "no run-averaged curve: its runs' layers ran different numbers of episodes (a layer halted early)"
                .to_string()
        }
    });
    let curve_band = mean.half_width_95();
    let mean_curve: Vec<(String, Vec<f64>)> = ids.into_iter().zip(mean.mean()).collect();
    let mut changes = BTreeMap::new();
    for l in 1..first_layers.len() {
        let values: Vec<f64> = runs
            .iter()
            .filter_map(|r| {
                r.outcome.pairs.between.iter().find(|c| c.from + 1 == l && c.to == l).map(|c| c.total.changes as f64)
            })
            .collect();
        changes.insert(format!("L{l}->L{}", l + 1), summary(&values));
    }
    let of = |f: &dyn Fn(&BatchRecord) -> Option<f64>| -> Vec<f64> { runs.iter().filter_map(|r| f(r)).collect() };
    let repaired = of(&|r| r.outcome.pairs.repaired.map(|v| v as f64));
    let damaged = of(&|r| r.outcome.pairs.permanently_damaged.map(|v| v as f64));
    let layer_subtasks: Vec<String> = first_layers.iter().map(|l| l.subtask.clone()).collect();
    let mut no_interval_because = intervals::NoInterval::new();
    let final_iqm_95 =
        intervals::keep(&mut no_interval_because, "final_iqm_95", intervals::one_sample(method, &finals, stats::iqm));
    let mut report = ConditionReport {
        condition,
        runs: runs.len(),
        layers,
        final_scores: summary(&finals),
        final_iqm: stats::iqm(&finals),
        final_iqm_95,
        final_subtask,
        forgetting: None,
        no_forgetting_curve_because,
        mfm_even_per_run: summary(&mfm_per_run),
        no_interval_because,
        pairs: PairsRow {
            changes,
            reversions: summary(&of(&|r| Some(r.outcome.pairs.reversions.total as f64))),
            repaired: (!repaired.is_empty()).then(|| summary(&repaired)),
            permanently_damaged: (!damaged.is_empty()).then(|| summary(&damaged)),
            ltm_entries: summary(&of(&|r| Some(r.outcome.pairs.ltm_entries as f64))),
            ltm_draws: summary(&of(&|r| Some(r.outcome.ltm_draws as f64))),
        },
        continual: continual_row(&runs, &layer_subtasks),
        agent_steps: runs.iter().fold(0u64, |sum, r| sum.saturating_add(r.outcome.agent_steps)),
        forgot_most: worst::worst_runs(registry, sourced, &mfm_per_run),
        finals,
        final_seeds,
        mfm_per_run,
        mfm_seeds,
        mean_curve,
        curve_band,
        final_layer_runs,
        layer_lengths: first_layers.iter().map(|l| l.episodes).collect(),
        layer_subtasks,
    };
    if common_curve {
        report.forgetting = report.per_layer().map(|p| ForgettingRow {
            curve: ForgettingSummary::of(&forgetting_series(&p)),
            mfm_even_per_run: summary(&report.mfm_per_run),
        });
    }
    report
}

fn finals(c: &ConditionReport) -> Sample<'_> {
    Sample { values: &c.finals, seeds: &c.final_seeds }
}

fn mfm(c: &ConditionReport) -> Sample<'_> {
    Sample { values: &c.mfm_per_run, seeds: &c.mfm_seeds }
}

/// Notes printed with every report; docs/metrics.md defines each term with its formula and source.
const NOTES: [&str; 8] = [
    "Definitions of every metric, weighting, count and test: docs/metrics.md. runs_mean, runs_sd: mean and sample standard deviation (n − 1) over runs; a cell computed from fewer runs than its heading states gives its n, and a single run has no SD. curve_mean, curve_sd_over_episodes: a forgetting metric of the run-averaged curve and its population SD over episodes, a spread over episodes, not over runs.",
    "Design: two conditions are paired on run seed when their runs share seeds (batches of one base seed; a shard or fewer runs of one condition share some): the runs of the shared seeds are compared pair by pair, the others left out and said to be (n_pairs). They are then compared by the paired t-test (the headline test), the Wilcoxon signed-rank test, a BCa bootstrap interval of the mean difference resampling the pairs, the effect sizes d_z and d_av, and the win rate P(a_i > b_i) + ½ P(a_i = b_i) over the pairs of one seed, with Welch's t-test of all runs beside them to show what ignoring the pairing would give. Runs sharing no seed are unpaired: Welch's t-test (headline), a BCa bootstrap resampling each condition on its own, Hedges' g, and rliable's probability of improvement P(a > b) + ½ P(a = b) over all pairs of runs. The z-test is shown as the paper computes it (sample variances, normal p-value), never as the headline.",
    "Intervals are 95 % BCa bootstrap intervals (10,000 resamples, ChaCha8 seed 0x5EEDB007, so a report gives the same intervals every time). Where the runs do not vary (every difference the same, every run at one score), or there are fewer than 3 runs or pairs, no interval is printed and the cell says why; a win rate over pairs at 0 or 1 has its exact Clopper–Pearson interval. Holm p: the headline test only, adjusted over its family (one scenario and learner: the measures and conditions it compares; identical comparisons counted once), stated in the Tests section; the other tests are unadjusted sensitivity checks.",
    "Layer weightings of DFM and MFM: 'Even' weights each of the L layers' subtasks 1/L; '50' weights the final layer's subtask ½ and the others (1 − ½)/(L − 1). They are weights, not episode intervals.",
    "Transfer (CLL against LL, same scenario, learner and profile; final layer's subtask, each run's final layer from its own start, every run, paired on shared seeds as the comparisons; a final layer that halted before the longest holds its last score to the end): jumpstart = first-episode difference; asymptotic = difference of the means of the last 10 % of episodes; transfer ratio = (area_CLL − area_LL) / area_LL (Taylor & Stone 2009). Each but the transfer regret has a 95 % BCa interval over runs, resampled by the comparisons' design.",
    "'Transfer regret' and 'calibrated transfer ratio' have no published definition; these are ours: transfer regret = the mean over the final layer's episodes of max(0, P_LL − P_CLL); calibrated transfer ratio = (area_CLL − area_LL) / (max × episodes − area_LL), the part of the possible improvement CLL realises.",
    "Monolithic baselines (labelled mono) are conditions with one layer training the same final subtask (e.g. uav-mono) and the same learner and profile.",
    "Forgetting events (Runs that forgot most, the lab, cll explain): a subtask trained by an earlier layer and not by the current one whose recorded score stays more than 10 % of its range below its reference for 5 episodes in a row (or is below it at the layer's last episode); the reference is its score at the previous layer's end, raised by any higher score since; one event per drop: a subtask is watched again only after 5 episodes back at the reference. A drop's size is reference minus its lowest score.",
];

/// The third note when the intervals are percentile ones.
const PERCENTILE_NOTE: &str = "Intervals are 95 % percentile bootstrap intervals, as asked (--bootstrap percentile; BCa, the default, corrects them for bias and skew) (10,000 resamples, ChaCha8 seed 0x5EEDB007, so a report gives the same intervals every time). Where the runs do not vary (every difference the same, every run at one score), or there are fewer than 3 runs or pairs, no interval is printed and the cell says why; a win rate over pairs at 0 or 1 has its exact Clopper–Pearson interval. Holm p: the headline test only, adjusted over its family (one scenario and learner: the measures and conditions it compares; identical comparisons counted once), stated in the Tests section; the other tests are unadjusted sensitivity checks.";

/// Builds the report of all records, with BCa intervals, their scenarios (which a worst run's
/// line reopens) on the built-in domains.
pub fn build(sourced: &[Sourced]) -> Report {
    build_with(&Registry::builtin(), sourced, BootstrapMethod::Bca)
}

/// Builds the report of all records, with bootstrap intervals by `method`, their scenarios on
/// `registry`'s domains.
pub fn build_with(registry: &Registry, sourced: &[Sourced], method: BootstrapMethod) -> Report {
    let mut groups: BTreeMap<Condition, Vec<&Sourced>> = BTreeMap::new();
    for s in sourced {
        groups.entry(condition_of(&s.record)).or_default().push(s);
    }
    // Other conditions of the same name differ in their settings, scenario hash or crate
    // version.
    let distinguished = distinctions(&groups.keys().collect::<Vec<_>>());
    // Each condition's report, and the maximum score of its final subtask in its first record.
    let (conditions, maxes): (Vec<ConditionReport>, Vec<f64>) = groups
        .into_iter()
        .zip(distinguished)
        .map(|((mut c, mut runs), distinguished_by)| {
            c.distinguished_by = distinguished_by;
            let first = runs.first().map(|s| &s.record);
            runs.sort_by_key(|s| s.record.run);
            let report = condition_report(registry, c, &runs, method);
            let max = first
                .and_then(|r| r.curve.series.iter().find(|s| s.subtask == report.final_subtask).map(|s| s.max))
                .unwrap_or(1.0);
            (report, max)
        })
        .unzip();
    let mut comparisons = Vec::new();
    let mut transfers = Vec::new();
    // CLL against every LL condition of its scenario, learner, profile and version (their
    // scenario hashes differ by the memory kind itself).
    let references = References::of(&conditions);
    for (cll, max) in
        conditions.iter().zip(&maxes).filter(|(c, _)| c.condition.memory == MemoryKind::Cll && !c.condition.monolithic)
    {
        for ll in references.of_cll(&cll.condition).iter().filter_map(|&i| conditions.get(i)) {
            comparisons.push(compare("final task", (cll, ll), finals(cll), finals(ll), method));
            comparisons.push(compare("MFM-Even per run", (cll, ll), mfm(cll), mfm(ll), method));
            transfers.extend(transfer::transfer(cll, ll, *max, method));
        }
    }
    // Every LL condition against the monolithic ones of its final subtask, learner, profile and
    // version.
    let mono_key = |c: &ConditionReport| {
        (
            c.final_subtask.clone(),
            c.condition.learner.name(),
            c.condition.profile.name(),
            c.condition.crate_version.clone(),
        )
    };
    let mut monos: BTreeMap<_, Vec<&ConditionReport>> = BTreeMap::new();
    for m in conditions.iter().filter(|m| m.layers.len() == 1) {
        monos.entry(mono_key(m)).or_default().push(m);
    }
    for ll in conditions.iter().filter(|c| c.layers.len() > 1 && c.condition.memory == MemoryKind::Ll) {
        for mono in monos.get(&mono_key(ll)).map_or(&[][..], Vec::as_slice) {
            comparisons.push(compare("final task", (ll, mono), finals(ll), finals(mono), method));
        }
    }
    let multiplicity = family::adjust(&mut comparisons);
    let sweep = sweep::section(&conditions, &comparisons, method);
    // Conditions of one name in the order of their settings (a sweep's grid order).
    let axes = sweep.as_ref().map(|s| s.axes.clone()).unwrap_or_default();
    let positions = sweep::Positions::of(&axes);
    let mut conditions = conditions;
    conditions.sort_by_cached_key(|c| (c.condition.name(), positions.at(&c.condition)));
    Report {
        sweep,
        conditions,
        comparisons,
        multiplicity,
        transfer: transfers,
        notes: NOTES
            .iter()
            .enumerate()
            .map(|(k, n)| if k == 2 && method == BootstrapMethod::Percentile { PERCENTILE_NOTE } else { n })
            .map(|n| n.to_string())
            .collect(),
    }
}

impl Report {
    /// Writes `curves_<condition>.csv` into `dir` for every condition: the run-averaged score of
    /// every layer's subtask per episode, one column per layer. Returns the files written.
    pub(crate) fn write_curves(&self, dir: &Path, replace: Replace, inputs: &[&Path]) -> Result<Vec<String>> {
        fsio::make_dir(dir)?;
        let path = |c: &ConditionReport| dir.join(format!("curves_{}.csv", c.condition.slug()));
        let with_curves: Vec<&ConditionReport> =
            self.conditions.iter().filter(|c| c.layer_curves().is_some()).collect();
        let planned: Vec<_> = with_curves.iter().map(|c| path(c)).collect();
        fsio::can_write_all(&planned, replace)?;
        fsio::not_an_input(&planned.iter().map(|p| p.as_path()).collect::<Vec<_>>(), inputs)?;
        let mut written = Vec::new();
        for c in with_curves {
            let Some(columns) = c.layer_curves() else { continue };
            let names: Vec<String> =
                c.layer_subtasks.iter().enumerate().map(|(l, id)| format!("L{}_{id}", l + 1)).collect();
            averages::write(&path(c), ("episode", 1), &names, &columns, replace)?;
            written.push(path(c).display().to_string());
        }
        Ok(written)
    }
}
