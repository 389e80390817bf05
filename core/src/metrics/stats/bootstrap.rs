//! Seeded bootstrap confidence intervals of a statistic given as a closure: stratified (each
//! independent sample resampled on its own, as rliable does) or paired (the pairs resampled), by
//! percentile or BCa. Every interval is 95 %, from [`BOOTSTRAP_RESAMPLES`] resamples of one
//! [`Rng`] seeded with [`BOOTSTRAP_SEED`], so a report gives the same interval every time.

use statrs::distribution::{ContinuousCDF, Normal};

use super::describe::mean;
use crate::rng::Rng;

/// Number of bootstrap resamples, and the seed of their generator (so reports are reproducible).
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
pub const BOOTSTRAP_SEED: u64 = 0x5EED_B007;

/// Each tail of the 95 % intervals.
const ALPHA: f64 = 0.025;

/// How an interval is read off the bootstrap distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BootstrapMethod {
    /// Its 2.5th and 97.5th percentiles (linear between order statistics, as NumPy and SciPy).
    Percentile,
    /// Bias-corrected and accelerated (Efron & Tibshirani 1993, §14.3; SciPy's
    /// `bootstrap(method='BCa')`): percentiles moved by the bias z₀ (from the fraction of
    /// resampled statistics below the observed one) and the acceleration a (from the jackknife),
    /// which corrects the percentile interval of a skewed statistic.
    Bca,
}

crate::named!(BootstrapMethod, "bootstrap method", BootstrapMethod::Bca => "bca", BootstrapMethod::Percentile => "percentile");

/// A statistic on the data, on each resample, and on each jackknife sample (one list of those per
/// sample whose values are left out in turn; one list for pairs).
struct Resampled {
    observed: f64,
    distribution: Vec<f64>,
    jackknife: Vec<Vec<f64>>,
}

/// The 95 % interval of `statistic` over the independent `samples`, each resampled with
/// replacement on its own (a stratified bootstrap, as rliable does for IQM and the probability of
/// improvement). `statistic` gets the samples in their order, e.g. `|s| iqm(s[0]) - iqm(s[1])`.
/// BCa's jackknife leaves out one value of one sample at a time, as SciPy does for statistics of
/// several samples. `None` for no samples, an empty one, or a statistic that is NaN or falls
/// outside its bootstrap distribution (no BCa then).
pub fn stratified_bootstrap_ci(
    samples: &[&[f64]],
    statistic: impl Fn(&[&[f64]]) -> f64,
    method: BootstrapMethod,
) -> Option<(f64, f64)> {
    if samples.is_empty() || samples.iter().any(|s| s.is_empty()) {
        return None;
    }
    let distribution = stratified_distribution(samples, &statistic);
    let jackknife = if method == BootstrapMethod::Bca { stratified_jackknife(samples, &statistic) } else { Vec::new() };
    interval(Resampled { observed: statistic(samples), distribution, jackknife }, method)
}

/// The 95 % interval of `statistic` of paired samples (`a[i]` and `b[i]` from one run seed),
/// resampling the pairs with replacement; BCa's jackknife leaves out one pair at a time (SciPy's
/// `paired=True`). `None` for samples empty or of different lengths, or as
/// [`stratified_bootstrap_ci`].
pub fn paired_bootstrap_ci_of(
    a: &[f64],
    b: &[f64],
    statistic: impl Fn(&[f64], &[f64]) -> f64,
    method: BootstrapMethod,
) -> Option<(f64, f64)> {
    let n = a.len();
    if n == 0 || b.len() != n {
        return None;
    }
    let mut rng = Rng::from_seed(BOOTSTRAP_SEED);
    let (mut ra, mut rb) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let distribution = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            ra.clear();
            rb.clear();
            for _ in 0..n {
                let i = rng.index(n);
                ra.push(a[i]);
                rb.push(b[i]);
            }
            statistic(&ra, &rb)
        })
        .collect();
    let jackknife = if method == BootstrapMethod::Bca { paired_jackknife(a, b, &statistic) } else { Vec::new() };
    interval(Resampled { observed: statistic(a, b), distribution, jackknife }, method)
}

