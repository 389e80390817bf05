//! The 8 state features of a UAV and the state id (REFERENCE-SIM §3), and the 7 actions (§4).

use crate::ids::{ActionId, StateId};

/// Actions in canonical order (the index is the action id).
pub(crate) const ACTION_IDS: [&str; 7] =
    ["move_to_unvisited", "take_off", "land", "nop", "move_to_depot", "refuel", "transmit"];

/// The reference simulator's names of the actions, in the same order.
pub(crate) const ACTION_NAMES: [&str; 7] = [
    "moveToClosestUnvisitedCoordinate",
    "takeOff",
    "land",
    "nop",
    "moveToClosestRefuelingStation",
    "refuel",
    "transmitCoordinateBuffer",
];

/// Short names of the actions, for narrow panels.
pub(crate) const ACTION_LABELS: [&str; 7] = ["unvisit", "takeoff", "land", "nop", "depot", "refuel", "transmit"];

pub const MOVE_TO_UNVISITED: ActionId = ActionId(0);
pub const TAKE_OFF: ActionId = ActionId(1);
pub const LAND: ActionId = ActionId(2);
pub const NOP: ActionId = ActionId(3);
pub const MOVE_TO_DEPOT: ActionId = ActionId(4);
pub const REFUEL: ActionId = ActionId(5);
pub const TRANSMIT: ActionId = ActionId(6);

/// Feature names in bit order (bit i has value 2^i in the state id).
pub(crate) const FEATURE_IDS: [&str; 8] =
    ["fuel_low", "grounded", "at_depot", "fuel_above_90", "buffer_1", "buffer_5", "buffer_10", "buffer_20"];

/// Short words for panels, in bit order.
const FEATURE_WORDS: [&str; 8] = ["low", "grounded", "depot", ">90%", "buf≥1", "buf≥5", "buf≥10", "buf≥20"];

pub const FUEL_LOW: u16 = 1;
pub const GROUNDED: u16 = 2;
pub const AT_DEPOT: u16 = 4;
pub const ABOVE_90: u16 = 8;

/// The state id of a UAV from its features and buffer length.
#[inline]
pub fn state_id(fuel_low: bool, grounded: bool, at_depot: bool, above_90: bool, buffer: usize) -> StateId {
    let id = u16::from(fuel_low) | u16::from(grounded) << 1 | u16::from(at_depot) << 2 | u16::from(above_90) << 3;
    StateId(id | BUFFER_BITS[buffer.min(BUFFER_BITS.len() - 1)])
}

/// The buffer thresholds: bit 4 + i of the state id holds from `BUFFER_THRESHOLDS[i]` cells on.
const BUFFER_THRESHOLDS: [usize; 4] = [1, 5, 10, 20];

/// The least buffer length above `len` whose state bits differ from `len`'s (`None` past the
/// largest threshold, from where a longer buffer changes no state).
pub(crate) fn next_buffer_threshold(len: usize) -> Option<usize> {
    BUFFER_THRESHOLDS.iter().copied().find(|&t| t > len)
}

/// Bits 4–7 of the state id by buffer length, up to the largest threshold (longer buffers have
/// the last entry's): a lookup instead of four comparisons a step.
const BUFFER_BITS: [u16; 21] = {
    let mut bits = [0u16; 21];
    let mut len = 0;
    while len < bits.len() {
        let mut i = 0;
        while i < BUFFER_THRESHOLDS.len() {
            if len >= BUFFER_THRESHOLDS[i] {
                bits[len] |= 1 << (4 + i);
            }
            i += 1;
        }
        len += 1;
    }
    bits
};

/// The least fuel whose share of `max_fuel` is above 0.9, so that `fuel / max_fuel > 0.9` holds
/// exactly when `fuel >= above_90_from(max_fuel)`, for every fuel: for a positive divisor the
/// rounded quotient never decreases as the fuel grows, so the fuels it holds for are those from
/// one value on, found by bisection over the ordered bits of the positive numbers (NaN fuel
/// fails both tests). NaN when `max_fuel` is not a positive finite number: then the step
/// divides.
pub(crate) fn above_90_from(max_fuel: f64) -> f64 {
    if !(max_fuel.is_finite() && max_fuel > 0.0) {
        return f64::NAN;
    }
    // It fails at 0 (0 / m = 0) and holds at ∞ (∞ / m = ∞).
    least_fuel_where(|fuel| fuel / max_fuel > 0.9)
}

