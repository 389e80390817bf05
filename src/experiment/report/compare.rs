//! Comparisons of two conditions on one measure. The design comes first: runs that share their
//! seed (common random numbers, as `cll batch` gives runs of one base seed) are compared pair by
//! pair, on the seeds they share; runs that share none as independent samples. Each comparison
//! has standardised effect sizes beside its tests; its headline test is Holm-adjusted over its
//! family (`family.rs`).

use serde::Serialize;

use super::intervals::{self, NoInterval, keep};
use super::pairing::{Pairing, pair};
use super::tables::{Condition, ConditionReport, Design, Interval};
use crate::metrics::stats::{self, BootstrapMethod};

/// A measure's values of one condition, with its runs' seeds (in run order).
pub(crate) struct Sample<'a> {
    pub(crate) values: &'a [f64],
    pub(crate) seeds: &'a [u64],
}

/// How the runs of two samples are compared.
pub(crate) fn pairing_of(a: &Sample, b: &Sample) -> Pairing {
    pair(a.seeds, a.values.len(), b.seeds, b.values.len())
}

/// The procedures a comparison may use, by the names the report prints.
pub(crate) const PAIRED_T: &str = "paired t";
pub(crate) const WILCOXON: &str = "Wilcoxon signed-rank";
pub(crate) const WELCH_T: &str = "Welch t";
pub(crate) const PAPER_Z: &str = "z-test as the paper computes it";

/// The two estimands printed as "P(a > b)".
pub(crate) const PER_PAIR: &str = "P(a_i > b_i) + ½ P(a_i = b_i) over the pairs of one seed";
pub(crate) const ALL_RUN_PAIRS: &str =
    "P(a > b) + ½ P(a = b) over all n_a × n_b pairs of runs (rliable's probability of improvement)";

/// One test of a comparison. Only the headline test is adjusted (over its Holm family); the
/// others are unadjusted sensitivity checks, `p_holm` null.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedTest {
    pub(crate) test: &'static str,
    pub(crate) statistic: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) df: Option<f64>,
    pub(crate) p: f64,
    pub(crate) p_holm: Option<f64>,
    /// The test the report leads with: the paired t-test when paired, Welch's otherwise.
    pub(crate) headline: bool,
}

/// A standardised effect size with its 95 % bootstrap interval, resampled by the design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EffectSize {
    /// `d_z`, `d_av` (paired) or `hedges_g` (unpaired); docs/metrics.md.
    pub(crate) name: &'static str,
    pub(crate) value: Option<f64>,
    pub(crate) interval_95: Option<Interval>,
    /// Why there is no value or no interval.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) no_interval_because: Option<String>,
}

/// A test of condition `a` against condition `b` on one measure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub(crate) measure: String,
    pub(crate) a: Condition,
    pub(crate) b: Condition,
    pub(crate) design: Design,
    /// The design in words, with the runs pairing left out.
    pub(crate) design_words: String,
    /// Runs of each condition with the measure.
    pub(crate) n_a: usize,
    pub(crate) n_b: usize,
    /// Pairs compared (0 when unpaired); the paired statistics are over these.
    pub(crate) n_pairs: usize,
    /// mean(a) − mean(b) over the values compared (the pairs, when paired).
    pub(crate) mean_difference: f64,
    pub(crate) mean_difference_95: Option<Interval>,
    /// P(a > b) + ½ P(a = b) by `probability_of_improvement_estimand`.
    pub(crate) probability_of_improvement: f64,
    pub(crate) probability_of_improvement_over: &'static str,
    pub(crate) probability_of_improvement_estimand: &'static str,
    pub(crate) probability_of_improvement_95: Option<Interval>,
    /// Pearson's r of the pairs, when paired: how much pairing removes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) pair_correlation: Option<f64>,
    pub(crate) effect_sizes: Vec<EffectSize>,
    pub(crate) tests: Vec<NamedTest>,
    /// Why the headline test could not be made.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) no_test_because: Option<String>,
    /// The Holm family of the headline test (its scenario and learner) and its size.
    pub(crate) holm_family: String,
    pub(crate) holm_family_size: usize,
    /// The comparison of the family with the same values, counted once.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) identical_to: Option<String>,
    /// Why an interval is absent, by its field.
    #[serde(skip_serializing_if = "NoInterval::is_empty")]
    pub(crate) no_interval_because: NoInterval,
    /// The values compared (the pairs', when paired), to tell identical hypotheses.
    #[serde(skip)]
    pub(super) compared: (Vec<f64>, Vec<f64>),
}

impl Comparison {
    /// The test the report leads with.
    pub(crate) fn headline(&self) -> Option<&NamedTest> {
        self.tests.iter().find(|t| t.headline)
    }

    pub(crate) fn test(&self, name: &str) -> Option<&NamedTest> {
        self.tests.iter().find(|t| t.test == name)
    }

    /// `measure: a vs b`.
    pub(crate) fn title(&self) -> String {
        format!("{}: {} vs {}", self.measure, self.a.label(), self.b.label())
    }
}

