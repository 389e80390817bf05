//! The sweep table of a report: when its conditions differ in the fields their runs set by path
//! (the points of a `cll sweep`, or batches run with other `--set` values), one row per
//! condition labelled by those settings, with the report's statistics — the final task and
//! MFM-Even per run with 95 % bootstrap intervals, every subtask at the end, the
//! continual-learning metrics, long-term-memory draws, and each CLL point against its LL
//! reference by the report's comparisons (paired on run seed where the seeds are shared).

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use super::compare::Comparison;
use super::intervals::{self, NoInterval, keep};
use super::tables::{Condition, ConditionReport, ContinualRow, Design, Interval, Summary};
use crate::metrics::stats::{self, BootstrapMethod};
use crate::scenario::MemoryKind;

/// A field the conditions set to more than one value.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepAxis {
    pub(crate) path: String,
    /// In the table's order: numerically when every value is a number.
    pub(crate) values: Vec<String>,
    pub(crate) numeric: bool,
}

/// A condition against its LL reference on one measure (from the report's comparisons).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AgainstReference {
    pub(crate) design: Design,
    /// Pairs compared (0 when unpaired).
    pub(crate) n_pairs: usize,
    /// mean(this) − mean(LL).
    pub(crate) mean_difference: f64,
    pub(crate) mean_difference_95: Option<Interval>,
    /// The headline test: the paired t-test when paired, Welch's otherwise; none when it
    /// cannot be computed (every difference the same, as when both conditions give equal runs).
    pub(crate) test: Option<&'static str>,
    pub(crate) p: Option<f64>,
    pub(crate) p_holm: Option<f64>,
    /// Why the headline test or the interval is absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) no_test_because: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) no_interval_because: Option<String>,
}

/// One condition of the sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRow {
    pub(crate) condition: Condition,
    /// `path=value` of every axis this condition sets, in the axes' order.
    pub(crate) settings: Vec<String>,
    pub(crate) runs: usize,
    pub(crate) final_subtask: String,
    pub(crate) final_scores: Summary,
    /// 95 % bootstrap interval of the mean over runs.
    pub(crate) final_mean_95: Option<Interval>,
    pub(crate) mfm_even_per_run: Summary,
    pub(crate) mfm_even_mean_95: Option<Interval>,
    /// Every subtask at the end of the run, in training order.
    pub(crate) at_end: Vec<(String, Summary)>,
    pub(crate) continual: ContinualRow,
    pub(crate) ltm_draws: Summary,
    /// The LL condition it is compared with (CLL conditions only), and the comparisons.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) reference: Option<Condition>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) final_against_reference: Option<AgainstReference>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) mfm_even_against_reference: Option<AgainstReference>,
    /// Why an interval is absent, by its field.
    #[serde(skip_serializing_if = "NoInterval::is_empty")]
    pub(crate) no_interval_because: NoInterval,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepSection {
    pub(crate) axes: Vec<SweepAxis>,
    pub(crate) rows: Vec<SweepRow>,
}

/// The path of a `path=value` setting.
pub fn path_of(setting: &str) -> &str {
    setting.split_once('=').map_or(setting, |(p, _)| p)
}

fn value_of<'a>(c: &'a Condition, path: &str) -> Option<&'a str> {
    c.settings.iter().find(|s| path_of(s) == path).and_then(|s| s.split_once('=')).map(|(_, v)| v)
}

/// A setting's value as a number, for ordering and plotting.
pub fn number(value: &str) -> Option<f64> {
    value.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// The fields set to more than one value over `conditions`, in the order they are first met in
/// the conditions' settings (a sweep's grid order).
pub(crate) fn axes(conditions: &[&Condition]) -> Vec<SweepAxis> {
    let mut paths: Vec<&str> = Vec::new();
    let mut met: BTreeSet<&str> = BTreeSet::new();
    // Each path's values in the order first met.
    let mut values: BTreeMap<&str, (Vec<&str>, BTreeSet<&str>)> = BTreeMap::new();
    for c in conditions {
        for s in &c.settings {
            let path = path_of(s);
            if met.insert(path) {
                paths.push(path);
            }
        }
        for s in &c.settings {
            let path = path_of(s);
            if let Some(v) = value_of(c, path) {
                let (order, seen) = values.entry(path).or_default();
                if seen.insert(v) {
                    order.push(v);
                }
            }
        }
    }
    paths
        .into_iter()
        .filter_map(|path| {
            let mut values: Vec<String> =
                values.get(path).map_or(Vec::new(), |(order, _)| order.iter().map(|v| v.to_string()).collect());
            let numeric = values.iter().all(|v| number(v).is_some());
            if numeric {
                values.sort_by(|a, b| number(a).unwrap_or(0.0).total_cmp(&number(b).unwrap_or(0.0)));
            }
            (values.len() > 1).then(|| SweepAxis { path: path.to_string(), values, numeric })
        })
        .collect()
}

/// Each axis' values indexed, to place many conditions on the axes.
pub(super) struct Positions<'a> {
    axes: Vec<(&'a str, BTreeMap<&'a str, usize>, usize)>,
}

impl<'a> Positions<'a> {
    pub(super) fn of(axes: &'a [SweepAxis]) -> Self {
        let axes = axes
            .iter()
            .map(|a| {
                let mut at = BTreeMap::new();
                for (k, v) in a.values.iter().enumerate() {
                    at.entry(v.as_str()).or_insert(k);
                }
                (a.path.as_str(), at, a.values.len())
            })
            .collect();
        Positions { axes }
    }

