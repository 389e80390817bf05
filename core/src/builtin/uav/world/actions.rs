//! The actions of a UAV's decision (REFERENCE-SIM §4): the moves, take-off and landing, refuelling,
//! and `transmit`, which reaches the other UAVs' maps.

use super::super::features::{LAND, MOVE_TO_DEPOT, MOVE_TO_UNVISITED, NOP, REFUEL, TAKE_OFF};
use super::super::grid::{CellMap, step_toward};
use super::super::scan::find_unvisited;
use super::super::Uav;
use super::{CellBuffer, UavState};
use crate::ids::ActionId;
use crate::rng::Rng;

impl Uav {
    /// Every action but `transmit`, on the UAV alone: `on_depot` is whether its cell holds a
    /// depot.
    #[inline(always)]
    pub(super) fn act(&self, u: &mut UavState, map: &CellMap, action: ActionId, on_depot: bool, rng: &mut Rng) {
        match action {
            // A destination kept from an earlier step needs no search: the step toward it is
            // inlined, the search is not.
            MOVE_TO_UNVISITED => match u.destination {
                Some((tx, ty)) if !u.grounded => (u.x, u.y) = step_toward(u.x, u.y, tx, ty),
                Some(_) => {}
                None => self.move_to_unvisited(u, map, rng),
            },
            TAKE_OFF => u.grounded = false,
            LAND => u.grounded = true,
            NOP => u.destination = None,
            MOVE_TO_DEPOT => {
                if !u.grounded
                    && let Some((dx, dy)) = self.cells.get(u.x, u.y).and_then(|c| c.nearest)
                {
                    (u.x, u.y) = step_toward(u.x, u.y, dx, dy);
                }
            }
            REFUEL if u.grounded && on_depot => u.fuel = (u.fuel + u.refuel_rate).min(u.max_fuel),
            _ => {}
        }
    }

    fn move_to_unvisited(&self, u: &mut UavState, map: &CellMap, rng: &mut Rng) {
        let (width, height) = (self.spec.width as i32, self.spec.height as i32);
        let target = u.destination.or_else(|| find_unvisited(map, self.spec.scan, (u.x, u.y), (width, height), rng));
        match target {
            Some(t) => {
                u.destination = Some(t);
                if !u.grounded {
                    (u.x, u.y) = step_toward(u.x, u.y, t.0, t.1);
                }
            }
            None if !u.grounded => (u.x, u.y) = random_move(u.x, u.y, width, height, rng),
            None => {}
        }
    }
}

/// `transmitCoordinateBuffer`: UAV `k`'s buffered cells go into the map of every other active UAV
/// it is distinct from, and the buffer empties.
pub(super) fn transmit(uavs: &[UavState], buffers: &mut [CellBuffer], maps: &mut [CellMap], k: usize) {
    let Some(buffer) = buffers.get_mut(k) else { return };
    let tag = uavs.get(k).and_then(|u| u.tag);
    for (j, (other, map)) in uavs.iter().zip(maps.iter_mut()).enumerate() {
        // Which UAVs receive is not predictable: the tests are combined without branches.
        if (j != k) & (tag.is_none() | (other.tag != tag)) & other.active {
            map.insert_all(buffer.cells());
        }
    }
    // The allocation stays for the next buffer.
    buffer.clear();
}

/// A random move: dx, dy uniform in {-1, 0, 1} until the cell is on the grid.
pub(super) fn random_move(x: i32, y: i32, width: i32, height: i32, rng: &mut Rng) -> (i32, i32) {
    loop {
        let (nx, ny) = (x + rng.below(3) as i32 - 1, y + rng.below(3) as i32 - 1);
        if (0..width).contains(&nx) && (0..height).contains(&ny) {
            return (nx, ny);
        }
    }
}
