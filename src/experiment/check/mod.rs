//! `cll check`: the lab against the reference simulator's measured behaviour.
//!
//! - `policies`: the hand-written policies of REFERENCE-SIM §12 fact 16, 1,000 episodes per
//!   subtask, against the table's means.
//! - `reference`: the original configs `EA_4UAV_LL`, `EA_4UAV_CLL`, `QL_4UAV_LL`, `QL_4UAV_CLL`
//!   at 300 episodes a layer and 24 runs, against the layer-end means of §13.3, with a two-sample
//!   z score per cell, and the forgetting metrics of the run-averaged curves against the printed
//!   ones of §13.2 and §13.3.
//! - `forgetting`: the forgetting metrics of a table of per-episode averages, printed like the
//!   reference's "AVG X" / "STD X" lines, so that its `Avg` sheet can be checked against them.

mod command;
mod forgetting;
mod policies;
mod reference;

use crate::metrics::MeanSd;

pub(crate) use command::{
    ForgettingOptions, ReferenceOptions, forgetting_command, policies_command, reference_command,
};
pub(crate) use forgetting::forgetting_of;
pub use policies::{POLICY_BOUND, check_policies, hand_policies, policies_verdict};
pub use reference::{ForgettingComparison, REFERENCE_BOUND, ReferenceCheck, check_reference, forgetting_to_text};

/// A measured mean next to a reference mean.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Comparison {
    pub condition: String,
    pub row: String,
    pub subtask: &'static str,
    pub ours: MeanSd,
    pub reference: MeanSd,
    pub z: f64,
}

/// z of the difference of two means with population SDs over `n1` and `n2` samples; a
/// difference between two constant samples is infinite, no difference is 0.
pub(crate) fn two_sample_z(a: MeanSd, n1: f64, b: MeanSd, n2: f64) -> f64 {
    let se = (a.sd * a.sd / n1 + b.sd * b.sd / n2).sqrt();
    let diff = a.mean - b.mean;
    // Constant samples can show a rounding-sized SD; below 1e-9 it is no spread at all.
    if se > 1e-9 {
        diff / se
    } else if diff.abs() < 5e-6 {
        // Equal to the reference's printed precision (3 to 6 digits).
        0.0
    } else {
        diff.signum() * f64::INFINITY
    }
}

/// A comparison table as text, with the largest |z|.
pub(crate) fn comparisons_to_text(rows: &[Comparison], bound: f64) -> String {
    let mut out = format!(
        "{:<14} {:<8} {:<15} {:>17} {:>17} {:>8}\n",
        "condition", "row", "subtask", "ours mean (sd)", "reference", "z"
    );
    for r in rows {
        let flag = if r.z.abs() <= bound { "" } else { "  <-- outside" };
        out.push_str(&format!(
            "{:<14} {:<8} {:<15} {:>8.4} ({:.4}) {:>8.4} ({:.4}) {:>8.2}{flag}\n",
            r.condition, r.row, r.subtask, r.ours.mean, r.ours.sd, r.reference.mean, r.reference.sd, r.z
        ));
    }
    let worst = rows.iter().map(|r| r.z.abs()).fold(0.0, f64::max);
    let outside = rows.iter().filter(|r| r.z.abs() > bound).count();
    out.push_str(&format!("largest |z| {worst:.2}; {outside} of {} cells outside |z| <= {bound}\n", rows.len()));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_of_equal_constant_samples_is_zero() {
        let a = MeanSd { mean: 0.0, sd: 0.0 };
        assert_eq!(two_sample_z(a, 24.0, a, 24.0), 0.0);
        assert!(two_sample_z(MeanSd { mean: 0.1, sd: 0.0 }, 24.0, a, 24.0).is_infinite());
        let z = two_sample_z(MeanSd { mean: 0.5, sd: 0.1 }, 25.0, MeanSd { mean: 0.4, sd: 0.1 }, 25.0);
        assert!((z - 0.1 / (0.0008f64).sqrt()).abs() < 1e-12);
    }
}
