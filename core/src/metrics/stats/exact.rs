//! The exact (Clopper–Pearson) interval of a proportion: where every pair favours one side, a
//! bootstrap of the proportion has no spread, while the binomial still bounds it.

use statrs::distribution::{Beta, ContinuousCDF};

/// The 95 % Clopper–Pearson interval of a proportion of `k` successes in `n` trials: the
/// 2.5 % quantile of Beta(k, n − k + 1) and the 97.5 % quantile of Beta(k + 1, n − k), 0 and 1
/// at the bounds (SciPy's `binomtest(k, n).proportion_ci(method='exact')`). `None` for no
/// trials or more successes than trials.
pub fn clopper_pearson(k: u64, n: u64) -> Option<(f64, f64)> {
    if n == 0 || k > n {
        return None;
    }
    let (k, n) = (k as f64, n as f64);
    let low = if k == 0.0 { 0.0 } else { Beta::new(k, n - k + 1.0).ok()?.inverse_cdf(0.025) };
    let high = if k == n { 1.0 } else { Beta::new(k + 1.0, n - k).ok()?.inverse_cdf(0.975) };
    (low.is_finite() && high.is_finite()).then_some((low, high))
}

#[cfg(test)]
mod tests {
    use super::*;

    // By the definition, the p at which the binomial tail is 2.5 %, found by bisection on the
    // exact binomial sums in Python (math.comb):
    //   k 30, n 30 → (0.8842966917779722, 1); k 0, n 30 → (0, 0.11570330822202785)
    //   k 7, n 10 → (0.3475471499400027, 0.9332604888222655)
    // At the bounds the quantiles have closed forms: 0.025^(1/n) and 1 − 0.025^(1/n).
    #[test]
    fn clopper_pearson_matches_scipy_and_its_closed_form_at_the_bounds() {
        let (low, high) = clopper_pearson(30, 30).unwrap();
        assert!((low - 0.025f64.powf(1.0 / 30.0)).abs() < 1e-9 && high == 1.0, "{low} {high}");
        assert!((low - 0.8842966917779722).abs() < 1e-9);
        let (low, high) = clopper_pearson(0, 30).unwrap();
        assert!(low == 0.0 && (high - 0.11570330822202785).abs() < 1e-9, "{high}");
        let (low, high) = clopper_pearson(7, 10).unwrap();
        assert!((low - 0.3475471499400027).abs() < 1e-7 && (high - 0.9332604888222655).abs() < 1e-7, "{low} {high}");
        assert!(clopper_pearson(0, 0).is_none() && clopper_pearson(3, 2).is_none());
    }
}
