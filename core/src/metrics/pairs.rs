//! Pair statistics between layer-end policies.
//!
//! A pair is a state's action (the EA) or its arg-max set (Q-learning), held as an action mask.
//! Counting is per member action, so for the EA each known state counts once.

use serde::{Deserialize, Serialize};

use crate::engine::{LayerEnd, PolicySnapshot};
use crate::memory::ActionMask;

/// How one policy's pairs moved between two moments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PairCounts {
    /// Pairs known before whose action is gone after.
    pub changes: u64,
    /// Pairs known before and kept after.
    pub same: u64,
    /// States known after minus states known before.
    pub new: i64,
}

impl std::ops::AddAssign for PairCounts {
    fn add_assign(&mut self, other: Self) {
        self.changes += other.changes;
        self.same += other.same;
        self.new += other.new;
    }
}

fn members(mask: ActionMask) -> impl Iterator<Item = ActionMask> {
    (0..8).map(|a| 1 << a).filter(move |bit| mask & bit != 0)
}

/// Pair changes from policy `from` to policy `to`.
pub fn compare(from: &PolicySnapshot, to: &PolicySnapshot) -> PairCounts {
    let mut counts = PairCounts { new: to.len() as i64 - from.len() as i64, ..PairCounts::default() };
    for (&before, &after) in from.masks.iter().zip(&to.masks) {
        counts.changes += u64::from((before & !after).count_ones());
        counts.same += u64::from((before & after).count_ones());
    }
    counts
}

/// Pairs that changed after a layer end and later came back to it.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Reversions {
    pub total: u64,
    pub(crate) per_agent: Vec<u64>,
    /// By the layer whose pair came back.
    pub(crate) per_layer: Vec<u64>,
}

/// The reversion rule, the one every count and every mark uses: action `a` (a member of a pair's
/// action mask) returns at position `k` of a sequence of one state's pairs if it is held there,
/// and was held at some earlier position and missing at one in between.
pub fn returns_at(pairs: &[ActionMask], k: usize, a: ActionMask) -> bool {
    let Some(now) = pairs.get(k) else { return false };
    if now & a == 0 {
        return false;
    }
    let before = &pairs[..k];
    before.iter().position(|m| m & a != 0).is_some_and(|held| before[held + 1..].iter().any(|m| m & a == 0))
}

/// Whether a pair `now`, after layer-end pairs `history`, is a reversion: one of its actions
/// returns ([`returns_at`]) after a layer end had lost it.
pub fn reverted(history: &[ActionMask], now: ActionMask) -> bool {
    let mut pairs = history.to_vec();
    pairs.push(now);
    members(now).any(|a| returns_at(&pairs, history.len(), a))
}

/// Reversions: a pair of layer end `i` that is missing at a later layer end `j` and present again
/// at a layer end after `j` ([`returns_at`] on the layer ends from `i` on). Each pair of each
/// layer end counts at most once.
pub fn reversions(ends: &[LayerEnd]) -> Reversions {
    let agents = ends.first().map_or(0, |e| e.policies.len());
    let mut out = Reversions { total: 0, per_agent: vec![0; agents], per_layer: vec![0; ends.len()] };
    for agent in 0..agents {
        let states = ends.first().and_then(|e| e.policies.get(agent)).map_or(0, |p| p.masks.len());
        for state in 0..states {
            let pairs: Vec<ActionMask> = ends
                .iter()
                .map(|e| e.policies.get(agent).and_then(|p| p.masks.get(state)).copied().unwrap_or(0))
                .collect();
            for (i, &mask) in pairs.iter().enumerate() {
                for member in members(mask) {
                    let later = &pairs[i..];
                    if (2..later.len()).any(|k| returns_at(later, k, member)) {
                        out.total += 1;
                        out.per_agent[agent] += 1;
                        out.per_layer[i] += 1;
                    }
                }
            }
        }
    }
    out
}

