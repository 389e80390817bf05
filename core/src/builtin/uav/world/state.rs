//! The state a UAV decides in (REFERENCE-SIM §3), read from the tables of its cell.

use super::super::features;
use super::super::Uav;
use super::UavState;
use crate::ids::StateId;

impl Uav {
    /// The state a UAV decides in (REFERENCE-SIM §3) where it stands, its buffer holding
    /// `buffered` cells.
    #[inline(always)]
    pub(super) fn state_of(&self, u: &UavState, buffered: usize) -> StateId {
        let cell = self.cells.index(u.x, u.y);
        // The small table, not the cell facts: most steps read only whether the cell holds a
        // depot and the UAV kind's threshold at the cell's distance from one.
        let entry = self.low.cell(cell);
        let at_depot = entry.is_some_and(|e| e & super::super::low::DEPOT != 0);
        let not_low_from = entry.map_or(f64::NAN, |e| self.low.threshold(u.low_base, e));
        let low = if u.z == u.low_z && !not_low_from.is_nan() {
            super::super::low::below(u.fuel, not_low_from)
        } else {
            fuel_low(u, self.cells.at(cell).map_or(f64::INFINITY, |c| c.depot_d2))
        };
        features::state_id(low, u.grounded, at_depot, above_90(u), buffered)
    }
}

/// [`Uav::fuel_low`] of a UAV whose cell's nearest depot is `depot_d2` away (squared, in the plane).
#[inline(always)]
pub(super) fn fuel_low(u: &UavState, depot_d2: f64) -> bool {
    super::super::low::low(u.fuel, u.depletion, depot_d2 + f64::from(u.z * u.z))
}

/// Whether the UAV's fuel is above 90 % of its maximum: `fuel / max_fuel > 0.9`, read as a
/// comparison with the least fuel for which it holds ([`super::super::features::above_90_from`]): the division sat on
/// the path from the UAV's fuel to its decision.
#[inline(always)]
fn above_90(u: &UavState) -> bool {
    if u.above_90_from.is_nan() { u.fuel / u.max_fuel > 0.9 } else { u.fuel >= u.above_90_from }
}
