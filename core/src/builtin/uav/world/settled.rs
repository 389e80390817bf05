//! UAVs at a fixed point: grounded on a depot, deciding in the same state every step an action
//! that changes nothing there. Such a UAV's later steps in the episode change nothing but its
//! buffer, which grows by its cell, so a run of steps leaves them out (and the rest of the
//! episode once every active UAV is settled).

use super::super::TaskKind;
use super::super::features::{BUFFER_PAST_THRESHOLDS, LAND, MOVE_TO_DEPOT, MOVE_TO_UNVISITED, NOP, REFUEL, TRANSMIT};
use super::{Parts, Uav, UavState};
use crate::domains::Chooser;
use crate::ids::AgentId;

impl Uav {
    /// Whether UAV `k`'s next step, and so every later one of the episode, is the step it just
    /// made with nothing changed: the same state and a repeat of the same action (no draw), no
    /// fuel burnt (grounded on a depot) and an action without effect there. Only the run of steps
    /// of a chooser that asks for no reward calls it: the skipped steps' rewards go unread.
    /// Its cell is already in its map, the visited set and (after a `transmit`) the receivers'
    /// maps, and nothing another UAV does reaches its features or buffer.
    #[inline(always)]
    pub(super) fn settles<C: Chooser>(&self, w: &Parts<'_>, k: usize, chooser: &C) -> bool {
        let (Some(u), Some(buffer)) = (w.uavs.get(k), w.buffers.get(k)) else { return false };
        // A grounded UAV did not move: the state's depot flag is its cell's.
        let on_depot = u.last_state.is_some_and(|s| s.0 & super::features::AT_DEPOT != 0);
        // After a transmit the buffer is empty, and holds its one cell again at each decision;
        // otherwise it grows by one a step, which changes no state once past the thresholds.
        let buffered = buffer.len() + 1;
        let settled_buffer =
            if u.last_action == Some(TRANSMIT) { buffered == 1 } else { buffered >= BUFFER_PAST_THRESHOLDS };
        // Most steps fail these tests: told apart here, the rest is read out of line.
        u.grounded && u.active && on_depot && settled_buffer && self.settles_there(w.kind, u, buffer, k, chooser)
    }

    /// [`Self::settles`] for UAV `k` (`u`, holding `buffer`) grounded on a depot with a buffer
    /// that changes no state.
    #[inline(never)]
    fn settles_there<C: Chooser>(
        &self,
        kind: TaskKind,
        u: &UavState,
        buffer: &[(u16, u16)],
        k: usize,
        chooser: &C,
    ) -> bool {
        let (Some(state), Some(action)) = (u.last_state, u.last_action) else { return false };
        // The step cleared a destination it stood on, and a search finds no cell it stands on.
        debug_assert_ne!(u.destination, Some((u.x, u.y)));
        let next = self.state_of(u, buffer.len() + 1);
        if next != state || chooser.repeat(AgentId(k as u8), next) != Some(action) {
            return false;
        }
        // With the buffer's state bits unchanged, so is whether it held five before the step.
        debug_assert_eq!(u.last_buffer_5, buffer.len() >= 5);
        if kind == TaskKind::Refuel && self.rules.next_stages(u.stages, state, action) != u.stages {
            return false;
        }
        match action {
            // Grounded: no move, and a destination kept needs no search (a `nop` has just
            // cleared it).
            MOVE_TO_UNVISITED => u.destination.is_some(),
            NOP | LAND | MOVE_TO_DEPOT | TRANSMIT => true,
            REFUEL => (u.fuel + u.refuel_rate).min(u.max_fuel).to_bits() == u.fuel.to_bits(),
            _ => false,
        }
    }
}

/// `times` steps of a settled UAV: its cell appended to its buffer as often (a UAV that
/// transmits appends and empties it each step).
pub(super) fn repeat_settled(u: &UavState, buffer: &mut Vec<(u16, u16)>, times: usize) {
    if u.last_action != Some(TRANSMIT) {
        buffer.extend(std::iter::repeat_n((u.x as u16, u.y as u16), times));
    }
}
