//! Adjusting p-values for several comparisons made at once.

/// Holm–Bonferroni adjusted p-values, in the order of `p_values`: with the m values sorted up,
/// the k-th smallest (k from 0) becomes max over j ≤ k of (m − j)·p₍ⱼ₎, capped at 1. Step-down
/// and monotone; it holds the family-wise error rate under any dependence between the tests. A NaN
/// (a test that could not be made) sorts last and stays NaN.
pub fn holm(p_values: &[f64]) -> Vec<f64> {
    let m = p_values.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p_values[i].total_cmp(&p_values[j]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0_f64;
    for (k, &i) in order.iter().enumerate() {
        if p_values[i].is_nan() {
            adjusted[i] = f64::NAN;
            continue;
        }
        running = running.max((m - k) as f64 * p_values[i]).min(1.0);
        adjusted[i] = running;
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    // statsmodels 0.15.0 (with SciPy 1.17.1), which SciPy itself does not offer:
    //   from statsmodels.stats.multitest import multipletests
    //   multipletests([0.01, 0.04, 0.03, 0.005, 0.20, 0.04], method='holm')[1]
    //     → [0.05, 0.12, 0.12, 0.03, 0.2, 0.12]
    //   multipletests([0.5, 0.6, 0.001], method='holm')[1] → [1.0, 1.0, 0.003]
    #[test]
    fn holm_matches_statsmodels() {
        let got = holm(&[0.01, 0.04, 0.03, 0.005, 0.20, 0.04]);
        for (g, want) in got.iter().zip([0.05, 0.12, 0.12, 0.03, 0.2, 0.12]) {
            assert!((g - want).abs() <= 1e-9 * want, "{got:?}");
        }
        let got = holm(&[0.5, 0.6, 0.001]);
        for (g, want) in got.iter().zip([1.0, 1.0, 0.003]) {
            assert!((g - want).abs() <= 1e-9 * want, "{got:?}");
        }
        assert!(holm(&[]).is_empty());
        assert_eq!(holm(&[0.3]), vec![0.3]);
        let got = holm(&[f64::NAN, 0.02]);
        assert!(got[0].is_nan() && (got[1] - 0.04).abs() < 1e-15, "{got:?}");
    }
}