    /// Where a condition stands on each axis (a condition without the setting comes last).
    pub(super) fn at(&self, c: &Condition) -> Vec<usize> {
        self.axes
            .iter()
            .map(|(path, at, len)| value_of(c, path).and_then(|v| at.get(v).copied()).unwrap_or(*len))
            .collect()
    }
}

fn against(c: Option<&Comparison>) -> Option<AgainstReference> {
    let c = c?;
    let headline = c.headline();
    Some(AgainstReference {
        design: c.design,
        n_pairs: c.n_pairs,
        mean_difference: c.mean_difference,
        mean_difference_95: c.mean_difference_95.clone(),
        test: headline.map(|t| t.test),
        p: headline.map(|t| t.p),
        p_holm: headline.and_then(|t| t.p_holm),
        no_test_because: c.no_test_because.clone(),
        no_interval_because: c.no_interval_because.get("mean_difference_95").cloned(),
    })
}

fn mean_interval(values: &[f64], method: BootstrapMethod) -> Result<Interval, intervals::NoIntervalBecause> {
    intervals::one_sample(method, values, stats::mean)
}

/// The sweep table of a report's conditions, if they differ in any setting.
pub(crate) fn section(
    conditions: &[ConditionReport],
    comparisons: &[Comparison],
    method: BootstrapMethod,
) -> Option<SweepSection> {
    let all: Vec<&Condition> = conditions.iter().map(|c| &c.condition).collect();
    let axes = axes(&all);
    if axes.is_empty() {
        return None;
    }
    let positions = Positions::of(&axes);
    let mut order: Vec<&ConditionReport> = conditions.iter().collect();
    order.sort_by_cached_key(|c| positions.at(&c.condition));
    // The first comparison of each measure and condition with an LL condition.
    let mut against_ll: BTreeMap<(&str, &Condition), &Comparison> = BTreeMap::new();
    for t in comparisons.iter().filter(|t| t.b.memory == MemoryKind::Ll && !t.b.monolithic) {
        against_ll.entry((t.measure.as_ref(), &t.a)).or_insert(t);
    }
    let rows = order
        .into_iter()
        .map(|c| {
            let find = |measure: &str| against_ll.get(&(measure, &c.condition)).copied();
            let last = c.layers.last();
            let at_end = c
                .score_ids()
                .into_iter()
                .filter_map(|id| last.and_then(|l| l.scores.get(&id)).map(|s| (id, *s)))
                .collect();
            let mut no_interval = NoInterval::new();
            let final_mean_95 = keep(&mut no_interval, "final_mean_95", mean_interval(&c.finals, method));
            let mfm_even_mean_95 = keep(&mut no_interval, "mfm_even_mean_95", mean_interval(&c.mfm_per_run, method));
            SweepRow {
                condition: c.condition.clone(),
                settings: axes
                    .iter()
                    .filter_map(|a| value_of(&c.condition, &a.path).map(|v| format!("{}={v}", a.path)))
                    .collect(),
                runs: c.runs,
                final_subtask: c.final_subtask.clone(),
                final_scores: c.final_scores,
                final_mean_95,
                mfm_even_per_run: c.mfm_even_per_run,
                mfm_even_mean_95,
                at_end,
                continual: c.continual.clone(),
                ltm_draws: c.pairs.ltm_draws,
                reference: find("final task").map(|t| t.b.clone()),
                final_against_reference: against(find("final task")),
                mfm_even_against_reference: against(find("MFM-Even per run")),
                no_interval_because: no_interval,
            }
        })
        .collect();
    Some(SweepSection { axes, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn condition(settings: &[&str]) -> Condition {
        Condition {
            scenario: "s".into(),
            learner: crate::scenario::LearnerKind::Ea,
            memory: MemoryKind::Cll,
            profile: crate::scenario::Profile::Paper,
            monolithic: false,
            scenario_hash: settings.join(" "),
            crate_version: "v".into(),
            settings: settings.iter().map(|s| s.to_string()).collect(),
            distinguished_by: None,
        }
    }

    #[test]
    fn axes_are_the_fields_set_to_more_than_one_value_numbers_in_numeric_order() {
        let cs = [
            condition(&["ltm_probability=1", "learner=ea", "ea.mutation_rate=0.3"]),
            condition(&["ltm_probability=0.25", "learner=q", "ea.mutation_rate=0.3"]),
            condition(&["ltm_probability=10", "learner=ea", "ea.mutation_rate=0.3"]),
            condition(&[]),
        ];
        let refs: Vec<&Condition> = cs.iter().collect();
        let axes = axes(&refs);
        assert_eq!(axes.len(), 2, "{axes:?}");
        assert_eq!((axes[0].path.as_str(), axes[0].numeric), ("ltm_probability", true));
        assert_eq!(axes[0].values, ["0.25", "1", "10"]);
        assert_eq!((axes[1].path.as_str(), axes[1].numeric), ("learner", false));
        assert_eq!(axes[1].values, ["ea", "q"]);
        let positions = Positions::of(&axes);
        assert_eq!(positions.at(&cs[0]), [1, 0]);
        assert_eq!(positions.at(&cs[3]), [3, 2], "a condition without the settings comes last");
    }
}