/// The reference simulator's Repaired / PermanentlyDamaged counts (REFERENCE-SIM §10.4): for every
/// layer end `i` up to the third-last, each pair missing at the second-last layer end is repaired if
/// it is back at the last one, else permanently damaged. Summed over agents; `None` under 3 layers.
pub fn repaired_damaged(ends: &[LayerEnd]) -> Option<(u64, u64)> {
    let n = ends.len();
    if n < 3 {
        return None;
    }
    let (penultimate, last) = (&ends[n - 2], &ends[n - 1]);
    let (mut repaired, mut damaged) = (0, 0);
    for end in &ends[..n - 2] {
        for (agent, policy) in end.policies.iter().enumerate() {
            let (Some(mid), Some(fin)) = (penultimate.policies.get(agent), last.policies.get(agent)) else { continue };
            for (state, &mask) in policy.masks.iter().enumerate() {
                let lost = mask & !mid.masks.get(state).copied().unwrap_or(0);
                let back = lost & fin.masks.get(state).copied().unwrap_or(0);
                repaired += u64::from(back.count_ones());
                damaged += u64::from((lost & !back).count_ones());
            }
        }
    }
    Some((repaired, damaged))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(layer: usize, masks: &[u8]) -> LayerEnd {
        LayerEnd {
            layer,
            episodes: 1,
            end_episode: 1,
            scores: vec![],
            reevaluated: None,
            policies: vec![PolicySnapshot { masks: masks.to_vec() }],
            before_averaging: None,
            ltm_entries: vec![0],
            counters: Default::default(),
            tried: vec![],
        }
    }

    #[test]
    fn compare_counts_changed_kept_and_new_pairs() {
        let a = PolicySnapshot { masks: vec![0b01, 0b10, 0, 0] };
        let b = PolicySnapshot { masks: vec![0b10, 0b10, 0b01, 0] };
        assert_eq!(compare(&a, &b), PairCounts { changes: 1, same: 1, new: 1 });
    }

    #[test]
    fn a_pair_that_leaves_and_returns_is_a_reversion() {
        // State 0: A, B, A (reverts); state 1: A, B, B (does not); state 2: A, A, B (no).
        let ends = [end(0, &[1, 1, 1]), end(1, &[2, 2, 1]), end(2, &[1, 2, 2])];
        let r = reversions(&ends);
        assert_eq!(r.total, 1);
        assert_eq!(r.per_layer, vec![1, 0, 0]);
        assert_eq!(repaired_damaged(&ends), Some((1, 1)));
    }

    #[test]
    fn the_rule_needs_a_loss_in_between_and_reads_actions_not_whole_sets() {
        assert!(reverted(&[1, 2], 1));
        assert!(!reverted(&[1, 1], 1));
        assert!(!reverted(&[2], 2));
        assert!(reverted(&[0, 4, 8, 8], 4));
        assert!(!reverted(&[1, 2], 0));
        // A Q-learning arg-max set: action 0 was lost at the second end and is back.
        assert!(reverted(&[0b11, 0b10], 0b01));
        assert!(!reverted(&[0b11, 0b11], 0b01));
        assert!(returns_at(&[1, 2, 1], 2, 1) && !returns_at(&[1, 2, 1], 1, 1));
    }

    // docs/metrics.md: with three layers, reversions and repaired count the same actions.
    #[test]
    fn with_three_layers_reversions_equal_repaired() {
        let mut rng = crate::rng::Rng::from_seed(3);
        for _ in 0..500 {
            let mut masks = || (0..6).map(|_| rng.index(16) as u8).collect::<Vec<u8>>();
            let ends = [end(0, &masks()), end(1, &masks()), end(2, &masks())];
            let (repaired, _) = repaired_damaged(&ends).unwrap();
            assert_eq!(reversions(&ends).total, repaired, "{:?}", ends.map(|e| e.policies[0].masks.clone()));
        }
    }

    #[test]
    fn a_pair_that_never_left_is_not_a_reversion() {
        let ends = [end(0, &[1]), end(1, &[1]), end(2, &[1])];
        assert_eq!(reversions(&ends).total, 0);
        assert_eq!(repaired_damaged(&ends[..2]), None);
    }
}
