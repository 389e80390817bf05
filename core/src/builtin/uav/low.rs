//! The fuel-low test (REFERENCE-SIM §3) as one comparison a step: for each UAV kind (altitude
//! and depletion) and cell, the least fuel at which the UAV is not low there, computed once per
//! world. The test's arithmetic (a division, a square, the altitude's square) sat on the path
//! from the UAV's fuel to its decision.

use super::TaskSpec;

/// Whether a UAV with this `depletion` and `fuel` is low when its nearest depot is `nearest`
/// away (squared, the altitude's square included): the rule itself.
#[inline(always)]
pub(crate) fn low(fuel: f64, depletion: f64, nearest: f64) -> bool {
    // Division is slow in the step loop and depletion is almost always 1.
    let margin = if depletion == 1.0 { fuel } else { fuel / depletion } - 5.0;
    !(margin >= 0.0 && margin * margin > nearest)
}

/// The least fuel from which [`low`] fails, so that `low(fuel) == below(fuel, not_low_from)`
/// for every fuel. For a positive finite depletion each step of the rule is a rounded operation
/// that never decreases as the fuel grows (the quotient, the difference, and the square of a
/// margin that is not negative), so the fuels it fails for are those from one value on, found
/// by bisection over the ordered bits of the positive numbers. NaN when the depletion is no
/// positive finite number or no fuel is enough (no depot): then the step computes the rule.
pub(crate) fn not_low_from(depletion: f64, nearest: f64) -> f64 {
    if !(depletion.is_finite() && depletion > 0.0) || low(f64::INFINITY, depletion, nearest) {
        return f64::NAN;
    }
    // Not enough at 0 (a margin of -5), enough at ∞.
    super::features::least_fuel_where(|fuel| !low(fuel, depletion, nearest))
}

/// [`low`] read against its threshold [`not_low_from`] (not NaN): the fuel is below it, or NaN.
#[inline(always)]
pub(crate) fn below(fuel: f64, not_low_from: f64) -> bool {
    fuel < not_low_from || fuel.is_nan()
}

/// Table entries at most: past it a world keeps one table of NaN and every step computes.
const BUDGET: usize = 1 << 18;

/// The thresholds of every UAV kind of a spec, one table of `cells` entries (in the cell
/// table's order) after another, and where each task's UAVs find theirs.
#[derive(Clone, Debug)]
pub(crate) struct LowTable {
    from: Vec<f64>,
    /// Per task, per UAV: the first entry of its kind's table.
    bases: Vec<Vec<usize>>,
}

impl LowTable {
    /// `depot_d2(i)`: the squared distance in the plane from cell `i` to its nearest depot.
    pub(crate) fn new(tasks: &[TaskSpec], cells: usize, depot_d2: impl Fn(usize) -> f64) -> Self {
        let mut kinds: Vec<(i32, u64)> = Vec::new();
        let bases = tasks
            .iter()
            .map(|t| {
                t.uavs
                    .iter()
                    .map(|u| {
                        let kind = (u.z, u.depletion.to_bits());
                        let k = kinds.iter().position(|&k| k == kind).unwrap_or_else(|| {
                            kinds.push(kind);
                            kinds.len() - 1
                        });
                        k * cells
                    })
                    .collect()
            })
            .collect();
        if kinds.len().saturating_mul(cells) > BUDGET {
            let bases = tasks.iter().map(|t| vec![0; t.uavs.len()]).collect();
            return Self { from: vec![f64::NAN; cells], bases };
        }
        let mut from = Vec::with_capacity(kinds.len() * cells);
        for &(z, depletion) in &kinds {
            // As the step adds it: the altitude's square in wrapping integer arithmetic.
            let z2 = f64::from(z.wrapping_mul(z));
            // Cells at the same distance share a threshold: one search per distance.
            let mut found = std::collections::BTreeMap::new();
            from.extend((0..cells).map(|i| {
                let nearest = depot_d2(i) + z2;
                *found.entry(nearest.to_bits()).or_insert_with(|| not_low_from(f64::from_bits(depletion), nearest))
            }));
        }
        Self { from, bases }
    }

    /// The first entry of the table of UAV `k` of task `task`.
    pub(crate) fn base(&self, task: usize, k: usize) -> usize {
        self.bases.get(task).and_then(|b| b.get(k)).copied().unwrap_or(0)
    }

    /// The threshold at entry `i` (NaN past the tables).
    #[inline(always)]
    pub(crate) fn get(&self, i: usize) -> f64 {
        self.from.get(i).copied().unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert, prop_assert_eq, proptest};

    proptest! {
        #[test]
        fn the_threshold_is_the_rule(
            simple in 0usize..7, depletion_bits in 1u64..0x7FF0_0000_0000_0000,
            d2 in 0i32..20_000, z in -3i32..4, offset in -4i64..5, share in 0.0f64..3.0,
        ) {
            // Any positive finite depletion, and everyday ones.
            let depletion = [f64::from_bits(depletion_bits), 1.0, 0.5, 2.0, 1.3, 1e-300, 1e300][simple];
            let nearest = f64::from(d2) + f64::from(z * z);
            let from = not_low_from(depletion, nearest);
            prop_assert!(from > 0.0 || from.is_nan());
            let near = if from.is_nan() { 1.0 } else { f64::from_bits((from.to_bits() as i64 + offset) as u64) };
            let guess = depletion * (5.0 + nearest.sqrt());
            for fuel in [near, guess, guess * share, 0.0, -0.0, -1.0, f64::INFINITY, f64::NAN, 5.0 * depletion] {
                let want = low(fuel, depletion, nearest);
                let got = if from.is_nan() { want } else { below(fuel, from) };
                prop_assert_eq!(got, want, "fuel {} depletion {} nearest {}", fuel, depletion, nearest);
            }
        }
    }

    #[test]
    fn without_a_threshold_the_rule_is_computed() {
        for depletion in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(not_low_from(depletion, 4.0).is_nan());
        }
        // No depot: no fuel is enough.
        assert!(not_low_from(1.0, f64::INFINITY).is_nan());
        // One step from a depot at depletion 1: more than 6 fuel is enough (margin² > 1).
        let from = not_low_from(1.0, 1.0);
        assert!(low(6.0, 1.0, 1.0) && !low(from, 1.0, 1.0) && from > 6.0 && from < 6.000001);
    }
}
