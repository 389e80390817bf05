//! The reward rule (REFERENCE-SIM §7.3) and the refuel stage rule (§6.1), each in its plain form
//! and as a table of its results indexed by everything it reads: the step looks a result up
//! instead of walking a tree of branches on flags it cannot predict.

use super::super::TaskKind;
use super::super::features::{LAND, MOVE_TO_DEPOT, MOVE_TO_UNVISITED, REFUEL, TAKE_OFF, TRANSMIT};
use super::stage;
use crate::ids::{ActionId, StateId};

/// What held before a UAV's step; rewards and stage flags read these.
#[derive(Clone, Copy, Debug)]
pub(super) struct PreStep {
    pub(super) at_depot: bool,
    pub(super) low: bool,
    pub(super) above_90: bool,
    pub(super) grounded: bool,
    pub(super) buffer_5: bool,
    /// More than one UAV flies: only then is `transmit` rewarded (REFERENCE-SIM §7.3).
    pub(super) team: bool,
}

/// The refuel subtask's reward rule (REFERENCE-SIM §7.3), 0 when no condition applies.
fn refuel_reward(pre: PreStep, action: ActionId) -> f64 {
    let hit = if pre.low && !pre.at_depot && !pre.grounded {
        action == MOVE_TO_DEPOT
    } else if pre.low && pre.at_depot && !pre.grounded {
        action == LAND
    } else if pre.at_depot && pre.grounded && !pre.above_90 {
        action == REFUEL
    } else {
        false
    };
    f64::from(u8::from(hit))
}

/// The take-off-and-survey subtask's reward rule. A lone UAV has nobody to transmit to, and the
/// reference never rewards its `transmit` (it tests the number of UAVs first).
fn survey_reward(pre: PreStep, action: ActionId) -> f64 {
    let hit = (pre.team && pre.buffer_5 && action == TRANSMIT)
        || (!pre.grounded && action == MOVE_TO_UNVISITED)
        || (pre.grounded && action == TAKE_OFF);
    f64::from(u8::from(hit))
}

/// The reward of `action` after `pre` in a subtask of `kind`.
pub(super) fn reward(kind: TaskKind, pre: PreStep, action: ActionId) -> f64 {
    match kind {
        TaskKind::Refuel => refuel_reward(pre, action),
        TaskKind::TakeoffSurvey => survey_reward(pre, action),
        TaskKind::Survey => {
            let r = refuel_reward(pre, action);
            if r == 0.0 && !pre.low { survey_reward(pre, action) } else { r }
        }
    }
}

/// The refuel stage flags after a step: the first matching row fires (REFERENCE-SIM §6.1).
pub(super) fn next_stages(s: u8, pre: PreStep, action: ActionId) -> u8 {
    use stage::*;
    let has = |f: u8| s & f == f;
    if has(ARRIVED | LANDED | REFUELED) && pre.above_90 {
        s | ABOVE_90
    } else if has(ARRIVED | LANDED) && action == REFUEL {
        s | REFUELED
    } else if pre.at_depot && action == LAND {
        s | LANDED
    } else if pre.at_depot {
        s | ARRIVED
    } else {
        s
    }
}

/// Actions a table has a column for: the domain's 7, rounded up to a power of two so that an
/// index is shifts and ors. A larger id is read from the plain rule.
const ACTIONS: usize = 8;
/// The feature bits of a state id the rules read: fuel low, grounded, at depot, above 90 %.
const FEATURES: usize = 16;
/// Every combination of [`stage`] flags.
const STAGES: usize = 16;

/// Both rules as tables of their results.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RuleTables {
    /// The reward (0 or 1) by kind, team, buffer of five, state features and action.
    reward: [u8; 3 * 2 * 2 * FEATURES * ACTIONS],
    /// The next stage flags by stage flags, at depot and above 90 %, and action.
    stages: [u8; STAGES * 4 * ACTIONS],
}

/// The step's flags as the state id holds them (bits 0–3: low, grounded, at depot, above 90 %).
fn pre_of(features: usize, buffer_5: bool, team: bool) -> PreStep {
    let bit = |b: usize| features & (1 << b) != 0;
    PreStep { low: bit(0), grounded: bit(1), at_depot: bit(2), above_90: bit(3), buffer_5, team }
}

fn reward_index(kind: TaskKind, team: bool, buffer_5: bool, features: usize, action: usize) -> usize {
    (((kind as usize * 2 + usize::from(team)) * 2 + usize::from(buffer_5)) * FEATURES + features) * ACTIONS + action
}

/// `features >> 2` is at depot in bit 0 and above 90 % in bit 1.
fn stages_index(stages: u8, features: usize, action: usize) -> usize {
    ((usize::from(stages) * 4 + (features >> 2 & 3)) * ACTIONS) + action
}

impl RuleTables {
    pub(crate) fn new() -> Self {
        let mut out = Self { reward: [0; 3 * 2 * 2 * FEATURES * ACTIONS], stages: [0; STAGES * 4 * ACTIONS] };
        for a in 0..ACTIONS {
            let action = ActionId(a as u8);
            for f in 0..FEATURES {
                for kind in TaskKind::ALL {
                    for (team, buffer_5) in [(false, false), (false, true), (true, false), (true, true)] {
                        let r = reward(kind, pre_of(f, buffer_5, team), action);
                        out.reward[reward_index(kind, team, buffer_5, f, a)] = u8::from(r != 0.0);
                    }
                }
                for s in 0..STAGES as u8 {
                    out.stages[stages_index(s, f, a)] = next_stages(s, pre_of(f, false, false), action);
                }
            }
        }
        out
    }

    /// [`reward`] of the step whose state is `state` (the features before it).
    #[inline(always)]
    pub(super) fn reward(&self, kind: TaskKind, team: bool, buffer_5: bool, state: StateId, action: ActionId) -> f64 {
        let f = usize::from(state.0) & (FEATURES - 1);
        match self.reward.get(reward_index(kind, team, buffer_5, f, usize::from(action.0))) {
            Some(&r) if usize::from(action.0) < ACTIONS => f64::from(r),
            _ => reward(kind, pre_of(f, buffer_5, team), action),
        }
    }

    /// [`next_stages`] of the step whose state is `state`.
    #[inline(always)]
    pub(super) fn next_stages(&self, stages: u8, state: StateId, action: ActionId) -> u8 {
        let f = usize::from(state.0) & (FEATURES - 1);
        match self.stages.get(stages_index(stages, f, usize::from(action.0))) {
            Some(&s) if usize::from(action.0) < ACTIONS => s,
            _ => next_stages(stages, pre_of(f, false, false), action),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_hold_the_plain_rules_for_every_input() {
        let tables = RuleTables::new();
        // Every action id, including ones past the table's columns.
        for a in (0..=255u8).map(ActionId) {
            for state in (0..256u16).map(StateId) {
                let f = usize::from(state.0) & 15;
                for kind in TaskKind::ALL {
                    for team in [false, true] {
                        for buffer_5 in [false, true] {
                            let want = reward(kind, pre_of(f, buffer_5, team), a);
                            assert_eq!(tables.reward(kind, team, buffer_5, state, a), want, "{kind:?} {state:?} {a:?}");
                        }
                    }
                }
                for s in 0..16u8 {
                    let want = next_stages(s, pre_of(f, false, false), a);
                    assert_eq!(tables.next_stages(s, state, a), want, "stages {s} {state:?} {a:?}");
                }
            }
        }
        // The rules do read what the tables index: some reward and some stage step is not 0.
        assert!(tables.reward.contains(&1) && tables.stages.iter().enumerate().any(|(i, &s)| s != (i / 32) as u8));
    }
}