/// The 95 % interval of mean(a − b) of paired samples, resampling the pairs.
pub fn paired_bootstrap_ci(a: &[f64], b: &[f64], method: BootstrapMethod) -> Option<(f64, f64)> {
    paired_bootstrap_ci_of(a, b, mean_difference, method)
}

/// The 95 % BCa interval of mean(a) − mean(b) of independent samples, each resampled on its own.
pub fn bootstrap_ci_bca(a: &[f64], b: &[f64]) -> Option<(f64, f64)> {
    stratified_bootstrap_ci(&[a, b], |s| mean(s[0]) - mean(s[1]), BootstrapMethod::Bca)
}

/// A 95 % percentile bootstrap interval of mean(a) − mean(b), resampling each group with
/// replacement. Its percentiles are the nearest order statistics, not interpolated as
/// [`BootstrapMethod::Percentile`]'s, so that the intervals reports already give stay as they are.
pub fn bootstrap_ci(a: &[f64], b: &[f64]) -> Option<(f64, f64)> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let mut diffs = stratified_distribution(&[a, b], &|s: &[&[f64]]| mean(s[0]) - mean(s[1]));
    diffs.sort_by(f64::total_cmp);
    let at = |q: f64| diffs[((q * (diffs.len() - 1) as f64).round() as usize).min(diffs.len() - 1)];
    Some((at(0.025), at(0.975)))
}

/// mean(a − b) of paired samples.
fn mean_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x - y).sum::<f64>() / a.len() as f64
}

/// `x` without its `i`-th value.
fn without(x: &[f64], i: usize) -> Vec<f64> {
    x.iter().enumerate().filter(|&(k, _)| k != i).map(|(_, &v)| v).collect()
}

/// The statistic with one value of one sample left out, for each sample (none for a sample of one
/// value, which adds nothing to the acceleration).
fn stratified_jackknife(samples: &[&[f64]], statistic: &impl Fn(&[&[f64]]) -> f64) -> Vec<Vec<f64>> {
    (0..samples.len())
        .map(|j| {
            if samples[j].len() < 2 {
                return Vec::new();
            }
            (0..samples[j].len())
                .map(|i| {
                    let left_out = without(samples[j], i);
                    let mut views = samples.to_vec();
                    views[j] = &left_out;
                    statistic(&views)
                })
                .collect()
        })
        .collect()
}

/// The statistic with one pair left out, for each pair.
fn paired_jackknife(a: &[f64], b: &[f64], statistic: &impl Fn(&[f64], &[f64]) -> f64) -> Vec<Vec<f64>> {
    if a.len() < 2 {
        return Vec::new();
    }
    vec![(0..a.len()).map(|i| statistic(&without(a, i), &without(b, i))).collect()]
}

/// The statistic on each resample; a resample draws sample 0's values, then sample 1's, and so on.
fn stratified_distribution(samples: &[&[f64]], statistic: &impl Fn(&[&[f64]]) -> f64) -> Vec<f64> {
    let mut rng = Rng::from_seed(BOOTSTRAP_SEED);
    let mut buffers: Vec<Vec<f64>> = samples.iter().map(|s| Vec::with_capacity(s.len())).collect();
    (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            for (buffer, sample) in buffers.iter_mut().zip(samples) {
                buffer.clear();
                buffer.extend((0..sample.len()).map(|_| sample[rng.index(sample.len())]));
            }
            let views: Vec<&[f64]> = buffers.iter().map(Vec::as_slice).collect();
            statistic(&views)
        })
        .collect()
}

/// The interval of a method from a statistic's resampled values.
fn interval(resampled: Resampled, method: BootstrapMethod) -> Option<(f64, f64)> {
    let Resampled { observed, mut distribution, jackknife } = resampled;
    if observed.is_nan() || distribution.iter().any(|x| x.is_nan()) {
        return None;
    }
    distribution.sort_by(f64::total_cmp);
    let (low, high) = match method {
        BootstrapMethod::Percentile => (ALPHA, 1.0 - ALPHA),
        BootstrapMethod::Bca => bca_levels(&distribution, observed, acceleration(&jackknife)?)?,
    };
    Some((quantile(&distribution, low), quantile(&distribution, high)))
}

