//! Standardised effect sizes: how large a difference is against the runs' spread, which no
//! p-value says (pairing makes tiny differences significant). Cohen's d_z and d_av for paired
//! samples (Lakens 2013, "Calculating and reporting effect sizes"), Hedges' g for independent
//! ones. Each is `None` where its denominator is zero or lost in rounding.

use super::describe::{mean, negligible, variance};

/// d_z = mean(d) / sd(d), d = a − b pair by pair: the mean difference in SDs of the differences
/// (what the paired t-test tests: t = d_z √n).
pub fn cohens_dz(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() < 2 || a.len() != b.len() {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let sd = variance(&d).sqrt();
    (!negligible(sd, &[a, b])).then(|| mean(&d) / sd)
}

/// d_av = mean(a − b) / ((sd_a + sd_b) / 2): the mean difference in the conditions' own average
/// SD, comparable with an unpaired d whatever the pairs' correlation.
pub fn cohens_dav(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() < 2 || a.len() != b.len() {
        return None;
    }
    let average_sd = (variance(a).sqrt() + variance(b).sqrt()) / 2.0;
    (!negligible(average_sd, &[a, b])).then(|| (mean(a) - mean(b)) / average_sd)
}

/// Hedges' g = J (m_a − m_b) / s_p, s_p² = ((n_a − 1) s_a² + (n_b − 1) s_b²) / (n_a + n_b − 2),
/// J = 1 − 3 / (4 (n_a + n_b) − 9): Cohen's d of independent samples with its small-sample bias
/// corrected.
pub fn hedges_g(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() < 2 || b.len() < 2 {
        return None;
    }
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let pooled = (((na - 1.0) * variance(a) + (nb - 1.0) * variance(b)) / (na + nb - 2.0)).sqrt();
    if negligible(pooled, &[a, b]) {
        return None;
    }
    let j = 1.0 - 3.0 / (4.0 * (na + nb) - 9.0);
    Some(j * (mean(a) - mean(b)) / pooled)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::stats::testdata::{A10, B10};

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }

    // By hand: a = 1..5, b = 2a. d = a − b = −1..−5: mean −3, sd √2.5, so d_z = −3/√2.5;
    // sd_a = √2.5, sd_b = √10, d_av = −3 / ((√2.5 + √10)/2) = −2/√2.5 (√10 = 2√2.5).
    // Unpaired: s_p² = (4·2.5 + 4·10)/8 = 6.25, d = −3/2.5 = −1.2, J = 1 − 3/31, g = −1.2·28/31.
    #[test]
    fn effect_sizes_match_a_hand_computation() {
        let (a, b) = ([1.0, 2.0, 3.0, 4.0, 5.0], [2.0, 4.0, 6.0, 8.0, 10.0]);
        close(cohens_dz(&a, &b).unwrap(), -3.0 / 2.5f64.sqrt());
        close(cohens_dav(&a, &b).unwrap(), -2.0 / 2.5f64.sqrt());
        close(hedges_g(&a, &b).unwrap(), -1.2 * 28.0 / 31.0);
        // A10 − B10: Σd = 0.51, Σ(d − d̄)² = 0.01249, so d_z = 0.051 / √(0.01249/9); and the
        // paired t is d_z √10 (4.329225537553345, SciPy's ttest_rel).
        let dz = cohens_dz(&A10, &B10).unwrap();
        close(dz, 0.051 / (0.01249f64 / 9.0).sqrt());
        assert!((dz * 10f64.sqrt() - 4.329225537553345).abs() < 1e-9);
    }

    #[test]
    fn no_effect_size_without_spread() {
        assert!(cohens_dz(&[1.0, 2.0, 3.0], &[0.0, 1.0, 2.0]).is_none(), "every difference 1");
        // 0.01 ± 1e-17: a spread lost in rounding, not a huge effect.
        let a = [0.1, 0.7, 0.35, 0.93];
        let b: Vec<f64> = a.iter().map(|x| x - 0.01).collect();
        assert!(cohens_dz(&a, &b).is_none());
        assert!(cohens_dav(&[1.0, 1.0], &[2.0, 2.0]).is_none());
        assert!(hedges_g(&[1.0], &[1.0, 2.0]).is_none());
        assert!(hedges_g(&[1.0, 1.0], &[2.0, 2.0]).is_none());
    }
}