fn named(test: &'static str, headline: bool, result: Option<stats::TestResult>) -> Option<NamedTest> {
    result.map(|r| NamedTest { test, statistic: r.statistic, df: r.df, p: r.p, p_holm: None, headline })
}

/// Why the headline test of `x` against `y` cannot be made.
fn no_test_because(design: Design, x: &[f64], y: &[f64]) -> String {
    let constant = |v: &[f64]| v.iter().all(|&e| e == v[0]);
    match design {
        Design::PairedOnRunSeed => {
            let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
            if d.len() < 2 {
                format!("n = {} pairs: no test", d.len())
            } else if constant(&d) {
                format!("all {} differences are {}: no spread to test against", d.len(), intervals::short(d[0]))
            } else {
                format!("the {} differences are constant within rounding: no spread to test against", d.len())
            }
        }
        Design::Unpaired if x.len() < 2 || y.len() < 2 => format!("n = {} and {}: no test", x.len(), y.len()),
        Design::Unpaired => "both conditions constant (within rounding): no spread to test against".into(),
    }
}

/// A statistic of two samples.
type Statistic = fn(&[f64], &[f64]) -> f64;

fn effect(
    name: &'static str,
    f: fn(&[f64], &[f64]) -> Option<f64>,
    ctx: (Design, BootstrapMethod),
    x: &[f64],
    y: &[f64],
) -> EffectSize {
    let (design, method) = ctx;
    let value = f(x, y);
    let interval = match value {
        None => Err("undefined: no spread (exactly or within rounding)".into()),
        Some(_) => intervals::two_sample(design, method, x, y, |a, b| f(a, b).unwrap_or(f64::NAN)),
    };
    let (interval_95, no_interval_because) = match interval {
        Ok(i) => (Some(i), None),
        Err(why) => (None, Some(why.0)),
    };
    EffectSize { name, value, interval_95, no_interval_because }
}

/// Compares `x` (of `a`) with `y` (of `b`) by the design their seeds allow, with intervals by
/// `method`.
pub(crate) fn compare(
    measure: &str,
    (a, b): (&ConditionReport, &ConditionReport),
    x: Sample,
    y: Sample,
    method: BootstrapMethod,
) -> Comparison {
    let pairing = pairing_of(&x, &y);
    let design = pairing.design;
    let (all_x, all_y) = (x.values, y.values);
    let (x, y) = match design {
        Design::PairedOnRunSeed => pairing.apply(all_x, all_y),
        Design::Unpaired => (all_x.to_vec(), all_y.to_vec()),
    };
    let paired = design == Design::PairedOnRunSeed;
    let mut tests = Vec::new();
    let difference = |a: &[f64], b: &[f64]| stats::mean(a) - stats::mean(b);
    let ctx = (design, method);
    let (improvement, over, estimand, correlation, effect_sizes): (Statistic, _, _, _, _) = if paired {
        tests.extend(named(PAIRED_T, true, stats::paired_t_test(&x, &y)));
        tests.extend(named(WILCOXON, false, stats::wilcoxon_signed_rank(&x, &y)));
        // Beside the paired tests, what ignoring the pairing would give (all runs).
        tests.extend(named(WELCH_T, false, stats::welch_t_test(all_x, all_y)));
        (
            |a, b| stats::probability_of_improvement_paired(a, b).unwrap_or(f64::NAN),
            "pairs",
            PER_PAIR,
            stats::pearson_r(&x, &y),
            vec![effect("d_z", stats::cohens_dz, ctx, &x, &y), effect("d_av", stats::cohens_dav, ctx, &x, &y)],
        )
    } else {
        tests.extend(named(WELCH_T, true, stats::welch_t_test(&x, &y)));
        (
            stats::probability_of_improvement,
            "all pairs of runs",
            ALL_RUN_PAIRS,
            None,
            vec![effect("hedges_g", stats::hedges_g, ctx, &x, &y)],
        )
    };
    tests.extend(named(PAPER_Z, false, stats::z_test(all_x, all_y)));
    let no_test = tests.iter().all(|t| !t.headline).then(|| no_test_because(design, &x, &y));
    let mut no_interval = NoInterval::new();
    let probability = improvement(&x, &y);
    let mean_difference_95 =
        keep(&mut no_interval, "mean_difference_95", intervals::two_sample(design, method, &x, &y, difference));
    let probability_of_improvement_95 = keep(
        &mut no_interval,
        "probability_of_improvement_95",
        intervals::win_rate(design, method, (&x, &y), probability, improvement),
    );
    Comparison {
        measure: measure.to_string(),
        a: a.condition.clone(),
        b: b.condition.clone(),
        design,
        design_words: pairing.words(),
        n_a: all_x.len(),
        n_b: all_y.len(),
        n_pairs: pairing.n_pairs(),
        mean_difference: difference(&x, &y),
        mean_difference_95,
        probability_of_improvement: probability,
        probability_of_improvement_over: over,
        probability_of_improvement_estimand: estimand,
        probability_of_improvement_95,
        pair_correlation: correlation,
        effect_sizes,
        tests,
        no_test_because: no_test,
        holm_family: String::new(),
        holm_family_size: 0,
        identical_to: None,
        no_interval_because: no_interval,
        compared: (x, y),
    }
}