/// The least non-negative number for which `holds`, a test that fails at 0, holds at ∞ and
/// never fails again once it held: bisection over the bits of the non-negative numbers, which
/// are ordered as the numbers are.
pub(crate) fn least_fuel_where(holds: impl Fn(f64) -> bool) -> f64 {
    let (mut lo, mut hi) = (0f64.to_bits(), f64::INFINITY.to_bits());
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if holds(f64::from_bits(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    f64::from_bits(hi)
}

/// A state id in words: `airborne` or `grounded`, the fuel and depot features that hold, and
/// the largest buffer threshold reached (the thresholds are nested; `buf≥1` always holds at a
/// decision, so it is left out).
pub(crate) fn describe(state: StateId) -> String {
    let mut parts: Vec<&str> = vec![if state.0 & GROUNDED == 0 { "airborne" } else { "grounded" }];
    parts.extend([0, 2, 3].into_iter().filter(|b| state.0 & (1 << b) != 0).map(|b| FEATURE_WORDS[b]));
    if let Some(b) = (5..8).rev().find(|b| state.0 & (1 << b) != 0) {
        parts.push(FEATURE_WORDS[b]);
    }
    parts.join(" ")
}

/// The action with this id (snake_case) or reference name.
pub(crate) fn action_by_name(name: &str) -> Option<ActionId> {
    ACTION_IDS.iter().chain(&ACTION_NAMES).position(|n| *n == name).map(|i| ActionId((i % 7) as u8))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{prop_assert, prop_assert_eq, proptest};

    proptest! {
        #[test]
        fn the_90_percent_threshold_is_the_division(
            max_bits in 1u64..0x7FF0_0000_0000_0000, simple in 0usize..8, offset in -4i64..5, share: f64,
        ) {
            // Any positive finite maximum, and everyday ones.
            let max_fuel = [f64::from_bits(max_bits), 100.0, 1.0, 37.3, 0.1, 7.0, 1e-300, 1e300][simple];
            let from = above_90_from(max_fuel);
            prop_assert!(from > 0.0);
            // Fuels next to the threshold, bit by bit, and anywhere between 0 and twice the maximum.
            let near = f64::from_bits((from.to_bits() as i64 + offset) as u64);
            for fuel in [near, max_fuel * 0.9, max_fuel * share.abs().fract() * 2.0, max_fuel, 0.0, f64::INFINITY, f64::NAN, -1.0] {
                prop_assert_eq!(fuel >= from, fuel / max_fuel > 0.9, "fuel {} of {}", fuel, max_fuel);
            }
        }
    }

    #[test]
    fn a_maximum_that_is_no_positive_number_has_no_threshold() {
        for max_fuel in [0.0, -0.0, -1.0, f64::INFINITY, f64::NAN] {
            assert!(above_90_from(max_fuel).is_nan());
        }
    }


    #[test]
    fn initial_states_of_the_reference() {
        // Refuel layer start: airborne, low, one buffered cell -> 17.
        assert_eq!(state_id(true, false, false, false, 1), StateId(17));
        // Take-off and survey start: grounded on a depot, full -> 30.
        assert_eq!(state_id(false, true, true, true, 1), StateId(30));
        assert_eq!(state_id(false, false, false, false, 20), StateId(16 + 32 + 64 + 128));
    }

    /// The state id as the features define it, threshold by threshold.
    fn plain_state_id(fuel_low: bool, grounded: bool, at_depot: bool, above_90: bool, buffer: usize) -> StateId {
        let mut id = u16::from(fuel_low) | u16::from(grounded) << 1 | u16::from(at_depot) << 2 | u16::from(above_90) << 3;
        for (bit, threshold) in [(4, 1), (5, 5), (6, 10), (7, 20)] {
            if buffer >= threshold {
                id |= 1 << bit;
            }
        }
        StateId(id)
    }

    #[test]
    fn the_looked_up_state_id_is_the_thresholds_one() {
        // Every feature combination and every buffer length up to well past the last threshold.
        for flags in 0..16u8 {
            let f = |b: u8| flags & (1 << b) != 0;
            for buffer in (0..200).chain([1000, usize::MAX]) {
                let want = plain_state_id(f(0), f(1), f(2), f(3), buffer);
                assert_eq!(state_id(f(0), f(1), f(2), f(3), buffer), want, "flags {flags} buffer {buffer}");
            }
        }
    }

    #[test]
    fn the_next_threshold_is_where_the_state_bits_first_change() {
        for len in 0..200 {
            let bits = |l: usize| plain_state_id(false, false, false, false, l);
            let first_change = (len + 1..=len + 50).find(|&l| bits(l) != bits(len));
            assert_eq!(next_buffer_threshold(len), first_change, "buffer {len}");
        }
        assert_eq!(next_buffer_threshold(usize::MAX), None);
    }

    #[test]
    fn actions_are_found_by_either_name() {
        assert_eq!(action_by_name("refuel"), Some(REFUEL));
        assert_eq!(action_by_name("transmitCoordinateBuffer"), Some(TRANSMIT));
        assert_eq!(action_by_name("fly"), None);
        assert_eq!(describe(StateId(30)), "grounded depot >90%");
        assert_eq!(describe(StateId(17)), "airborne low");
    }
}
