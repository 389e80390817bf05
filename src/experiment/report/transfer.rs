//! Transfer of CLL against LL on the final layer's own subtask, from run-averaged curves.

use super::tables::{ConditionReport, Transfer};
use crate::metrics::stats;

/// The final layer's own-subtask curve of a condition over that layer's episodes.
fn final_layer_curve(c: &ConditionReport) -> Option<&[f64]> {
    let curve = &c.mean_curve.iter().find(|(id, _)| *id == c.final_subtask)?.1;
    let start = c.layer_lengths.iter().rev().skip(1).sum::<u64>() as usize;
    curve.get(start..)
}

pub(super) fn transfer(cll: &ConditionReport, ll: &ConditionReport, max: f64) -> Option<Transfer> {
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
    })
}
