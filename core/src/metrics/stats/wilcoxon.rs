//! The Wilcoxon signed-rank test of paired samples, as SciPy 1.17's `scipy.stats.wilcoxon(a, b)`
//! computes it with its defaults (`zero_method='wilcox'`, `correction=False`, `method='auto'`):
//! a rank test of the differences that does not assume them normal, for runs paired by seed.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal};

use super::independent::TestResult;
use super::paired::differences;

/// How the p-value of a signed-rank test was found. SciPy's `method='auto'` chooses by the
/// number of pairs n (zero differences included) and the differences: more than 50 pairs →
/// `Normal`; else no zero or tied |difference| → `Exact`; else at most 13 pairs → `SignFlips`;
/// else `Normal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WilcoxonMethod {
    /// The exact null distribution of W+ over the ranks 1..n (SciPy's `method='exact'`).
    Exact,
    /// All 2ⁿ sign flips of the differences with their own (tied) ranks: the exact conditional
    /// distribution, which SciPy's `auto` gets from an exhaustive `PermutationMethod()`.
    SignFlips,
    /// The normal approximation with the tie correction of the variance and no continuity
    /// correction (SciPy's `method='asymptotic'`, `correction=False`).
    Normal,
}

/// A signed-rank test with how it was computed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Wilcoxon {
    /// `statistic` is min(W+, W−), SciPy's two-sided `statistic`; `p` two-sided; no `df`.
    pub(crate) result: TestResult,
    pub(crate) method: WilcoxonMethod,
    /// Pairs with a non-zero difference (the ones ranked).
    pub(crate) nonzero: usize,
    /// The normal deviate −|z| (SciPy's `zstatistic`), for the normal approximation only.
    pub(crate) z: Option<f64>,
}

/// The Wilcoxon signed-rank test of `a` against `b` ([`wilcoxon_signed_rank_detailed`]).
pub fn wilcoxon_signed_rank(a: &[f64], b: &[f64]) -> Option<TestResult> {
    wilcoxon_signed_rank_detailed(a, b).map(|w| w.result)
}

/// The Wilcoxon signed-rank test of the differences `a[i] − b[i]`: zero differences dropped
/// (Wilcox), the rest ranked by |difference| with average ranks for ties, W+ and W− the rank sums
/// of the positive and negative ones. `None` for samples of different lengths, a NaN, or no
/// non-zero difference.
pub fn wilcoxon_signed_rank_detailed(a: &[f64], b: &[f64]) -> Option<Wilcoxon> {
    let d = differences(a, b)?;
    if d.iter().any(|x| x.is_nan()) {
        return None;
    }
    let n = d.len();
    let mut nonzero: Vec<f64> = d.iter().copied().filter(|&x| x != 0.0).collect();
    if nonzero.is_empty() {
        return None;
    }
    nonzero.sort_by(|x, y| x.abs().total_cmp(&y.abs()));
    let ranks = doubled_ranks(&nonzero);
    let plus2: u64 = nonzero.iter().zip(&ranks).filter(|(x, _)| **x > 0.0).map(|(_, r)| r).sum();
    let minus2: u64 = ranks.iter().sum::<u64>() - plus2;
    let statistic = plus2.min(minus2) as f64 / 2.0;
    let ties = tie_sizes(&nonzero);
    let tied = ties.iter().any(|&t| t > 1);
    let zeros = n - nonzero.len();
    let method = if n > 50 {
        WilcoxonMethod::Normal
    } else if !tied && zeros == 0 {
        WilcoxonMethod::Exact
    } else if n <= 13 {
        WilcoxonMethod::SignFlips
    } else {
        WilcoxonMethod::Normal
    };
    let m = nonzero.len();
    let (p, z) = match method {
        // The 2^m sign choices of the ranks: without ties (ranks 1..m) the exact distribution of
        // W+; with ties its distribution given those ranks. Zeros flip to themselves and change
        // no proportion.
        WilcoxonMethod::Exact | WilcoxonMethod::SignFlips => (tail_p(&rank_sum_counts(&ranks), plus2), None),
        WilcoxonMethod::Normal => {
            let mf = m as f64;
            let tie_term: f64 = ties.iter().map(|&t| (t as f64).powi(3) - t as f64).sum();
            let se = ((mf * (mf + 1.0) * (2.0 * mf + 1.0) - tie_term / 2.0) / 24.0).sqrt();
            let z = (plus2 as f64 / 2.0 - mf * (mf + 1.0) / 4.0) / se;
            if !z.is_finite() {
                return None;
            }
            (2.0 * Normal::standard().sf(z.abs()), Some(-z.abs()))
        }
    };
    Some(Wilcoxon { result: TestResult { statistic, p, df: None }, method, nonzero: m, z })
}