/// The acceleration a = Σ U³ / (6 (Σ U²)^{3/2}), U the jackknife influence values
/// (n − 1)(θ̄₍.₎ − θ₍ᵢ₎), each sample's weighted by 1/nʲ³ and 1/nʲ² (SciPy's sum over samples).
/// Samples of one value add nothing (their U are 0); a jackknife without spread gives a = 0
/// (SciPy gives NaN). `None` if a jackknife value is NaN.
fn acceleration(jackknife: &[Vec<f64>]) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for values in jackknife.iter().filter(|v| v.len() > 1) {
        let n = values.len() as f64;
        let m = mean(values);
        for v in values {
            let u = (n - 1.0) * (m - v);
            num += u.powi(3) / n.powi(3);
            den += u.powi(2) / n.powi(2);
        }
    }
    if num.is_nan() || den.is_nan() {
        return None;
    }
    Some(if den > 0.0 { num / (6.0 * den.powf(1.5)) } else { 0.0 })
}

/// BCa's percentile levels: z₀ = Φ⁻¹ of the fraction of the sorted distribution below `observed`
/// (ties counted half), then Φ(z₀ + (z₀ + z)/(1 − a(z₀ + z))) for z = Φ⁻¹(α), Φ⁻¹(1 − α).
/// `None` when `observed` lies outside the distribution (z₀ infinite).
fn bca_levels(sorted: &[f64], observed: f64, a: f64) -> Option<(f64, f64)> {
    let below = sorted.partition_point(|&x| x < observed);
    let up_to = sorted.partition_point(|&x| x <= observed);
    let normal = Normal::standard();
    let z0 = normal.inverse_cdf((below + up_to) as f64 / (2 * sorted.len()) as f64);
    let level = |z: f64| {
        let num = z0 + z;
        normal.cdf(z0 + num / (1.0 - a * num))
    };
    let (low, high) = (level(normal.inverse_cdf(ALPHA)), level(normal.inverse_cdf(1.0 - ALPHA)));
    (z0.is_finite() && low.is_finite() && high.is_finite()).then_some((low, high))
}

