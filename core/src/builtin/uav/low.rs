//! The fuel-low test (REFERENCE-SIM §3) as one comparison a step: for each UAV kind (altitude
//! and depletion) and each distance from a cell to its nearest depot, the least fuel at which
//! the UAV is not low there, computed once per world. The test's arithmetic (a division, a square, the altitude's square) sat on the path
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

/// A cell's entry's bit for "holds a depot"; the bits below it are its distance class.
pub(crate) const DEPOT: u32 = 1 << 31;

/// What the step reads of a cell, small enough to stay in the processor's nearest cache with
/// the UAVs' maps: per cell one word (whether it holds a depot, and which of the grid's
/// distinct distances to a nearest depot it has), and per UAV kind a threshold per distance
/// (273 distances on a 50 × 50 grid with depots at the corners, against 2,500 cells).
#[derive(Clone, Debug)]
pub(crate) struct LowTable {
    /// Per cell (in the cell table's order): [`DEPOT`] and the distance class.
    cells: Vec<u32>,
    /// Per UAV kind, one threshold per distance class.
    from: Vec<f64>,
    /// Per task, per UAV: the first entry of its kind's thresholds.
    bases: Vec<Vec<usize>>,
}

impl LowTable {
    /// `depot(i)`: the squared distance in the plane from cell `i` to its nearest depot, and
    /// whether the cell holds one.
    pub(crate) fn new(tasks: &[TaskSpec], cells: usize, depot: impl Fn(usize) -> (f64, bool)) -> Self {
        // The distinct distances, each the class of the cells at it.
        let mut classes = std::collections::BTreeMap::new();
        let mut distances = Vec::new();
        let mut entries: Vec<u32> = (0..cells)
            .map(|i| {
                let (d2, is_depot) = depot(i);
                let class = *classes.entry(d2.to_bits()).or_insert_with(|| {
                    distances.push(d2);
                    distances.len() - 1
                });
                (class as u32 & !DEPOT) | if is_depot { DEPOT } else { 0 }
            })
            .collect();
        let mut kinds: Vec<(i32, u64)> = Vec::new();
        let mut bases: Vec<Vec<usize>> = tasks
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
                        k * distances.len()
                    })
                    .collect()
            })
            .collect();
        if kinds.len().saturating_mul(distances.len()) > BUDGET || distances.len() > (DEPOT - 1) as usize {
            // One class of NaN: every step computes the rule.
            entries.iter_mut().for_each(|e| *e &= DEPOT);
            bases.iter_mut().flatten().for_each(|b| *b = 0);
            return Self { cells: entries, from: vec![f64::NAN], bases };
        }
        let mut from = Vec::with_capacity(kinds.len() * distances.len());
        for &(z, depletion) in &kinds {
            // As the step adds it: the altitude's square in wrapping integer arithmetic.
            let z2 = f64::from(z.wrapping_mul(z));
            from.extend(distances.iter().map(|&d2| not_low_from(f64::from_bits(depletion), d2 + z2)));
        }
        Self { cells: entries, from, bases }
    }

    /// The first threshold of UAV `k` of task `task`.
    pub(crate) fn base(&self, task: usize, k: usize) -> usize {
        self.bases.get(task).and_then(|b| b.get(k)).copied().unwrap_or(0)
    }

    /// Cell `i`'s entry (`None` past the table).
    #[inline(always)]
    pub(crate) fn cell(&self, i: usize) -> Option<u32> {
        self.cells.get(i).copied()
    }

    /// The threshold of a cell's `entry` for the UAV kind whose thresholds start at `base` (NaN
    /// past the tables).
    #[inline(always)]
    pub(crate) fn threshold(&self, base: usize, entry: u32) -> f64 {
        self.from.get(base.wrapping_add((entry & !DEPOT) as usize)).copied().unwrap_or(f64::NAN)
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

    proptest! {
        #[test]
        fn every_cell_reads_its_own_distance_s_threshold(
            distances in proptest::collection::vec((0u8..6, proptest::bool::ANY), 1..120),
            kinds in proptest::collection::vec((-2i32..3, 0usize..3), 1..5),
        ) {
            // Few distinct distances, shared by many cells (as on a grid), and UAVs of repeated
            // and distinct kinds in two tasks.
            let depot = |i: usize| {
                let (d, at) = distances[i];
                if at { (0.0, true) } else { (f64::from(d) * 1.5, false) }
            };
            let uav = |&(z, d): &(i32, usize)| super::super::UavStart {
                x: 0, y: 0, z, fuel: 10.0, grounded: false, max_fuel: 10.0, above_90_from: 9.0,
                refuel_rate: 1.0, depletion: [1.0, 0.5, 2.0][d], tag: None,
            };
            let task = |uavs: &[(i32, usize)]| TaskSpec {
                kind: super::super::TaskKind::Survey, time_steps: 5, uavs: uavs.iter().map(uav).collect(),
            };
            let tasks = [task(&kinds), task(&kinds[kinds.len() / 2..])];
            let table = LowTable::new(&tasks, distances.len(), depot);
            for (t, spec) in tasks.iter().enumerate() {
                for (k, u) in spec.uavs.iter().enumerate() {
                    for i in 0..distances.len() {
                        let entry = table.cell(i).expect("every cell has an entry");
                        let (d2, at) = depot(i);
                        prop_assert_eq!(entry & DEPOT != 0, at);
                        let got = table.threshold(table.base(t, k), entry);
                        let want = not_low_from(u.depletion, d2 + f64::from(u.z * u.z));
                        prop_assert!(got.to_bits() == want.to_bits(), "cell {} UAV {}: {} {}", i, k, got, want);
                    }
                }
            }
            prop_assert_eq!(table.cell(distances.len()), None);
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