/// Twice the average ranks (whole numbers) of values sorted by absolute value.
fn doubled_ranks(sorted: &[f64]) -> Vec<u64> {
    let mut out = Vec::with_capacity(sorted.len());
    for size in tie_sizes(sorted) {
        // A group at positions i..j (0-based) shares the ranks i+1..=j, average (i+1+j)/2.
        let i = out.len() as u64;
        out.extend(std::iter::repeat_n(2 * i + 1 + size as u64, size));
    }
    out
}

/// The sizes of the runs of equal absolute values in values sorted by absolute value.
fn tie_sizes(sorted: &[f64]) -> Vec<usize> {
    sorted.chunk_by(|x, y| x.abs() == y.abs()).map(<[f64]>::len).collect()
}

/// How many of the 2ⁿ sign choices give each sum of positive `ranks` (index = sum).
fn rank_sum_counts(ranks: &[u64]) -> Vec<u64> {
    let total: u64 = ranks.iter().sum();
    let mut counts = vec![0u64; total as usize + 1];
    counts[0] = 1;
    let mut reach = 0usize;
    for &r in ranks {
        let r = r as usize;
        for s in (0..=reach).rev() {
            counts[s + r] += counts[s];
        }
        reach += r;
    }
    counts
}

/// The two-sided p-value of an observed sum under `counts`: 2 min(P(S ≤ s), P(S ≥ s)), at most 1.
fn tail_p(counts: &[u64], observed: u64) -> f64 {
    let s = (observed as usize).min(counts.len() - 1);
    let all: u64 = counts.iter().sum();
    let low: u64 = counts[..=s].iter().sum();
    let high: u64 = counts[s..].iter().sum();
    (2.0 * low.min(high) as f64 / all as f64).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::stats::testdata::{A10, A20, AT, B10, B20, BT, generated};

    fn close(a: f64, b: f64, rel: f64) {
        assert!((a - b).abs() <= rel * b.abs(), "{a} vs {b}");
    }

    fn check(a: &[f64], b: &[f64], method: WilcoxonMethod, statistic: f64, p: f64) {
        let w = wilcoxon_signed_rank_detailed(a, b).unwrap();
        assert_eq!(w.method, method);
        assert_eq!(w.result.statistic, statistic);
        close(w.result.p, p, 1e-9);
        // The test is symmetric in its samples.
        assert_eq!(wilcoxon_signed_rank(b, a), Some(w.result));
    }

    // SciPy 1.17.1: r = stats.wilcoxon(a, b); r.statistic, r.pvalue (defaults), and which
    // method `auto` took, found by comparing with method='exact' / 'asymptotic' /
    // stats.PermutationMethod():
    //   A10, B10     → 2.0, 0.005859375            (exact; asymptotic would give 0.009344113002204883)
    //   AT, BT       → 3.0, 0.03125                (permutation; exact would give 0.0390625)
    //   A20, B20     → 15.0, 0.0019338237506155874 (asymptotic, zstatistic −3.1002116936304036)
    //   gen(50)      → 571.0, 0.5272794190915597   (exact)
    //   gen(60)      → 836.0, 0.5608586208294731   (asymptotic)
    #[test]
    fn signed_rank_matches_scipy() {
        check(&A10, &B10, WilcoxonMethod::Exact, 2.0, 0.005859375);
        check(&AT, &BT, WilcoxonMethod::SignFlips, 3.0, 0.03125);
        check(&A20, &B20, WilcoxonMethod::Normal, 15.0, 0.0019338237506155874);
        close(wilcoxon_signed_rank_detailed(&A20, &B20).unwrap().z.unwrap(), -3.1002116936304036, 1e-9);
        let (a, b) = generated(50);
        check(&a, &b, WilcoxonMethod::Exact, 571.0, 0.5272794190915597);
        let (a, b) = generated(60);
        check(&a, &b, WilcoxonMethod::Normal, 836.0, 0.5608586208294731);
    }

    #[test]
    fn ranks_average_ties_and_degenerate_pairs_have_no_test() {
        assert_eq!(doubled_ranks(&[1.0, -2.0, 2.0, 2.0, 3.0]), vec![2, 6, 6, 6, 10]);
        assert_eq!(rank_sum_counts(&[1, 2, 3]), vec![1, 1, 1, 2, 1, 1, 1]);
        assert!(wilcoxon_signed_rank(&[1.0, 2.0], &[1.0, 2.0]).is_none());
        assert!(wilcoxon_signed_rank(&[1.0, 2.0], &[1.0]).is_none());
        assert!(wilcoxon_signed_rank(&[f64::NAN, 2.0], &[1.0, 1.0]).is_none());
        // One pair: W+ = 1 of the two equally likely sums, p = 1.
        assert_eq!(wilcoxon_signed_rank(&[2.0], &[1.0]), Some(TestResult { statistic: 0.0, p: 1.0, df: None }));
    }
}
