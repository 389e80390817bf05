//! Tests of two independent samples: the paper's two-tailed z-test and Welch's t-test.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

use super::describe::{mean, negligible, variance};

/// A test statistic and its two-tailed p-value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TestResult {
    pub statistic: f64,
    pub p: f64,
    /// Degrees of freedom (t-tests only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub df: Option<f64>,
}

/// The paper's two-tailed z-test of `a` against `b`: z = (m_a − m_b) / √(s_a²/n_a + s_b²/n_b),
/// with sample variances, p from the standard normal. `None` when both samples are constant.
pub fn z_test(a: &[f64], b: &[f64]) -> Option<TestResult> {
    let se = (variance(a) / a.len() as f64 + variance(b) / b.len() as f64).sqrt();
    if a.is_empty() || b.is_empty() || negligible(se, &[a, b]) {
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
    if negligible(se, &[a, b]) {
        return None;
    }
    let t = (mean(a) - mean(b)) / se;
    let df = (va + vb).powi(2) / (va * va / (na - 1.0) + vb * vb / (nb - 1.0));
    let dist = StudentsT::new(0.0, 1.0, df).ok()?;
    Some(TestResult { statistic: t, p: 2.0 * dist.sf(t.abs()), df: Some(df) })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, eps: f64) {
        assert!((a - b).abs() < eps, "{a} vs {b}");
    }

    // Reference values from SciPy 1.x, the same with 1.17.1 (`scipy.stats.ttest_ind(a, b, equal_var=False)`,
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
}
