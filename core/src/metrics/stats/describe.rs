//! Descriptive statistics of one or two samples: mean, variance, the interquartile mean, the
//! probability of improvement and Pearson's r.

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

/// How small a spread is, relative to the values' scale, before it counts as none: below it a
/// spread is rounding (0.01 − 0.01 computed from other values differs by 1e-17), and a
/// statistic divided by it would be noise (SciPy warns of catastrophic cancellation there).
pub const RELATIVE_TOLERANCE: f64 = 1e-12;

/// True when `spread` is 0, NaN or below [`RELATIVE_TOLERANCE`] times the largest |value| of
/// `samples`.
pub fn negligible(spread: f64, samples: &[&[f64]]) -> bool {
    let scale = samples.iter().flat_map(|s| s.iter()).fold(0.0_f64, |m, x| m.max(x.abs()));
    spread.is_nan() || spread <= RELATIVE_TOLERANCE * scale
}

/// The interquartile mean: the mean of the values between the 25th and 75th percentiles (the
/// sorted values with the lowest and highest quarter, ⌊n/4⌋ each, left out).
pub fn iqm(x: &[f64]) -> f64 {
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    let cut = sorted.len() / 4;
    mean(&sorted[cut..sorted.len() - cut])
}

/// 1 for a win of `x` over `y`, ½ for a tie, 0 for a loss.
fn win(x: f64, y: f64) -> f64 {
    if x > y {
        1.0
    } else if x == y {
        0.5
    } else {
        0.0
    }
}

/// The probability that a run of `a` beats a run of `b`: P(a > b) + ½ P(a = b) over all pairs.
pub fn probability_of_improvement(a: &[f64], b: &[f64]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.5;
    }
    let wins: f64 = a.iter().flat_map(|&x| b.iter().map(move |&y| win(x, y))).sum();
    wins / (a.len() * b.len()) as f64
}

/// The probability that a run of `a` beats the run of `b` with the same seed: P(a_i > b_i) +
/// ½ P(a_i = b_i) over the pairs. `None` unless the samples are non-empty and of one length.
pub fn probability_of_improvement_paired(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.is_empty() || a.len() != b.len() {
        return None;
    }
    Some(a.iter().zip(b).map(|(&x, &y)| win(x, y)).sum::<f64>() / a.len() as f64)
}

/// Pearson's correlation of paired samples: how strongly the runs of one seed go together.
/// `None` unless there are two pairs or more and neither sample is constant.
pub fn pearson_r(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() < 2 || a.len() != b.len() {
        return None;
    }
    let (ma, mb) = (mean(a), mean(b));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (dx, dy) = (x - ma, y - mb);
        sab += dx * dy;
        saa += dx * dx;
        sbb += dy * dy;
    }
    let r = sab / (saa * sbb).sqrt();
    // The clamp keeps rounding from leaving [−1, 1], as SciPy's `pearsonr` does.
    r.is_finite().then(|| r.clamp(-1.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::stats::testdata::{A10, A20, AT, B10, B20, BT};

    fn close(a: f64, b: f64, rel: f64) {
        assert!((a - b).abs() <= rel * b.abs(), "{a} vs {b}");
    }

    #[test]
    fn iqm_and_probability_of_improvement() {
        assert_eq!(iqm(&[100.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -50.0]), 3.5);
        assert_eq!(probability_of_improvement(&[2.0, 3.0], &[1.0, 2.0]), 0.875);
    }

    // SciPy 1.17.1, NumPy 2.4.6:
    //   stats.pearsonr(A10, B10).statistic  → 0.8925813892658664
    //   stats.pearsonr(A20, B20).statistic  → 0.5643004636384764
    //   np.mean((a > b) + 0.5 * (a == b))   → 0.9 (A10, B10), 0.7 (AT, BT)
    #[test]
    fn pearson_and_paired_probability_of_improvement_match_scipy() {
        close(pearson_r(&A10, &B10).unwrap(), 0.8925813892658664, 1e-9);
        close(pearson_r(&A20, &B20).unwrap(), 0.5643004636384764, 1e-9);
        assert!(pearson_r(&[1.0, 1.0], &[1.0, 2.0]).is_none());
        assert!(pearson_r(&[1.0], &[1.0]).is_none());
        assert_eq!(pearson_r(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]), Some(1.0));

        close(probability_of_improvement_paired(&A10, &B10).unwrap(), 0.9, 1e-12);
        close(probability_of_improvement_paired(&AT, &BT).unwrap(), 0.7, 1e-12);
        assert!(probability_of_improvement_paired(&[1.0], &[1.0, 2.0]).is_none());
    }
}
