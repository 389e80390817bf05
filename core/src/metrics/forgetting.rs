//! Forgetting metrics of score curves, as the reference simulator defines them
//! (REFERENCE-SIM §10.2).
//!
//! `P_l(g)` is the score of layer `l`'s subtask after episode `g`. Weights: one layer gets weight 1;
//! otherwise the final layer gets `a` and every other layer `(1 - a) / (L - 1)`, with `a = 1/L`
//! ("Even") or `a = 0.5` ("50"). `M_l(g)` is the best of `P_l` before `g`.
//! PD(g) = P_last(g) - P_last(g-1); DFM(g) = Σ w_l (P_l(g) - P_l(g-1)); MFM(g) = Σ w_l (P_l(g) - M_l(g));
//! all three are 0 at g = 0.

use serde::{Deserialize, Serialize};

/// Per-episode forgetting series.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ForgettingSeries {
    pub pd: Vec<f64>,
    pub dfm_even: Vec<f64>,
    pub mfm_even: Vec<f64>,
    pub dfm_50: Vec<f64>,
    pub mfm_50: Vec<f64>,
}

/// Mean and population standard deviation of a series.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeanSd {
    pub mean: f64,
    pub sd: f64,
}

impl MeanSd {
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        Self { mean, sd: var.sqrt() }
    }
}

/// Every series' mean and population SD over generations: what the reference simulator prints
/// as "AVG X" / "STD X".
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ForgettingSummary {
    pub pd: MeanSd,
    pub dfm_even: MeanSd,
    pub mfm_even: MeanSd,
    pub dfm_50: MeanSd,
    pub mfm_50: MeanSd,
}

impl ForgettingSummary {
    /// The five metrics by their printed names, in the reference's order.
    pub fn named(&self) -> [(&'static str, MeanSd); 5] {
        let values = [self.pd, self.dfm_even, self.mfm_even, self.dfm_50, self.mfm_50];
        std::array::from_fn(|i| (METRIC_NAMES[i], values[i]))
    }

    pub fn of(f: &ForgettingSeries) -> Self {
        Self {
            pd: MeanSd::of(&f.pd),
            dfm_even: MeanSd::of(&f.dfm_even),
            mfm_even: MeanSd::of(&f.mfm_even),
            dfm_50: MeanSd::of(&f.dfm_50),
            mfm_50: MeanSd::of(&f.mfm_50),
        }
    }
}

/// The metrics' printed names, in the reference's order (the fields' order).
pub const METRIC_NAMES: [&str; 5] = ["PD", "DFM Even", "MFM Even", "DFM 50", "MFM 50"];

impl ForgettingSeries {}

/// The average over runs of per-run curves `run[k][g]` (every run of one shape): the
/// run-averaged curves the forgetting metrics are taken on, and how far each episode's mean may
/// be off (the half-width of its 95 % t interval over runs, for the figures' bands).
#[derive(Clone, Debug, Default)]
pub struct CurveMean {
    sums: Vec<Vec<f64>>,
    squares: Vec<Vec<f64>>,
    runs: usize,
}

impl CurveMean {
    pub fn add<S: AsRef<[f64]>>(&mut self, run: &[S]) {
        if self.runs == 0 {
            self.sums = run.iter().map(|c| vec![0.0; c.as_ref().len()]).collect();
            self.squares = self.sums.clone();
        }
        for ((sum, square), curve) in self.sums.iter_mut().zip(&mut self.squares).zip(run) {
            for ((s, q), v) in sum.iter_mut().zip(square.iter_mut()).zip(curve.as_ref()) {
                *s += v;
                *q += v * v;
            }
        }
        self.runs += 1;
    }

    pub fn runs(&self) -> usize {
        self.runs
    }

    /// Per curve and episode, t₀.₉₇₅(n − 1) · sd / √n over the runs; 0 below two runs.
    pub fn half_width_95(&self) -> Vec<Vec<f64>> {
        use statrs::distribution::{ContinuousCDF, StudentsT};
        let n = self.runs as f64;
        let t = StudentsT::new(0.0, 1.0, n - 1.0).map_or(0.0, |d| d.inverse_cdf(0.975));
        self.sums
            .iter()
            .zip(&self.squares)
            .map(|(sum, square)| {
                sum.iter()
                    .zip(square)
                    .map(|(s, q)| {
                        if self.runs < 2 {
                            return 0.0;
                        }
                        let variance = ((q - s * s / n) / (n - 1.0)).max(0.0);
                        t * (variance / n).sqrt()
                    })
                    .collect()
            })
            .collect()
    }

