//! UAVs at a fixed point: grounded on a depot, deciding in the same state every step an action
//! that changes nothing there. Such a UAV's next steps change nothing but its buffer, which
//! grows by its cell, until the buffer's length reaches a threshold of the state (never, past
//! the last one or for a UAV that transmits): a run of steps leaves them out of its loop and
//! makes them at once, in a count, when the UAV decides again or the run ends; a time step in
//! which every active UAV is settled is not gone through at all.

use super::super::TaskKind;
use super::super::features::{LAND, MOVE_TO_DEPOT, MOVE_TO_UNVISITED, NOP, REFUEL, TRANSMIT, next_buffer_threshold};
use super::{CellBuffer, Parts, Uav, UavState};
use crate::domains::Chooser;
use crate::ids::AgentId;
use crate::rng::Rng;

#[cfg(test)]
thread_local! {
    /// UAVs found settled on this thread, for the tests to see that runs leave steps out.
    pub(super) static SETTLED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    /// Settled UAVs that decided again on this thread (their state changed with the buffer).
    pub(super) static WOKEN: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// The indices of `mask`'s set bits, lowest first.
#[inline(always)]
fn set_bits(mut mask: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            k
        })
    })
}

impl Uav {
    /// [`Self::run_steps`] from time step `t` to `end` for a chooser that asks for no reward, in
    /// a world of at most 64 UAVs (the masks' width): the time step reached and the decisions
    /// made.
    #[inline(always)]
    pub(super) fn run_settling<C: Chooser>(
        &self,
        parts: &mut Parts<'_>,
        mut t: usize,
        end: usize,
        stop_idle: bool,
        chooser: &mut C,
        rng: &mut Rng,
    ) -> (usize, u64) {
        debug_assert!(!C::READS_REWARDS && parts.uavs.len() <= u64::BITS as usize);
        let mut decisions = 0u64;
        // The active UAVs, and of them those found settled in this run of steps, as masks:
        // an inactive UAV stays so, and the loop over the mask's bits passes over it at no
        // cost. (The reference still appends an inactive UAV's cell to its buffer and maps,
        // but nothing reads them again: it cannot transmit, and its cell is visited.)
        let mut active = parts.uavs.iter().enumerate().fold(0u64, |m, (k, u)| m | u64::from(u.active) << k);
        // A settled UAV's steps from the time step `since` on are left out of the loop too,
        // and made at once when it decides again, at `wake` (its state changes then), or
        // when the run of steps ends; `next_wake` is the first of the wake time steps.
        let mut settled = 0u64;
        let (mut since, mut wake) = ([0usize; u64::BITS as usize], [usize::MAX; u64::BITS as usize]);
        let mut next_wake = usize::MAX;
        while t < end {
            if stop_idle && active == 0 {
                t = parts.time_steps;
                break;
            }
            if t >= next_wake {
                next_wake = usize::MAX;
                for k in set_bits(settled) {
                    let (Some(&from), Some(&at)) = (since.get(k), wake.get(k)) else { continue };
                    if at <= t {
                        decisions += repeat_settled(parts, k, t - from);
                        settled &= !(1 << k);
                        #[cfg(test)]
                        WOKEN.set(WOKEN.get() + 1);
                    } else {
                        next_wake = next_wake.min(at);
                    }
                }
            }
            // Whether some active UAV is not settled after this time step.
            let mut moving = false;
            for k in set_bits(active & !settled) {
                let Some(still_active) = self.decide(parts, k, chooser, rng) else { continue };
                decisions += 1;
                if !still_active {
                    active &= !(1 << k);
                } else if let Some(repeats) = self.settles(parts, k, chooser)
                    && let (Some(from), Some(at)) = (since.get_mut(k), wake.get_mut(k))
                {
                    settled |= 1 << k;
                    *from = t + 1;
                    *at = (t + 1).saturating_add(repeats);
                    next_wake = next_wake.min(*at);
                    #[cfg(test)]
                    SETTLED.set(SETTLED.get() + 1);
                } else {
                    moving = true;
                }
            }
            t += 1;
            if active != 0 && !moving {
                // Every active UAV is settled: nothing changes until the first of them wakes.
                t = t.max(next_wake.min(end));
            }
        }
        // The settled UAVs' steps up to here.
        for k in set_bits(settled) {
            if let Some(&from) = since.get(k) {
                decisions += repeat_settled(parts, k, t - from);
            }
        }
        (t, decisions)
    }

