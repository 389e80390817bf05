//! The report's 95 % intervals, or what happened instead. A bootstrap of runs that do not vary
//! (every difference 0, every run at its ceiling), of one or two runs, gives an interval of
//! zero width or of no coverage: the report says why there is none rather than printing it. A
//! proportion of pairs at 0 or 1 gets its exact (Clopper–Pearson) interval.

pub(crate) use super::tables::NoInterval;
use super::tables::{Design, Interval};
use crate::metrics::stats::{self, BootstrapMethod};

/// Fewer runs (or pairs) than this give no bootstrap interval: the bootstrap distribution of
/// two values has three points, and its interval is their range, a 50 % interval of the median.
pub(crate) const MIN_RUNS: usize = 3;

/// How the exact interval of a proportion of pairs is named.
pub(crate) const CLOPPER_PEARSON: &str = "exact Clopper–Pearson interval over the pairs (every pair favours one side)";

/// How an interval was found, in the words JSON and CSV print.
pub(crate) fn method_words(method: BootstrapMethod, design: Design) -> &'static str {
    match (method, design) {
        (BootstrapMethod::Bca, Design::PairedOnRunSeed) => "BCa bootstrap resampling pairs",
        (BootstrapMethod::Bca, Design::Unpaired) => "BCa bootstrap resampling each condition on its own",
        (BootstrapMethod::Percentile, Design::PairedOnRunSeed) => "percentile bootstrap resampling pairs",
        (BootstrapMethod::Percentile, Design::Unpaired) => "percentile bootstrap resampling each condition on its own",
    }
}

/// A number in words: whole numbers without decimals, others to six significant places.
pub(crate) fn short(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        let digits = (5 - x.abs().log10().floor() as i32).clamp(0, 17) as usize;
        let text = format!("{x:.digits$}");
        if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
    }
}

/// Why a statistic has no interval (the report says so in its place).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub(crate) struct NoIntervalBecause(pub String);

impl From<&str> for NoIntervalBecause {
    fn from(why: &str) -> Self {
        Self(why.to_string())
    }
}

/// Keeps the interval, or files the reason under `field`.
pub(crate) fn keep(
    no_interval: &mut NoInterval,
    field: &'static str,
    r: Result<Interval, NoIntervalBecause>,
) -> Option<Interval> {
    r.map_err(|why| no_interval.insert(field, why.0)).ok()
}

fn all_equal(x: &[f64]) -> Option<f64> {
    let first = *x.first()?;
    x.iter().all(|&v| v == first).then_some(first)
}

/// Why one sample gives no interval before any bootstrap.
fn degenerate_one(x: &[f64]) -> Option<String> {
    if x.len() < MIN_RUNS {
        return Some(format!("n = {}: too few runs for an interval", x.len()));
    }
    all_equal(x).map(|v| format!("all {} runs score {}", x.len(), short(v)))
}

/// Why two samples give no interval before any bootstrap.
fn degenerate_two(design: Design, a: &[f64], b: &[f64]) -> Option<String> {
    match design {
        Design::PairedOnRunSeed => {
            if a.len() < MIN_RUNS {
                return Some(format!("n = {} pairs: too few for an interval", a.len()));
            }
            let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
            all_equal(&d).map(|v| format!("all {} differences are {}", d.len(), short(v)))
        }
        Design::Unpaired => {
            if a.len().min(b.len()) < MIN_RUNS {
                return Some(format!("n = {} and {}: too few runs for an interval", a.len(), b.len()));
            }
            match (all_equal(a), all_equal(b)) {
                (Some(x), Some(y)) => {
                    Some(format!("all {} runs of a score {} and all {} of b {}", a.len(), short(x), b.len(), short(y)))
                }
                _ => None,
            }
        }
    }
}

/// The bootstrap's bounds as an interval, or why there is none.
fn from_bounds(
    bounds: Option<(f64, f64)>,
    method: BootstrapMethod,
    design: Design,
) -> Result<Interval, NoIntervalBecause> {
    match bounds {
        None => Err(NoIntervalBecause(match method {
            BootstrapMethod::Bca => "no BCa interval: the statistic is undefined on some resample, or the observed value lies outside their distribution".into(),
            BootstrapMethod::Percentile => "no interval: the statistic is undefined on some resample".into(),
        })),
        Some((low, high)) if low == high => {
            Err(NoIntervalBecause(format!("every bootstrap resample gives {}: no spread to bound", short(low))))
        }
        Some((low, high)) => Ok(Interval { method: method_words(method, design), low, high }),
    }
}

/// The 95 % bootstrap interval of `statistic` of one condition's runs.
pub(crate) fn one_sample(
    method: BootstrapMethod,
    x: &[f64],
    statistic: impl Fn(&[f64]) -> f64,
) -> Result<Interval, NoIntervalBecause> {
    if let Some(why) = degenerate_one(x) {
        return Err(NoIntervalBecause(why));
    }
    from_bounds(stats::stratified_bootstrap_ci(&[x], |s| statistic(s[0]), method), method, Design::Unpaired)
}

/// The 95 % bootstrap interval of `statistic` of the values `a` and `b`: the pairs resampled
/// when paired (a and b then the pairs' values), each sample on its own otherwise.
pub(crate) fn two_sample(
    design: Design,
    method: BootstrapMethod,
    a: &[f64],
    b: &[f64],
    statistic: impl Fn(&[f64], &[f64]) -> f64,
) -> Result<Interval, NoIntervalBecause> {
    if let Some(why) = degenerate_two(design, a, b) {
        return Err(NoIntervalBecause(why));
    }
    let bounds = match design {
        Design::PairedOnRunSeed => stats::paired_bootstrap_ci_of(a, b, &statistic, method),
        Design::Unpaired => stats::stratified_bootstrap_ci(&[a, b], |s| statistic(s[0], s[1]), method),
    };
    from_bounds(bounds, method, design)
}

