//! Comparisons of two conditions on one measure. The design comes first: when every run of one
//! condition has the seed of the run at the same place in the other (common random numbers, as
//! `cll batch` gives runs of one base seed), the runs are compared pair by pair; otherwise as
//! independent samples. Each procedure's p-values are then Holm-adjusted over the report's
//! comparisons.

use serde::Serialize;

use super::tables::{Condition, ConditionReport, Design, Interval};
use crate::metrics::stats::{self, BootstrapMethod};

/// Paired on run seed exactly when both measures come from the same runs, in run order, with
/// one seed each, and those seeds are equal place by place.
pub fn design_of(a: &Sample, b: &Sample) -> Design {
    let whole = |s: &Sample| s.values.len() == s.seeds.len();
    if whole(a) && whole(b) && stats::paired_by_seed(a.seeds, b.seeds) {
        Design::PairedOnRunSeed
    } else {
        Design::Unpaired
    }
}

/// A measure's values of one condition, with its runs' seeds (in run order).
pub struct Sample<'a> {
    pub values: &'a [f64],
    pub seeds: &'a [u64],
}

/// The procedures a comparison may use, by the names the report prints.
pub const PAIRED_T: &str = "paired t";
pub const WILCOXON: &str = "Wilcoxon signed-rank";
pub const WELCH_T: &str = "Welch t";
pub const PAPER_Z: &str = "z-test as the paper computes it";

/// One test of a comparison: `p_holm` is its p-value adjusted over every comparison of the
/// report that made the same test.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedTest {
    pub test: &'static str,
    pub statistic: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub df: Option<f64>,
    pub p: f64,
    pub p_holm: f64,
    /// The test the report leads with: the paired t-test when paired, Welch's otherwise.
    pub headline: bool,
}

/// How an interval was found, in the words JSON and CSV print.
pub fn method_words(method: BootstrapMethod, design: Design) -> &'static str {
    match (method, design) {
        (BootstrapMethod::Bca, Design::PairedOnRunSeed) => "BCa bootstrap resampling pairs",
        (BootstrapMethod::Bca, Design::Unpaired) => "BCa bootstrap resampling each condition on its own",
        (BootstrapMethod::Percentile, Design::PairedOnRunSeed) => "percentile bootstrap resampling pairs",
        (BootstrapMethod::Percentile, Design::Unpaired) => "percentile bootstrap resampling each condition on its own",
    }
}

/// The 95 % bootstrap interval of `statistic` of the values `a` and `b`: the pairs resampled
/// when paired, each sample on its own otherwise.
pub fn bootstrap_interval(
    design: Design,
    method: BootstrapMethod,
    a: &[f64],
    b: &[f64],
    statistic: impl Fn(&[f64], &[f64]) -> f64,
) -> Option<Interval> {
    let bounds = match design {
        Design::PairedOnRunSeed => stats::paired_bootstrap_ci_of(a, b, &statistic, method),
        Design::Unpaired => stats::stratified_bootstrap_ci(&[a, b], |s| statistic(s[0], s[1]), method),
    };
    bounds.map(|(low, high)| Interval { method: method_words(method, design), low, high })
}

/// A test of condition `a` against condition `b` on one measure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub measure: String,
    pub a: Condition,
    pub b: Condition,
    pub design: Design,
    pub n_a: usize,
    pub n_b: usize,
    /// mean(a) − mean(b); when paired, also the mean of the differences.
    pub mean_difference: f64,
    pub mean_difference_95: Option<Interval>,
    /// P(a > b) + ½ P(a = b): over the pairs when paired, over all pairs of runs otherwise.
    pub probability_of_improvement: f64,
    pub probability_of_improvement_over: &'static str,
    pub probability_of_improvement_95: Option<Interval>,
    /// Pearson's r of the pairs, when paired: how much pairing removes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pair_correlation: Option<f64>,
    pub tests: Vec<NamedTest>,
}

impl Comparison {
    /// The test the report leads with.
    pub fn headline(&self) -> Option<&NamedTest> {
        self.tests.iter().find(|t| t.headline)
    }

    pub fn test(&self, name: &str) -> Option<&NamedTest> {
        self.tests.iter().find(|t| t.test == name)
    }
}

fn named(test: &'static str, headline: bool, result: Option<stats::TestResult>) -> Option<NamedTest> {
    result.map(|r| NamedTest { test, statistic: r.statistic, df: r.df, p: r.p, p_holm: r.p, headline })
}

/// A statistic of two samples.
type Statistic = fn(&[f64], &[f64]) -> f64;

/// Compares `x` (of `a`) with `y` (of `b`) by the design their seeds allow, with intervals by
/// `method`.
pub fn compare(
    measure: &str,
    (a, b): (&ConditionReport, &ConditionReport),
    x: Sample,
    y: Sample,
    method: BootstrapMethod,
) -> Comparison {
    let design = design_of(&x, &y);
    let (x, y) = (x.values, y.values);
    let paired = design == Design::PairedOnRunSeed;
    let mut tests = Vec::new();
    let difference = |a: &[f64], b: &[f64]| stats::mean(a) - stats::mean(b);
    let (improvement, over, correlation): (Statistic, _, _) = if paired {
        tests.extend(named(PAIRED_T, true, stats::paired_t_test(x, y)));
        tests.extend(named(WILCOXON, false, stats::wilcoxon_signed_rank(x, y)));
        // Beside the paired tests, what ignoring the pairing would give.
        tests.extend(named(WELCH_T, false, stats::welch_t_test(x, y)));
        (|a, b| stats::probability_of_improvement_paired(a, b).unwrap_or(f64::NAN), "pairs", stats::pearson_r(x, y))
    } else {
        tests.extend(named(WELCH_T, true, stats::welch_t_test(x, y)));
        (stats::probability_of_improvement, "all pairs of runs", None)
    };
    tests.extend(named(PAPER_Z, false, stats::z_test(x, y)));
    Comparison {
        measure: measure.to_string(),
        a: a.condition.clone(),
        b: b.condition.clone(),
        design,
        n_a: x.len(),
        n_b: y.len(),
        mean_difference: difference(x, y),
        mean_difference_95: bootstrap_interval(design, method, x, y, difference),
        probability_of_improvement: improvement(x, y),
        probability_of_improvement_over: over,
        probability_of_improvement_95: bootstrap_interval(design, method, x, y, improvement),
        pair_correlation: correlation,
        tests,
    }
}

