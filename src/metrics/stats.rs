//! Statistics for comparing conditions: the paper's two-tailed z-test, Welch's t-test, a seeded
//! bootstrap confidence interval of a difference of means, the interquartile mean and the
//! probability of improvement.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

use crate::rng::Rng;

/// Sample mean.
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() { 0.0 } else { x.iter().sum::<f64>() / x.len() as f64 }
}

/// Sample variance (÷ n − 1); 0 below two values.
pub fn variance(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    let m = mean(x);
    x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64
}

/// A test statistic and its two-tailed p-value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TestResult {
    pub statistic: f64,
    pub p: f64,
    /// Degrees of freedom (Welch's t-test only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub df: Option<f64>,
}

/// The paper's two-tailed z-test of `a` against `b`: z = (m_a − m_b) / √(s_a²/n_a + s_b²/n_b),
/// with sample variances, p from the standard normal. `None` when both samples are constant.
pub fn z_test(a: &[f64], b: &[f64]) -> Option<TestResult> {
    let se = (variance(a) / a.len() as f64 + variance(b) / b.len() as f64).sqrt();
    if se.is_nan() || se <= 0.0 || a.is_empty() || b.is_empty() {
        return None;
    }
    let z = (mean(a) - mean(b)) / se;
    let normal = Normal::standard();
    Some(TestResult { statistic: z, p: 2.0 * normal.sf(z.abs()), df: None })
}

/// Welch's unequal-variances t-test, two-tailed, with the Welch–Satterthwaite degrees of freedom.
pub fn welch_t_test(a: &[f64], b: &[f64]) -> Option<TestResult> {
    let (na, nb) = (a.len() as f64, b.len() as f64);
    if a.len() < 2 || b.len() < 2 {
        return None;
    }
    let (va, vb) = (variance(a) / na, variance(b) / nb);
    let se = (va + vb).sqrt();
    if se.is_nan() || se <= 0.0 {
        return None;
    }
    let t = (mean(a) - mean(b)) / se;
    let df = (va + vb).powi(2) / (va * va / (na - 1.0) + vb * vb / (nb - 1.0));
    let dist = StudentsT::new(0.0, 1.0, df).ok()?;
    Some(TestResult { statistic: t, p: 2.0 * dist.sf(t.abs()), df: Some(df) })
}

/// Number of bootstrap resamples, and the seed of their generator (so reports are reproducible).
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
pub const BOOTSTRAP_SEED: u64 = 0x5EED_B007;

/// A 95 % percentile bootstrap interval of mean(a) − mean(b), resampling each group with
/// replacement.
pub fn bootstrap_ci(a: &[f64], b: &[f64]) -> Option<(f64, f64)> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let mut rng = Rng::from_seed(BOOTSTRAP_SEED);
    let mut resample = |x: &[f64]| (0..x.len()).map(|_| x[rng.index(x.len())]).sum::<f64>() / x.len() as f64;
    let mut diffs: Vec<f64> = (0..BOOTSTRAP_RESAMPLES).map(|_| resample(a) - resample(b)).collect();
    diffs.sort_by(f64::total_cmp);
    let at = |q: f64| diffs[((q * (diffs.len() - 1) as f64).round() as usize).min(diffs.len() - 1)];
    Some((at(0.025), at(0.975)))
}

/// The interquartile mean: the mean of the values between the 25th and 75th percentiles (the
/// sorted values with the lowest and highest quarter, ⌊n/4⌋ each, left out).
pub fn iqm(x: &[f64]) -> f64 {
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    let cut = sorted.len() / 4;
    mean(&sorted[cut..sorted.len() - cut])
}

/// The probability that a run of `a` beats a run of `b`: P(a > b) + ½ P(a = b) over all pairs.
pub fn probability_of_improvement(a: &[f64], b: &[f64]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.5;
    }
    let wins: f64 = a
        .iter()
        .flat_map(|x| {
            b.iter().map(move |y| {
                if x > y {
                    1.0
                } else if x == y {
                    0.5
                } else {
                    0.0
                }
            })
        })
        .sum();
    wins / (a.len() * b.len()) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, eps: f64) {
        assert!((a - b).abs() < eps, "{a} vs {b}");
    }

    // Reference values from SciPy 1.x (`scipy.stats.ttest_ind(a, b, equal_var=False)`,
    // `2 * norm.sf(|z|)`).
    #[test]
    fn welch_and_z_match_scipy() {
        let (a, b) = ([1.0, 2.0, 3.0, 4.0, 5.0], [2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = welch_t_test(&a, &b).unwrap();
        close(t.statistic, -1.8973665961010275, 1e-12);
        close(t.df.unwrap(), 5.882352941176471, 1e-12);
        close(t.p, 0.10753119493062728, 1e-9);
        let z = z_test(&a, &b).unwrap();
        close(z.statistic, -1.8973665961010275, 1e-12);
        close(z.p, 0.057779571123597245, 1e-9);
        let a = [0.51, 0.62, 0.58, 0.49, 0.70, 0.66, 0.55];
        let b = [0.45, 0.40, 0.52, 0.47, 0.39, 0.50];
        let t = welch_t_test(&a, &b).unwrap();
        close(t.statistic, 3.645246483178704, 1e-9);
        close(t.p, 0.004137064676852513, 1e-9);
    }

    #[test]
    fn constant_samples_have_no_test() {
        assert!(z_test(&[1.0, 1.0], &[1.0, 1.0]).is_none());
        assert!(welch_t_test(&[1.0], &[2.0, 3.0]).is_none());
    }

    #[test]
    fn iqm_and_probability_of_improvement() {
        assert_eq!(iqm(&[100.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -50.0]), 3.5);
        assert_eq!(probability_of_improvement(&[2.0, 3.0], &[1.0, 2.0]), 0.875);
        let (lo, hi) = bootstrap_ci(&[1.0, 2.0, 3.0, 4.0], &[0.0, 1.0, 2.0, 3.0]).unwrap();
        assert!(lo < 1.0 && 1.0 < hi, "{lo} {hi}");
        assert_eq!(bootstrap_ci(&[1.0, 2.0], &[0.0]), bootstrap_ci(&[1.0, 2.0], &[0.0]));
    }
}
