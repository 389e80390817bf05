//! The paired t-test, for two conditions whose runs are paired by seed.

use statrs::distribution::{ContinuousCDF, StudentsT};

use super::describe::{mean, negligible, variance};
use super::independent::TestResult;

/// The differences `a[i] − b[i]`; `None` unless the samples have one length.
pub(super) fn differences(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    (a.len() == b.len()).then(|| a.iter().zip(b).map(|(x, y)| x - y).collect())
}

/// The paired t-test: a one-sample t-test of the differences `a[i] − b[i]` against 0, df = n − 1,
/// two-tailed (SciPy's `ttest_rel`). `None` for samples of different lengths, fewer than two
/// pairs, or differences all equal, exactly or within rounding (no spread to test against:
/// 0.01 ± 1e-17 would give t ≈ 1e15).
pub fn paired_t_test(a: &[f64], b: &[f64]) -> Option<TestResult> {
    let d = differences(a, b)?;
    let first = *d.first()?;
    if d.len() < 2 || d.iter().all(|&x| x == first) {
        return None;
    }
    let n = d.len() as f64;
    let sd = variance(&d).sqrt();
    let se = sd / n.sqrt();
    if !se.is_finite() || negligible(sd, &[a, b]) {
        return None;
    }
    let t = mean(&d) / se;
    let df = n - 1.0;
    let dist = StudentsT::new(0.0, 1.0, df).ok()?;
    Some(TestResult { statistic: t, p: 2.0 * dist.sf(t.abs()), df: Some(df) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::stats::testdata::{A10, A20, B10, B20};

    fn close(a: f64, b: f64, rel: f64) {
        assert!((a - b).abs() <= rel * b.abs(), "{a} vs {b}");
    }

    // SciPy 1.17.1: r = stats.ttest_rel(A10, B10); r.statistic, r.pvalue, r.df
    //   → 4.329225537553345, 0.001907260958445765, 9
    // stats.ttest_rel(A20, B20) → 4.109609335312651, 0.0005965138066992562, 19
    #[test]
    fn paired_t_matches_scipy() {
        let t = paired_t_test(&A10, &B10).unwrap();
        close(t.statistic, 4.329225537553345, 1e-9);
        close(t.p, 0.001907260958445765, 1e-9);
        assert_eq!(t.df, Some(9.0));
        let t = paired_t_test(&A20, &B20).unwrap();
        close(t.statistic, 4.109609335312651, 1e-9);
        close(t.p, 0.0005965138066992562, 1e-9);
        assert_eq!(t.df, Some(19.0));
        // Swapping the samples flips the sign and keeps p.
        let s = paired_t_test(&B20, &A20).unwrap();
        close(s.statistic, -4.109609335312651, 1e-9);
        close(s.p, t.p, 1e-12);
    }

    #[test]
    fn degenerate_pairs_have_no_test() {
        assert!(paired_t_test(&[1.0], &[0.0]).is_none());
        assert!(paired_t_test(&[1.0, 2.0], &[0.0]).is_none());
        assert!(paired_t_test(&[1.5, 2.5, 3.5], &[1.0, 2.0, 3.0]).is_none());
        assert!(paired_t_test(&[], &[]).is_none());
        // Differences 0.01 within 1e-17: constant within rounding, no t of 1e15.
        let a = [0.1, 0.7, 0.35, 0.93];
        let b: Vec<f64> = a.iter().map(|x| x - 0.01).collect();
        assert!(paired_t_test(&a, &b).is_none());
    }
}
