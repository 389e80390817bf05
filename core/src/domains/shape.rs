//! What the lab draws of a world, in a few common shapes: a strip of bits, a grid of cells with
//! marks, and a row of fields per agent. A domain fills in the shapes it has; the panels draw
//! whatever is filled in without knowing which domain it came from.

use crate::ids::{StateId, SubtaskId};
use crate::memory::WorkingMemory;

/// A world as the panels draw it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldShape {
    /// One bit per state, written in state order (a bitstring domain).
    pub bits: Option<BitStrip>,
    /// Agents moving on a grid of cells.
    pub grid: Option<Grid>,
    /// One row per agent, in agent order.
    pub agents: Vec<AgentFields>,
}

/// A bitstring being written: state `i` decides bit `i`, action 0 writes 0 and action 1 writes 1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BitStrip {
    /// The running (or last) episode's bits: 0, 1, or more than 1 for a bit not reached yet.
    pub episode: Vec<u8>,
    /// Per position of the policy shown, the letter of the scored region it is in (`' '` for
    /// none); the domain decides what scores.
    pub regions: Vec<char>,
    /// What the regions add up to, for the panel's title (`LO 3  TZ 2`).
    pub note: String,
}

/// Agents on a grid of `width` × `height` cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub width: usize,
    pub height: usize,
    /// Row-major: cells any agent has seen in this episode.
    pub seen: Vec<bool>,
    pub seen_count: usize,
    /// Fixed cells agents come back to (depots).
    pub stations: Vec<(i32, i32)>,
    /// Per agent, where it is; empty before the first episode.
    pub agents: Vec<GridAgent>,
    /// The subtask of the running (or last) episode.
    pub subtask: SubtaskId,
}

/// One agent's mark on a grid.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridAgent {
    pub x: i32,
    pub y: i32,
    /// On the ground (drawn in lower case).
    pub grounded: bool,
    /// Still taking part in the episode.
    pub active: bool,
    /// Where it is heading, if anywhere.
    pub target: Option<(i32, i32)>,
}

/// One agent's row in the Agents panel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentFields {
    /// A short word for its condition (`air`, `gnd`, `out`); empty for none.
    pub condition: String,
    pub fuel: Option<f64>,
    /// Its state in words.
    pub state: String,
    /// Its last action's short name; `-` for none yet.
    pub action: String,
    pub reward: AgentReward,
    /// The state it decided in last, the one the Working memory panel marks.
    pub last_state: Option<StateId>,
}

/// Which reward an agent's row shows.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AgentReward {
    /// The reward of its last action, if any.
    Step(Option<f64>),
    /// The score of the last finished episode (a domain that rewards only whole episodes).
    #[default]
    LastEpisode,
}

/// A bit of a policy: its action, `?` when both tie, `·` when unknown.
pub fn policy_bit(policy: Option<&WorkingMemory>, state: usize) -> char {
    match policy.map_or(0, |p| p.pair_mask(StateId(state as u16))) {
        0b01 => '0',
        0b10 => '1',
        0 => '·',
        _ => '?',
    }
}
