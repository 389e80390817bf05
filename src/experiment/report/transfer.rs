//! Transfer of CLL against LL on the final layer's own subtask, with 95 % bootstrap intervals
//! over runs. Each run's final layer is taken from its own start (a layer that halted early
//! moves it), every run counts, and the runs are paired on the seeds they share, as the
//! comparisons are. The runs are compared over the longest final layer among them: a final
//! layer that halted before holds its last score (the score it halted at) to the end. Every
//! metric but the transfer regret is a function of per-run values (a run's first score, the
//! mean of its last tenth, its area), since the run-averaged curve's first value, tail mean and
//! area are the means of the runs' own; so the runs are resampled and those values recomputed.

use super::intervals::{self, NoInterval, keep};
use super::pairing::pair;
use super::tables::{ConditionReport, Design, Transfer};
use crate::metrics::stats::{self, BootstrapMethod};

/// A run's final layer over `episodes`, its last score held where it halted before.
fn held(curve: &[f64], episodes: usize) -> Vec<f64> {
    let mut out: Vec<f64> = curve.iter().copied().take(episodes).collect();
    let last = out.last().copied().unwrap_or(0.0);
    out.resize(episodes, last);
    out
}

/// Per run: (first score, mean of the last `tail`, area) of its held curve.
struct PerRun {
    first: Vec<f64>,
    tail: Vec<f64>,
    area: Vec<f64>,
}

fn per_run(curves: &[Vec<f64>], tail: usize) -> PerRun {
    let n = curves.first().map_or(0, Vec::len);
    PerRun {
        first: curves.iter().map(|c| c[0]).collect(),
        tail: curves.iter().map(|c| stats::mean(&c[n - tail..])).collect(),
        area: curves.iter().map(|c| c.iter().sum()).collect(),
    }
}

/// The mean curve of runs' curves of one length.
fn mean_curve(curves: &[Vec<f64>], n: usize) -> Vec<f64> {
    (0..n).map(|g| curves.iter().map(|c| c[g]).sum::<f64>() / curves.len() as f64).collect()
}

pub(super) fn transfer(
    cll: &ConditionReport,
    ll: &ConditionReport,
    max: f64,
    method: BootstrapMethod,
) -> Option<Transfer> {
    let runs = |c: &ConditionReport| -> (Vec<u64>, Vec<Vec<f64>>) {
        c.final_layer_runs.iter().filter(|(_, curve)| !curve.is_empty()).map(|(s, c)| (*s, c.clone())).unzip()
    };
    let ((seeds_a, curves_a), (seeds_b, curves_b)) = (runs(cll), runs(ll));
    let pairing = pair(&seeds_a, curves_a.len(), &seeds_b, curves_b.len());
    let (curves_a, curves_b) = match pairing.design {
        Design::PairedOnRunSeed => pairing.apply(&curves_a, &curves_b),
        Design::Unpaired => (curves_a, curves_b),
    };
    let n = curves_a.iter().chain(&curves_b).map(Vec::len).max()?;
    if n == 0 || curves_a.is_empty() || curves_b.is_empty() {
        return None;
    }
    let halted_runs = curves_a.iter().chain(&curves_b).filter(|c| c.len() < n).count();
    let hold = |curves: &[Vec<f64>]| curves.iter().map(|c| held(c, n)).collect::<Vec<_>>();
    let (curves_a, curves_b) = (hold(&curves_a), hold(&curves_b));
    let (a, b) = (mean_curve(&curves_a, n), mean_curve(&curves_b, n));
    let tail = (n / 10).max(1);
    let area = |x: &[f64]| x.iter().sum::<f64>();
    let (area_cll, area_ll) = (area(&a), area(&b));
    let possible = max * n as f64 - area_ll;
    let (x, y) = (per_run(&curves_a, tail), per_run(&curves_b, tail));
    let design = pairing.design;
    let difference = |a: &[f64], b: &[f64]| stats::mean(a) - stats::mean(b);
    let ratio = |a: &[f64], b: &[f64]| {
        let ll = stats::mean(b);
        if ll != 0.0 { (stats::mean(a) - ll) / ll } else { f64::NAN }
    };
    let calibrated = |a: &[f64], b: &[f64]| {
        let room = max * n as f64 - stats::mean(b);
        if room > 0.0 { (stats::mean(a) - stats::mean(b)) / room } else { f64::NAN }
    };
    let mut no_interval = NoInterval::new();
    let mut interval = |field, a: &[f64], b: &[f64], f: &dyn Fn(&[f64], &[f64]) -> f64| {
        keep(&mut no_interval, field, intervals::two_sample(design, method, a, b, f))
    };
    let jumpstart_95 = interval("jumpstart_95", &x.first, &y.first, &difference);
    let asymptotic_95 = interval("asymptotic_95", &x.tail, &y.tail, &difference);
    let transfer_ratio_95 = interval("transfer_ratio_95", &x.area, &y.area, &ratio);
    let calibrated_transfer_ratio_95 = interval("calibrated_transfer_ratio_95", &x.area, &y.area, &calibrated);
    Some(Transfer {
        cll: cll.condition.clone(),
        ll: ll.condition.clone(),
        jumpstart: a[0] - b[0],
        asymptotic: stats::mean(&a[n - tail..]) - stats::mean(&b[n - tail..]),
        area_cll,
        area_ll,
        transfer_ratio: if area_ll != 0.0 { (area_cll - area_ll) / area_ll } else { f64::NAN },
        transfer_regret: a.iter().zip(&b).map(|(x, y)| (y - x).max(0.0)).sum::<f64>() / n as f64,
        calibrated_transfer_ratio: if possible > 0.0 { (area_cll - area_ll) / possible } else { f64::NAN },
        design,
        design_words: pairing.words(),
        n_cll: pairing.n_a,
        n_ll: pairing.n_b,
        n_pairs: pairing.n_pairs(),
        episodes: n,
        halted_runs,
        jumpstart_95,
        asymptotic_95,
        transfer_ratio_95,
        calibrated_transfer_ratio_95,
        no_interval_because: no_interval,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_final_layer_that_halted_holds_its_last_score() {
        assert_eq!(held(&[1.0, 3.0], 4), [1.0, 3.0, 3.0, 3.0]);
        assert_eq!(held(&[1.0, 2.0, 3.0], 3), [1.0, 2.0, 3.0]);
    }
}