/// The interval of a win rate `value` (P(a > b) + ½ P(a = b)): at 0 or 1 over pairs, where every
/// pair favours one side, the exact binomial interval of that proportion; at 0 or 1 over all
/// pairs of runs, none (every run of one condition beats every run of the other); else the
/// bootstrap's.
pub(crate) fn win_rate(
    design: Design,
    method: BootstrapMethod,
    (a, b): (&[f64], &[f64]),
    value: f64,
    statistic: impl Fn(&[f64], &[f64]) -> f64,
) -> Result<Interval, NoIntervalBecause> {
    let at_bound = value == 0.0 || value == 1.0;
    match design {
        Design::PairedOnRunSeed if at_bound && !a.is_empty() => {
            let n = a.len() as u64;
            let k = if value == 1.0 { n } else { 0 };
            stats::clopper_pearson(k, n)
                .map(|(low, high)| Interval { method: CLOPPER_PEARSON, low, high })
                .ok_or_else(|| "no interval".into())
        }
        Design::Unpaired if at_bound && !a.is_empty() && !b.is_empty() => {
            let side = if value == 1.0 { "a beats every run of b" } else { "b beats every run of a" };
            Err(NoIntervalBecause(format!("every run of {side}: the bootstrap has no spread")))
        }
        _ => two_sample(design, method, a, b, statistic),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BCA: BootstrapMethod = BootstrapMethod::Bca;
    const PAIRED: Design = Design::PairedOnRunSeed;

    fn diff(a: &[f64], b: &[f64]) -> f64 {
        stats::mean(a) - stats::mean(b)
    }

    #[test]
    fn degenerate_samples_say_what_happened_instead_of_an_interval() {
        let x = [0.5; 30];
        assert_eq!(two_sample(PAIRED, BCA, &x, &x, diff), Err("all 30 differences are 0".into()));
        let y: Vec<f64> = x.iter().map(|v| v - 0.0124).collect();
        assert_eq!(two_sample(PAIRED, BCA, &x, &y, diff), Err("all 30 differences are 0.0124".into()));
        assert_eq!(two_sample(PAIRED, BCA, &[0.1], &[0.2], diff), Err("n = 1 pairs: too few for an interval".into()));
        assert_eq!(
            two_sample(PAIRED, BCA, &[0.1, 0.3], &[0.2, 0.1], diff),
            Err("n = 2 pairs: too few for an interval".into())
        );
        assert_eq!(
            two_sample(Design::Unpaired, BCA, &[0.1], &[0.2, 0.3, 0.4], diff),
            Err("n = 1 and 3: too few runs for an interval".into())
        );
        assert_eq!(
            two_sample(Design::Unpaired, BCA, &[16.0; 30], &[16.0; 30], diff),
            Err("all 30 runs of a score 16 and all 30 of b 16".into())
        );
        assert_eq!(one_sample(BCA, &[16.0; 30], stats::iqm), Err("all 30 runs score 16".into()));
        assert_eq!(one_sample(BCA, &[3.0, 4.0], stats::mean), Err("n = 2: too few runs for an interval".into()));
        // At the ceiling in 27 of 30 runs (mean 14.63, SD 4.17, as lotz-8 Q-learning CLL):
        // every resample's IQM is the ceiling.
        let mut at_ceiling = vec![16.0; 27];
        at_ceiling.extend([3.0, 2.0, 2.0]);
        assert_eq!(
            one_sample(BCA, &at_ceiling, stats::iqm),
            Err("every bootstrap resample gives 16: no spread to bound".into())
        );
        // A sample that varies has its interval.
        let i = one_sample(BCA, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], stats::mean).unwrap();
        assert!(i.low < 3.5 && 3.5 < i.high, "{i:?}");
    }

    #[test]
    fn a_proportion_of_pairs_at_its_bound_has_its_exact_interval() {
        let (a, b) = ([1.0; 30], [0.0; 30]);
        let rate = |a: &[f64], b: &[f64]| stats::probability_of_improvement_paired(a, b).unwrap_or(f64::NAN);
        let i = win_rate(PAIRED, BCA, (&a, &b), 1.0, rate).unwrap();
        assert_eq!((i.method, i.high), (CLOPPER_PEARSON, 1.0));
        assert!((i.low - 0.8842966917779722).abs() < 1e-9, "{i:?}");
        let i = win_rate(PAIRED, BCA, (&b, &a), 0.0, rate).unwrap();
        assert!(i.low == 0.0 && (i.high - 0.11570330822202785).abs() < 1e-9, "{i:?}");
        let all = win_rate(Design::Unpaired, BCA, (&a, &b), 1.0, stats::probability_of_improvement);
        assert_eq!(all, Err("every run of a beats every run of b: the bootstrap has no spread".into()));
        // Ties everywhere: 0.5, not a bound, and no spread.
        assert_eq!(win_rate(PAIRED, BCA, (&a, &a), 0.5, rate), Err("all 30 differences are 0".into()));
    }

    #[test]
    fn numbers_in_words_are_short() {
        assert_eq!(
            (short(16.0), short(0.0), short(-0.0124), short(0.30000000000000004)),
            ("16".into(), "0".into(), "-0.0124".into(), "0.3".into())
        );
        assert_eq!(short(1.8e-5), "0.000018");
    }
}
