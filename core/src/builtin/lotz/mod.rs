//! LO*TZ (leading ones times trailing zeros): the bitstring example of the paper.
//!
//! One agent, `n` states (the bit index) and two actions (the bit's value). An episode makes one
//! decision per bit, in order; its scores are the leading ones (`lo`), the trailing zeros (`tz`)
//! and their product (`lotz`), all as raw counts.

mod spec;

use crate::domains::shape::{AgentFields, AgentReward, BitStrip, WorldShape};
use crate::domains::{Chooser, Domain, DomainInfo, SubtaskInfo};
use crate::ids::{AgentId, StateId, SubtaskId};
use crate::memory::WorkingMemory;
use crate::rng::Rng;

pub use spec::{LotzConfig, LotzDomainSpec, MAX_BITS};

/// Subtask ids, in the domain's order.
pub(crate) const LO: SubtaskId = SubtaskId(0);
pub(crate) const TZ: SubtaskId = SubtaskId(1);
pub(crate) const LOTZ: SubtaskId = SubtaskId(2);

/// The subtasks' ids, in the domain's order.
pub(crate) const SUBTASK_IDS: [&str; 3] = ["lo", "tz", "lotz"];

/// A bit not decided yet in the running episode.
pub(crate) const UNDECIDED: u8 = 2;

/// The LO*TZ domain for one bitstring length.
#[derive(Clone, Debug)]
pub struct Lotz {
    info: DomainInfo,
}

/// One episode's bitstring as it is being written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LotzWorld {
    /// Bit values; [`UNDECIDED`] for bits the episode has not reached yet.
    pub bits: Vec<u8>,
    /// Bits decided so far (the time step).
    pub(crate) t: usize,
    /// The subtask the episode is scored on.
    pub(crate) subtask: SubtaskId,
}

impl Lotz {
    pub(crate) fn new(bits: usize) -> Self {
        Self {
            info: DomainInfo {
                agent_names: vec!["bitstring".to_string()],
                states: bits,
                action_names: vec!["0", "1"],
                action_labels: vec!["0", "1"],
                subtasks: vec![
                    SubtaskInfo { id: SUBTASK_IDS[0], name: "leading ones", integral: true, max: score_max(bits, 0) },
                    SubtaskInfo { id: SUBTASK_IDS[1], name: "trailing zeros", integral: true, max: score_max(bits, 1) },
                    SubtaskInfo { id: SUBTASK_IDS[2], name: "LO*TZ", integral: true, max: score_max(bits, 2) },
                ],
            },
        }
    }

    pub(crate) fn bits(&self) -> usize {
        self.info.states
    }
}

/// The best score of subtask `index` (`SUBTASK_IDS` order) on `bits` bits.
pub(crate) fn score_max(bits: usize, index: usize) -> f64 {
    let n = bits as f64;
    match index {
        2 => (n / 2.0).floor() * (n / 2.0).ceil(),
        _ => n,
    }
}

/// Leading ones of a bitstring (undecided bits stop the count).
pub(crate) fn leading_ones(bits: &[u8]) -> usize {
    bits.iter().take_while(|&&b| b == 1).count()
}

/// Trailing zeros of a bitstring (undecided bits stop the count).
pub(crate) fn trailing_zeros(bits: &[u8]) -> usize {
    bits.iter().rev().take_while(|&&b| b == 0).count()
}

/// The score of a bitstring on one LO*TZ subtask.
pub(crate) fn score_bits(bits: &[u8], subtask: SubtaskId) -> f64 {
    let (lo, tz) = (leading_ones(bits), trailing_zeros(bits));
    match subtask {
        LO => lo as f64,
        TZ => tz as f64,
        _ => (lo * tz) as f64,
    }
}

impl Domain for Lotz {
    type World = LotzWorld;

    fn info(&self) -> &DomainInfo {
        &self.info
    }

    fn new_world(&self) -> LotzWorld {
        LotzWorld { bits: vec![UNDECIDED; self.bits()], t: 0, subtask: LOTZ }
    }

    fn reset(&self, world: &mut LotzWorld, subtask: SubtaskId, _rng: &mut Rng) {
        world.bits.clear();
        world.bits.resize(self.bits(), UNDECIDED);
        world.t = 0;
        world.subtask = subtask;
    }

    fn step<C: Chooser>(&self, world: &mut LotzWorld, chooser: &mut C, rng: &mut Rng) -> u32 {
        let Some(bit) = world.bits.get_mut(world.t) else {
            return 0;
        };
        // State ids are u16 (scenario validation caps the length), so the cast is exact.
        let action = chooser.choose(AgentId(0), StateId(world.t as u16), rng);
        *bit = action.0.min(1);
        world.t += 1;
        // The score is the only reward, given with the last decision.
        let reward = if world.t == world.bits.len() { score_bits(&world.bits, world.subtask) } else { 0.0 };
        chooser.reward(AgentId(0), reward);
        1
    }