/// How many tests a report made, and how their p-values were adjusted.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Multiplicity {
    pub comparisons: usize,
    pub tests: usize,
    pub adjustment: &'static str,
}

pub const HOLM_WORDS: &str = "Holm per test over the comparisons that made it";

/// Sets every test's `p_holm`: each test's p-values adjusted together over the comparisons.
pub fn adjust(comparisons: &mut [Comparison]) -> Multiplicity {
    for name in [PAIRED_T, WILCOXON, WELCH_T, PAPER_Z] {
        let places: Vec<(usize, usize)> = comparisons
            .iter()
            .enumerate()
            .flat_map(|(c, cmp)| cmp.tests.iter().position(|t| t.test == name).map(|t| (c, t)))
            .collect();
        let raw: Vec<f64> = places.iter().map(|&(c, t)| comparisons[c].tests[t].p).collect();
        for (&(c, t), adjusted) in places.iter().zip(stats::holm(&raw)) {
            comparisons[c].tests[t].p_holm = adjusted;
        }
    }
    Multiplicity {
        comparisons: comparisons.len(),
        tests: comparisons.iter().map(|c| c.tests.len()).sum(),
        adjustment: HOLM_WORDS,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test(name: &'static str, p: f64) -> NamedTest {
        NamedTest { test: name, statistic: 0.0, df: None, p, p_holm: p, headline: false }
    }

    #[test]
    fn paired_only_when_every_value_has_its_seed_and_the_seeds_match() {
        let (x, y) = ([0.1, 0.2, 0.3], [0.2, 0.1, 0.4]);
        let sample = |values: &'static [f64], seeds: &'static [u64]| Sample { values, seeds };
        let same = design_of(&Sample { values: &x, seeds: &[1, 2, 3] }, &Sample { values: &y, seeds: &[1, 2, 3] });
        assert_eq!(same, Design::PairedOnRunSeed);
        let one_differs =
            design_of(&Sample { values: &x, seeds: &[1, 2, 3] }, &Sample { values: &y, seeds: &[1, 2, 4] });
        assert_eq!(one_differs, Design::Unpaired);
        // A run without the measure leaves its seed out of the pairing: no pairs then.
        assert_eq!(design_of(&sample(&[0.1, 0.2], &[1, 2, 3]), &sample(&[0.1, 0.2], &[1, 2, 3])), Design::Unpaired);
        assert_eq!(design_of(&sample(&[], &[]), &sample(&[], &[])), Design::Unpaired);
    }

    // The same values as `holm_matches_statsmodels`: multipletests([0.01, 0.04, 0.03], 'holm')
    // → [0.03, 0.06, 0.06]; the z-tests of the same comparisons form their own family.
    #[test]
    fn each_test_is_adjusted_over_the_comparisons_that_made_it() {
        let mut comparisons: Vec<Comparison> = [0.01, 0.04, 0.03]
            .iter()
            .map(|&p| Comparison {
                measure: "final task".into(),
                a: Condition {
                    scenario: "s".into(),
                    learner: crate::scenario::LearnerKind::Ea,
                    memory: crate::scenario::MemoryKind::Cll,
                    profile: crate::scenario::Profile::Paper,
                    monolithic: false,
                    scenario_hash: "h".into(),
                    crate_version: "v".into(),
                    settings: Vec::new(),
                    distinguished_by: None,
                },
                b: Condition {
                    scenario: "s".into(),
                    learner: crate::scenario::LearnerKind::Ea,
                    memory: crate::scenario::MemoryKind::Ll,
                    profile: crate::scenario::Profile::Paper,
                    monolithic: false,
                    scenario_hash: "h".into(),
                    crate_version: "v".into(),
                    settings: Vec::new(),
                    distinguished_by: None,
                },
                design: Design::PairedOnRunSeed,
                n_a: 3,
                n_b: 3,
                mean_difference: 0.0,
                mean_difference_95: None,
                probability_of_improvement: 0.5,
                probability_of_improvement_over: "pairs",
                probability_of_improvement_95: None,
                pair_correlation: None,
                tests: vec![test(PAIRED_T, p), test(PAPER_Z, 0.5)],
            })
            .collect();
        let m = adjust(&mut comparisons);
        assert_eq!((m.comparisons, m.tests), (3, 6));
        let holm: Vec<f64> = comparisons.iter().map(|c| c.test(PAIRED_T).unwrap().p_holm).collect();
        for (got, want) in holm.iter().zip([0.03, 0.06, 0.06]) {
            assert!((got - want).abs() < 1e-12, "{holm:?}");
        }
        assert!(comparisons.iter().all(|c| c.test(PAPER_Z).unwrap().p_holm == 1.0));
        assert_eq!(comparisons[0].test(PAIRED_T).unwrap().p, 0.01, "raw p kept beside the adjusted");
    }
}