/// The `q`-quantile of sorted values, linear between order statistics (NumPy's default).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::stats::describe::{iqm, probability_of_improvement};
    use crate::metrics::stats::testdata::{A10, B10, SA, SB};

    fn close(a: f64, b: f64, rel: f64) {
        assert!((a - b).abs() <= rel * b.abs(), "{a} vs {b}");
    }

    /// Asserts an interval is within `tol` (low, high) of SciPy's.
    fn near(ours: (f64, f64), scipy: (f64, f64), tol: (f64, f64)) {
        assert!((ours.0 - scipy.0).abs() <= tol.0 && (ours.1 - scipy.1).abs() <= tol.1, "{ours:?} vs {scipy:?}");
    }

    fn mean_diff(s: &[&[f64]]) -> f64 {
        mean(s[0]) - mean(s[1])
    }

    // The deterministic parts of BCa, on a fixed distribution (SciPy 1.17.1's private helper):
    //   from scipy.stats._resampling import _bca_interval
    //   dist = np.array([((k * 37) % 101) / 1000 for k in range(200)])
    //   md = lambda x, y, axis=-1: np.mean(x, axis=axis) - np.mean(y, axis=axis)
    //   a1, a2, a_hat = _bca_interval((SA, SB), md, -1, 0.025, dist, None, np)
    //     → a_hat 0.15741043732107618, a1 0.0015791088612699515, a2 0.5951560882732635
    //   stats.quantile(dist, [a1, a2]) → [0.0, 0.059436061566379435]
    //   paired (data = (np.arange(30),), statistic mean(SA[i] - SB[i])):
    //     → a_hat 0.15686618980785155, a1 0.001568024784879593, a2 0.5948550636716998,
    //       quantiles [0.0, 0.059376157670668256]
    #[test]
    fn bca_acceleration_and_levels_match_scipy() {
        let mut dist: Vec<f64> = (0..200u64).map(|k| ((k * 37) % 101) as f64 / 1000.0).collect();
        dist.sort_by(f64::total_cmp);
        let cases = [
            (
                acceleration(&stratified_jackknife(&[&SA, &SB], &mean_diff)),
                mean_diff(&[&SA, &SB]),
                [0.15741043732107618, 0.0015791088612699515, 0.5951560882732635, 0.059436061566379435],
            ),
            (
                acceleration(&paired_jackknife(&SA, &SB, &mean_difference)),
                mean_difference(&SA, &SB),
                [0.15686618980785155, 0.001568024784879593, 0.5948550636716998, 0.059376157670668256],
            ),
        ];
        for (a, observed, [a_hat, low, high, upper]) in cases {
            let a = a.unwrap();
            close(a, a_hat, 1e-9);
            let (l, h) = bca_levels(&dist, observed, a).unwrap();
            close(l, low, 1e-9);
            close(h, high, 1e-9);
            assert_eq!(quantile(&dist, l), 0.0);
            close(quantile(&dist, h), upper, 1e-9);
        }
    }

    // The case of a skewed small sample: SA has 29 values near 0 and one outlier, 0.484; runs
    // are paired with SB's. SciPy 1.17.1, 200,000 resamples (its Monte-Carlo error negligible):
    //   stats.bootstrap((SA, SB), lambda x, y, axis=-1: np.mean(x - y, axis=axis), paired=True,
    //                   method=M, n_resamples=200000, vectorized=True, rng=np.random.default_rng(1))
    //     M='BCa'        → (0.0002000000000000001, 0.0814)
    //     M='percentile' → (-0.0007999999999999998, 0.049633333333333335)
    //   unpaired, statistic np.mean(x) - np.mean(y):
    //     M='BCa'        → (0.00026666666666666766, 0.08160764807130715)
    //     M='percentile' → (-0.0005000000000000013, 0.049600000000000005)
    // Tolerances: the standard deviation of SciPy's endpoints over 200 runs of 10,000 resamples
    // (seeds 100..299) was, low and high, 3.9e-5 and 3.6e-3 (paired BCa), 3.8e-5 and 1.4e-4
    // (paired percentile), 3.1e-5 and 4.1e-3 (BCa), 2.8e-5 and 1.0e-4 (percentile); each
    // tolerance is about 4 of those (5 for the lumpy lower ends). BCa's upper end sits far in the
    // tail of a lumpy distribution (the outlier is drawn 0, 1, 2 … times), hence its width.
    #[test]
    fn skewed_sample_bca_moves_the_interval_as_scipy_does() {
        let bca = paired_bootstrap_ci(&SA, &SB, BootstrapMethod::Bca).unwrap();
        let pct = paired_bootstrap_ci(&SA, &SB, BootstrapMethod::Percentile).unwrap();
        near(bca, (0.0002000000000000001, 0.0814), (0.0002, 0.015));
        near(pct, (-0.0007999999999999998, 0.049633333333333335), (0.0002, 0.0006));
        assert_eq!(bca, (0.0001999999999999998, 0.08083517305921328));
        assert_eq!(pct, (-0.0007666666666666667, 0.049599999999999984));
        // BCa leaves 0 out where the percentile interval holds it, and reaches 0.03 higher.
        assert!(pct.0 < 0.0 && bca.0 > 0.0 && bca.1 - pct.1 > 0.03, "{bca:?} {pct:?}");

        let bca = bootstrap_ci_bca(&SA, &SB).unwrap();
        let pct = stratified_bootstrap_ci(&[&SA, &SB], mean_diff, BootstrapMethod::Percentile).unwrap();
        near(bca, (0.00026666666666666766, 0.08160764807130715), (0.0002, 0.017));
        near(pct, (-0.0005000000000000013, 0.049600000000000005), (0.0002, 0.0005));
        assert_eq!(bca, (0.0002666666666666673, 0.08132058325440734));
        assert_eq!(pct, (-0.0004999999999999996, 0.04950083333333332));
    }

    // SciPy 1.17.1, 200,000 resamples, rng=np.random.default_rng(1):
    //   stats.bootstrap((SA, SB), lambda x, y, axis=-1: stats.trim_mean(x, 0.25, axis=axis)
    //                   - stats.trim_mean(y, 0.25, axis=axis), method='BCa', ...)
    //     → (-0.0013125000000000003, 0.0036249999999999998); endpoint sd at 10,000: 4.6e-5, 4.1e-5
    //   stats.bootstrap((A10, B10), poi, method='percentile', ...) with poi the mean of
    //   (x[:, None] > y) + 0.5 * (x[:, None] == y) → (0.43, 0.905); endpoint sd 3.8e-3, 4.2e-3
    #[test]
    fn stratified_intervals_of_iqm_and_probability_of_improvement() {
        let iqm_diff = |s: &[&[f64]]| iqm(s[0]) - iqm(s[1]);
        let ci = stratified_bootstrap_ci(&[&SA, &SB], iqm_diff, BootstrapMethod::Bca).unwrap();
        near(ci, (-0.0013125000000000003, 0.0036249999999999998), (0.0002, 0.0002));
        assert_eq!(ci, (-0.0012500000000000011, 0.0036249999999999993));
        let poi = |s: &[&[f64]]| probability_of_improvement(s[0], s[1]);
        let ci = stratified_bootstrap_ci(&[&A10, &B10], poi, BootstrapMethod::Percentile).unwrap();
        near(ci, (0.43, 0.905), (0.017, 0.017));
        assert_eq!(ci, (0.43, 0.91));
    }

    #[test]
    fn the_reports_interval_is_unchanged() {
        // The values `bootstrap_ci` gave before the bootstrap was shared by these functions.
        assert_eq!(bootstrap_ci(&SA, &SB), Some((-0.0004999999999999996, 0.0495)));
        assert_eq!(bootstrap_ci(&[1.0, 2.0, 3.0, 4.0], &[0.0, 1.0, 2.0, 3.0]), Some((-0.5, 2.5)));
        assert_eq!(bootstrap_ci(&[1.0, 2.0], &[0.0]), bootstrap_ci(&[1.0, 2.0], &[0.0]));
    }

    #[test]
    fn degenerate_samples() {
        assert!(paired_bootstrap_ci(&[], &[], BootstrapMethod::Bca).is_none());
        assert!(paired_bootstrap_ci(&[1.0, 2.0], &[1.0], BootstrapMethod::Bca).is_none());
        assert!(stratified_bootstrap_ci(&[], mean_diff, BootstrapMethod::Bca).is_none());
        assert!(bootstrap_ci_bca(&[1.0], &[]).is_none());
        // Differences all 0.5: every resample gives 0.5, and so do both ends.
        let ci = paired_bootstrap_ci(&[1.5, 2.5, 3.5], &[1.0, 2.0, 3.0], BootstrapMethod::Bca);
        assert_eq!(ci, Some((0.5, 0.5)));
        assert_eq!(bootstrap_ci_bca(&[1.0], &[0.0]), Some((1.0, 1.0)));
        // A statistic above its whole bootstrap distribution (1 for the sample in order, 0 for
        // nearly every resample) has no BCa interval, but a percentile one.
        let ordered: Vec<f64> = (1..=20).map(f64::from).collect();
        let in_order = |s: &[&[f64]]| if s[0].windows(2).all(|w| w[0] < w[1]) { 1.0 } else { 0.0 };
        assert!(stratified_bootstrap_ci(&[&ordered], in_order, BootstrapMethod::Bca).is_none());
        assert_eq!(stratified_bootstrap_ci(&[&ordered], in_order, BootstrapMethod::Percentile), Some((0.0, 0.0)));
    }
}