    /// The mean curves (none when no run was added).
    pub fn mean(self) -> Vec<Vec<f64>> {
        let n = self.runs.max(1) as f64;
        self.sums.into_iter().map(|s| s.into_iter().map(|v| v / n).collect()).collect()
    }
}

fn weights(layers: usize, final_weight: f64) -> Vec<f64> {
    if layers <= 1 {
        return vec![1.0; layers];
    }
    let other = (1.0 - final_weight) / (layers - 1) as f64;
    (0..layers).map(|l| if l + 1 == layers { final_weight } else { other }).collect()
}

/// The forgetting series of per-layer score curves `p[l][g]` (all of one length).
pub fn forgetting_series<S: AsRef<[f64]>>(p: &[S]) -> ForgettingSeries {
    let mut out = ForgettingSeries::default();
    for row in forgetting_rows(p) {
        let [pd, dfm_even, mfm_even, dfm_50, mfm_50] = row;
        out.pd.push(pd);
        out.dfm_even.push(dfm_even);
        out.mfm_even.push(mfm_even);
        out.dfm_50.push(dfm_50);
        out.mfm_50.push(mfm_50);
    }
    out
}

/// The forgetting series of `p[l][g]` one generation at a time, each row the five metrics in
/// [`METRIC_NAMES`] order, computed as they are asked for: a table's metrics without holding
/// their series.
pub fn forgetting_rows<S: AsRef<[f64]>>(p: &[S]) -> impl Iterator<Item = [f64; 5]> + '_ {
    let layers = p.len();
    let generations = p.first().map_or(0, |s| s.as_ref().len());
    let even = weights(layers, 1.0 / layers.max(1) as f64);
    let half = weights(layers, 0.5);
    let mut best: Vec<f64> = p.iter().map(|s| s.as_ref().first().copied().unwrap_or(0.0)).collect();
    let (mut delta, mut below) = (vec![0.0; layers], vec![0.0; layers]);
    (0..generations).map(move |g| {
        if g == 0 {
            return [0.0; 5];
        }
        for (l, s) in p.iter().enumerate() {
            let s = s.as_ref();
            best[l] = best[l].max(s[g - 1]);
            delta[l] = s[g] - s[g - 1];
            below[l] = s[g] - best[l];
        }
        let dot = |w: &[f64], x: &[f64]| w.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        [
            delta.last().copied().unwrap_or(0.0),
            dot(&even, &delta),
            dot(&even, &below),
            dot(&half, &delta),
            dot(&half, &below),
        ]
    })
}