    fn is_finished(&self, world: &LotzWorld) -> bool {
        world.t >= world.bits.len()
    }

    fn time_step(&self, world: &LotzWorld) -> usize {
        world.t
    }

    fn episode_length(&self, _subtask: SubtaskId) -> usize {
        self.bits()
    }

    fn score(&self, world: &LotzWorld) -> f64 {
        score_bits(&world.bits, world.subtask)
    }

    fn state_label(&self, state: StateId) -> String {
        format!("bit {}", state.0)
    }

    fn shape(&self, world: &LotzWorld, policy: Option<&WorkingMemory>) -> WorldShape {
        let n = world.bits.len();
        // Counted on the policy's values as the scores count them, not on the characters drawn.
        let values: Vec<u8> = (0..n).map(|i| policy_value(policy, i)).collect();
        let (lo, tz) = (leading_ones(&values), trailing_zeros(&values));
        let regions = (0..n)
            .map(|i| {
                if i < lo {
                    'L'
                } else if i >= n - tz {
                    'T'
                } else {
                    ' '
                }
            })
            .collect();
        let decided = world.bits.iter().filter(|b| **b != UNDECIDED).count();
        let agent = AgentFields {
            condition: String::new(),
            fuel: None,
            state: format!("{decided}/{n} bits decided"),
            action: world.t.checked_sub(1).and_then(|i| world.bits.get(i)).map_or("-".into(), |b| b.to_string()),
            reward: AgentReward::LastEpisode,
            last_state: (world.t > 0).then(|| StateId((world.t - 1) as u16)),
        };
        WorldShape {
            bits: Some(BitStrip { episode: world.bits.clone(), regions, note: format!("LO {lo}  TZ {tz}") }),
            grid: None,
            agents: vec![agent],
        }
    }
}

/// A bit of a policy as a value: its action, [`UNDECIDED`] when both tie or it is unknown.
fn policy_value(policy: Option<&WorkingMemory>, state: usize) -> u8 {
    match policy.map_or(0, |p| p.pair_mask(StateId(state as u16))) {
        0b01 => 0,
        0b10 => 1,
        _ => UNDECIDED,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_count_prefix_and_suffix() {
        let bits = [1, 1, 1, 0, 1, 0, 0, 0];
        assert_eq!(score_bits(&bits, LO), 3.0);
        assert_eq!(score_bits(&bits, TZ), 3.0);
        assert_eq!(score_bits(&bits, LOTZ), 9.0);
        assert_eq!(score_bits(&[1; 8], LOTZ), 0.0);
        assert_eq!(score_bits(&[1, 1, 1, 1, 0, 0, 0, 0], LOTZ), 16.0);
    }

    #[test]
    fn the_optimum_of_lotz_is_the_balanced_string() {
        assert_eq!(Lotz::new(8).info().subtasks[2].max, 16.0);
        assert_eq!(Lotz::new(20).info().subtasks[2].max, 100.0);
        assert_eq!(Lotz::new(7).info().subtasks[2].max, 12.0);
    }

    /// The strip's LO and TZ are the policy's: an unknown bit or a tie stops the count.
    #[test]
    fn the_strips_lo_and_tz_stop_at_an_unknown_bit_or_a_tie() {
        use crate::ids::ActionId;
        use crate::memory::{PairOrigin, TableKind};
        let lotz = Lotz::new(8);
        let world = LotzWorld { bits: vec![UNDECIDED; 8], t: 0, subtask: LOTZ };
        let note = |policy: &WorkingMemory| lotz.shape(&world, Some(policy)).bits.map(|b| b.note);
        let mut policy = WorkingMemory::new(8, 2, TableKind::Actions);
        for (state, bit) in [(0, 1), (1, 1), (3, 1), (4, 0), (5, 0), (6, 0), (7, 0)] {
            policy.set(StateId(state), ActionId(bit), PairOrigin::Random);
        }
        assert_eq!(note(&policy).as_deref(), Some("LO 2  TZ 4"));
        policy.set(StateId(2), ActionId(1), PairOrigin::Random);
        assert_eq!(note(&policy).as_deref(), Some("LO 4  TZ 4"));
        assert_eq!(lotz.shape(&world, None).bits.map(|b| b.note).as_deref(), Some("LO 0  TZ 0"));
        // A table of values whose row ties decides neither bit.
        let mut values = WorkingMemory::new(8, 2, TableKind::Values);
        for state in 0..8 {
            values.set(StateId(state), ActionId(0), PairOrigin::Random);
            values.set_value(StateId(state), ActionId(1), if state == 1 { 0.0 } else { 1.0 });
        }
        assert_eq!(note(&values).as_deref(), Some("LO 1  TZ 0"));
    }
}
