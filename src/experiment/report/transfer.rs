//! Transfer of CLL against LL on the final layer's own subtask, from run-averaged curves, with
//! 95 % bootstrap intervals over runs. Every metric but the transfer regret is a function of per-run
//! values (a run's first score, the mean of its last tenth, its area), since the run-averaged
//! curve's first value, tail mean and area are the means of the runs' own; so the runs are
//! resampled (pairs when the conditions are paired on run seed, each condition on its own
//! otherwise) and those values recomputed.

use super::compare::{Sample, bootstrap_interval, design_of};
use super::tables::{ConditionReport, Transfer};
use crate::metrics::stats::{self, BootstrapMethod};

/// The final layer's own-subtask curve of a condition over that layer's episodes.
fn final_layer_curve(c: &ConditionReport) -> Option<&[f64]> {
    let curve = &c.mean_curve.iter().find(|(id, _)| *id == c.final_subtask)?.1;
    let start = c.layer_lengths.iter().rev().skip(1).sum::<u64>() as usize;
    curve.get(start..)
}

/// Per run of a condition, over the first `n` episodes of its final layer: (first score, mean
/// of the last `tail`, area), and the runs' seeds.
struct PerRun {
    first: Vec<f64>,
    tail: Vec<f64>,
    area: Vec<f64>,
    seeds: Vec<u64>,
}

fn per_run(c: &ConditionReport, n: usize, tail: usize) -> PerRun {
    let mut out = PerRun { first: Vec::new(), tail: Vec::new(), area: Vec::new(), seeds: Vec::new() };
    for (seed, curve) in c.final_layer_runs.iter().filter(|(_, curve)| curve.len() >= n) {
        let curve = &curve[..n];
        out.first.push(curve[0]);
        out.tail.push(stats::mean(&curve[n - tail..]));
        out.area.push(curve.iter().sum());
        out.seeds.push(*seed);
    }
    out
}

pub(super) fn transfer(
    cll: &ConditionReport,
    ll: &ConditionReport,
    max: f64,
    method: BootstrapMethod,
) -> Option<Transfer> {
    let (a, b) = (final_layer_curve(cll)?, final_layer_curve(ll)?);
    let n = a.len().min(b.len());
    if n == 0 {
        return None;
    }
    let (a, b) = (&a[..n], &b[..n]);
    let tail = (n / 10).max(1);
    let area = |x: &[f64]| x.iter().sum::<f64>();
    let (area_cll, area_ll) = (area(a), area(b));
    let possible = max * n as f64 - area_ll;
    let (x, y) = (per_run(cll, n, tail), per_run(ll, n, tail));
    let design = design_of(&Sample { values: &x.area, seeds: &x.seeds }, &Sample { values: &y.area, seeds: &y.seeds });
    let difference = |a: &[f64], b: &[f64]| stats::mean(a) - stats::mean(b);
    let ratio = |a: &[f64], b: &[f64]| {
        let ll = stats::mean(b);
        if ll != 0.0 { (stats::mean(a) - ll) / ll } else { f64::NAN }
    };
    let calibrated = |a: &[f64], b: &[f64]| {
        let room = max * n as f64 - stats::mean(b);
        if room > 0.0 { (stats::mean(a) - stats::mean(b)) / room } else { f64::NAN }
    };
    Some(Transfer {
        cll: cll.condition.clone(),
        ll: ll.condition.clone(),
        jumpstart: a[0] - b[0],
        asymptotic: stats::mean(&a[n - tail..]) - stats::mean(&b[n - tail..]),
        area_cll,
        area_ll,
        transfer_ratio: if area_ll != 0.0 { (area_cll - area_ll) / area_ll } else { f64::NAN },
        transfer_regret: a.iter().zip(b).map(|(x, y)| (y - x).max(0.0)).sum::<f64>() / n as f64,
        calibrated_transfer_ratio: if possible > 0.0 { (area_cll - area_ll) / possible } else { f64::NAN },
        design,
        jumpstart_95: bootstrap_interval(design, method, &x.first, &y.first, difference),
        asymptotic_95: bootstrap_interval(design, method, &x.tail, &y.tail, difference),
        transfer_ratio_95: bootstrap_interval(design, method, &x.area, &y.area, ratio),
        calibrated_transfer_ratio_95: bootstrap_interval(design, method, &x.area, &y.area, calibrated),
    })
}