impl ForgettingSummary {
    /// The summary of the series `rows` gives (called twice: the means, then the deviations
    /// from them), equal to [`ForgettingSummary::of`] the series bit for bit without holding
    /// them: the same sums in the same order.
    pub fn of_rows<I: Iterator<Item = [f64; 5]>>(rows: impl Fn() -> I) -> Self {
        // The sum of no values as `Iterator::sum` starts it, so every sum below is the same fold.
        let zero: f64 = std::iter::empty::<f64>().sum();
        let (mut sums, mut n) = ([zero; 5], 0usize);
        for row in rows() {
            for (sum, v) in sums.iter_mut().zip(row) {
                *sum += v;
            }
            n += 1;
        }
        if n == 0 {
            return Self::default();
        }
        let count = n as f64;
        let means = sums.map(|s| s / count);
        let mut squares = [zero; 5];
        for row in rows() {
            for ((square, v), mean) in squares.iter_mut().zip(row).zip(means) {
                *square += (v - mean).powi(2);
            }
        }
        let m = |k: usize| MeanSd { mean: means[k], sd: (squares[k] / count).sqrt() };
        Self { pd: m(0), dfm_even: m(1), mfm_even: m(2), dfm_50: m(3), mfm_50: m(4) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // SciPy 1.17.1: stats.t.ppf(0.975, 2) * np.std([0.2, 0.4, 0.9], ddof=1) / np.sqrt(3)
    //   → 0.8956685895029599
    #[test]
    fn curve_bands_are_t_intervals_over_runs() {
        let mut m = CurveMean::default();
        for v in [0.2, 0.4, 0.9] {
            m.add(&[vec![v, 1.0]]);
        }
        let h = m.half_width_95();
        assert!((h[0][0] - 0.8956685895029599).abs() < 1e-9, "{h:?}");
        assert_eq!(h[0][1], 0.0);
        let mut one = CurveMean::default();
        one.add(&[vec![0.5]]);
        assert_eq!(one.half_width_95(), vec![vec![0.0]]);
    }

    fn close(a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 5e-5, "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn the_worked_example_is_reproduced() {
        let p = vec![vec![0.0, 0.8, 0.3, 0.3, 0.6], vec![0.0, 0.0, 0.7, 0.4, 0.4], vec![0.0, 0.0, 0.1, 0.3, 0.5]];
        let f = forgetting_series(&p);
        close(&f.pd, &[0.0, 0.0, 0.1, 0.2, 0.2]);
        close(&f.dfm_even, &[0.0, 0.2667, 0.1, -0.0333, 0.1667]);
        close(&f.mfm_even, &[0.0, 0.2667, 0.1, -0.2, -0.1]);
        close(&f.dfm_50, &[0.0, 0.2, 0.1, 0.025, 0.175]);
        close(&f.mfm_50, &[0.0, 0.2, 0.1, -0.1, -0.025]);
    }

    /// With three layers our weights make DFM-50 = 3/4 DFM-Even + 1/4 PD in every generation,
    /// hence in the mean (the reference's printed means obey the same identity: a test of
    /// `experiment::check`).
    #[test]
    fn with_three_layers_the_50_weights_blend_even_and_final_only() {
        let even = weights(3, 1.0 / 3.0);
        let half = weights(3, 0.5);
        let final_only = [0.0, 0.0, 1.0];
        for l in 0..3 {
            assert!((half[l] - (0.75 * even[l] + 0.25 * final_only[l])).abs() < 1e-15);
        }
    }

    proptest::proptest! {
        /// PD and DFM are differences, so their means over all G generations (g = 0 included)
        /// telescope to (last - first) / G: the printed PD of §13.2 is fixed by the first and
        /// last generations' averages alone.
        #[test]
        fn mean_pd_and_dfm_telescope_and_dfm_50_is_a_blend(
            p in proptest::collection::vec(proptest::collection::vec(0.0f64..1.0, 12), 3),
        ) {
            let f = ForgettingSummary::of(&forgetting_series(&p));
            let g = 12.0;
            let span = |l: usize| p[l][11] - p[l][0];
            proptest::prop_assert!((f.pd.mean - span(2) / g).abs() < 1e-12);
            proptest::prop_assert!((f.dfm_even.mean - (span(0) + span(1) + span(2)) / (3.0 * g)).abs() < 1e-12);
            proptest::prop_assert!((f.dfm_50.mean - (0.75 * f.dfm_even.mean + 0.25 * f.pd.mean)).abs() < 1e-12);
            // The best of earlier generations is at least the previous one, so MFM <= DFM.
            let s = forgetting_series(&p);
            proptest::prop_assert!(s.mfm_even.iter().zip(&s.dfm_even).all(|(m, d)| *m <= d + 1e-12));
            proptest::prop_assert!(s.mfm_50.iter().zip(&s.dfm_50).all(|(m, d)| *m <= d + 1e-12));
        }
    }

    proptest::proptest! {
        /// The summary taken row by row is the one of the whole series, to the bit.
        #[test]
        fn the_summary_of_rows_is_the_summary_of_the_series(
            p in proptest::collection::vec(proptest::collection::vec(-1.0f64..1.0, 0..40), 1..5),
        ) {
            let g = p.iter().map(Vec::len).min().unwrap_or(0);
            let p: Vec<Vec<f64>> = p.into_iter().map(|mut c| { c.truncate(g); c }).collect();
            let whole = ForgettingSummary::of(&forgetting_series(&p));
            let rows = ForgettingSummary::of_rows(|| forgetting_rows(&p));
            for ((_, a), (_, b)) in whole.named().into_iter().zip(rows.named()) {
                proptest::prop_assert_eq!(a.mean.to_bits(), b.mean.to_bits());
                proptest::prop_assert_eq!(a.sd.to_bits(), b.sd.to_bits());
            }
        }
    }

    #[test]
    fn a_single_layer_has_weight_one() {
        let f = forgetting_series(&[vec![1.0, 3.0, 2.0]]);
        assert_eq!(f.dfm_even, vec![0.0, 2.0, -1.0]);
        assert_eq!(f.mfm_50, vec![0.0, 2.0, -1.0]);
    }

    #[test]
    fn curve_mean_averages_runs_point_by_point() {
        let mut m = CurveMean::default();
        m.add(&[vec![1.0, 2.0], vec![0.0, 0.0]]);
        m.add(&[[3.0, 4.0], [1.0, 2.0]]);
        assert_eq!(m.runs(), 2);
        assert_eq!(m.mean(), vec![vec![2.0, 3.0], vec![0.5, 1.0]]);
        assert!(CurveMean::default().mean().is_empty());
    }

    #[test]
    fn mean_sd_is_the_population_form() {
        let m = MeanSd::of(&[1.0, 3.0]);
        assert_eq!((m.mean, m.sd), (2.0, 1.0));
    }
}