    /// How many of UAV `k`'s next steps are the step it just made with nothing changed but its
    /// buffer (`usize::MAX`: every later one of the episode), `None` if not even the next: the same
    /// state and a repeat of the same action (no draw), no fuel burnt (grounded on a depot) and an
    /// action without effect there. Only the run of steps of a chooser that asks for no reward
    /// calls it: the skipped steps' rewards go unread. Its cell is already in its map, the
    /// visited set and (after a `transmit`) the receivers' maps, and nothing another UAV does
    /// reaches its features or buffer.
    #[inline(always)]
    fn settles<C: Chooser>(&self, w: &Parts<'_>, k: usize, chooser: &C) -> Option<usize> {
        let (Some(u), Some(buffer)) = (w.uavs.get(k), w.buffers.get(k)) else { return None };
        // A grounded UAV did not move: the state's depot flag is its cell's.
        let on_depot = u.last_state.is_some_and(|s| s.0 & super::features::AT_DEPOT != 0);
        // Most steps fail these tests: told apart here, the rest is read out of line.
        if u.grounded && u.active && on_depot { self.settles_there(w.kind, u, buffer, k, chooser) } else { None }
    }

    /// [`Self::settles`] for UAV `k` (`u`, holding `buffer`) grounded on a depot.
    #[inline(never)]
    fn settles_there<C: Chooser>(
        &self,
        kind: TaskKind,
        u: &UavState,
        buffer: &CellBuffer,
        k: usize,
        chooser: &C,
    ) -> Option<usize> {
        let (state, action) = (u.last_state?, u.last_action?);
        // The step cleared a destination it stood on, and a search finds no cell it stands on.
        debug_assert_ne!(u.destination, Some((u.x, u.y)));
        // The buffer's length at the next decision: after a transmit it holds the one cell again.
        let buffered = if action == TRANSMIT { 1 } else { buffer.len() + 1 };
        let next = self.state_of(u, buffered);
        if next != state || chooser.repeat(AgentId(k as u8), next) != Some(action) {
            return None;
        }
        if kind == TaskKind::Refuel && self.rules.next_stages(u.stages, state, action) != u.stages {
            return None;
        }
        let without_effect = match action {
            // Grounded: no move, and a destination kept needs no search (a `nop` has just
            // cleared it).
            MOVE_TO_UNVISITED => u.destination.is_some(),
            NOP | LAND | MOVE_TO_DEPOT | TRANSMIT => true,
            REFUEL => (u.fuel + u.refuel_rate).min(u.max_fuel).to_bits() == u.fuel.to_bits(),
            _ => false,
        };
        // The state's buffer bits at `buffered` hold up to the next threshold (the others hold
        // as they are); a transmitting UAV's buffer does not grow.
        let repeats = match next_buffer_threshold(buffered) {
            Some(threshold) if action != TRANSMIT => threshold - buffered,
            _ => usize::MAX,
        };
        without_effect.then_some(repeats)
    }
}

/// `times` steps of settled UAV `k`, made at once: its cell appended to its buffer as often (a
/// UAV that transmits appends and empties it each step), and whether the buffer held five cells
/// before the last of them. Returns the decisions they are.
fn repeat_settled(w: &mut Parts<'_>, k: usize, times: usize) -> u64 {
    if let (Some(u), Some(buffer)) = (w.uavs.get_mut(k), w.buffers.get_mut(k))
        && u.last_action != Some(TRANSMIT)
    {
        buffer.push_n((u.x as u16, u.y as u16), times);
        u.last_buffer_5 = buffer.len() > 5;
    }
    times as u64
}
