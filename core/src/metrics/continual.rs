//! The continual-learning metrics of the layer-end score matrix, as that field reports them:
//! average accuracy, backward and forward transfer (Lopez-Paz & Ranzato 2017, "Gradient Episodic
//! Memory for Continual Learning", §5), and per-task forgetting (Chaudhry et al. 2018,
//! "Riemannian Walk for Incremental Learning", §4). Each layer is a task; docs/continual.md
//! defines every number.

use serde::{Deserialize, Serialize};

/// The metrics of one run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContinualMetrics {
    /// Mean over layers of the layer's subtask at the end of the run.
    pub average_accuracy: f64,
    /// Mean over all layers but the last of (final score − score at the layer's own end).
    pub bwt: Option<f64>,
    /// Mean over all layers but the first of (score at the previous layer's end − baseline).
    pub fwt: Option<f64>,
    /// Per layer but the last: best score at or after its own end (before the final one) minus
    /// the final score; `None` for the last layer.
    pub forgetting: Vec<Option<f64>>,
    /// Mean of `forgetting` over all layers but the last.
    pub average_forgetting: Option<f64>,
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The metrics of `r`, where `r[j][i]` is layer `i`'s subtask scored at the end of layer `j`
/// (a square matrix, one row per layer end reached), and `baseline[i]` that subtask's score
/// before it was trained on.
pub fn continual_metrics(r: &[Vec<f64>], baseline: &[f64]) -> ContinualMetrics {
    let t = r.len();
    let Some(last) = r.last() else { return ContinualMetrics::default() };
    let earlier = t.saturating_sub(1);
    let backward: Vec<f64> = (0..earlier).map(|i| last[i] - r[i][i]).collect();
    let forward: Vec<f64> = (1..t).map(|i| r[i - 1][i] - baseline.get(i).copied().unwrap_or(0.0)).collect();
    let forgetting: Vec<Option<f64>> = (0..t)
        .map(|i| {
            (i < earlier).then(|| {
                let best = (i..earlier).map(|j| r[j][i]).fold(f64::NEG_INFINITY, f64::max);
                best - last[i]
            })
        })
        .collect();
    let forgot: Vec<f64> = forgetting.iter().flatten().copied().collect();
    ContinualMetrics {
        average_accuracy: mean(&last[..t]).unwrap_or(0.0),
        bwt: mean(&backward),
        fwt: if baseline.len() >= t { mean(&forward) } else { None },
        forgetting,
        average_forgetting: mean(&forgot),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_worked_example() {
        // Three tasks; task 1 is learned, then partly forgotten and partly relearned.
        let r = vec![vec![0.9, 0.2, 0.1], vec![0.5, 0.8, 0.3], vec![0.6, 0.7, 0.9]];
        let m = continual_metrics(&r, &[0.0, 0.1, 0.1]);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(m.average_accuracy, (0.6 + 0.7 + 0.9) / 3.0));
        assert!(close(m.bwt.unwrap(), ((0.6 - 0.9) + (0.7 - 0.8)) / 2.0));
        assert!(close(m.fwt.unwrap(), ((0.2 - 0.1) + (0.3 - 0.1)) / 2.0));
        // Task 1's best before the end is 0.9 (at its own end), task 2's 0.8.
        assert!(close(m.forgetting[0].unwrap(), 0.3) && close(m.forgetting[1].unwrap(), 0.1));
        assert_eq!(m.forgetting[2], None);
        assert!(close(m.average_forgetting.unwrap(), 0.2));
        let one = continual_metrics(&[vec![0.4]], &[0.0]);
        assert_eq!((one.bwt, one.fwt, one.average_forgetting), (None, None, None));
        assert_eq!(one.average_accuracy, 0.4);
    }
}
