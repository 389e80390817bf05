//! One episode of the UAV world: the state of every UAV and the step rules of REFERENCE-SIM
//! §2–§6, in the reference's order (pre-step flags, buffer append, destination check, state,
//! decision, action, fuel burn, deactivation, reward and stage flags, visited set).

use super::features::{self, TRANSMIT};
use super::grid::{Bitmap, CellMap};
use super::{TaskKind, Uav, UavStart};
use crate::domains::Chooser;
use crate::ids::{ActionId, AgentId, StateId, SubtaskId};
use crate::rng::Rng;

mod actions;
mod buffer;
#[cfg(test)]
mod plain;
mod rules;
mod settled;
mod state;

use actions::transmit;
pub use buffer::CellBuffer;
use state::fuel_low;
#[cfg(test)]
use actions::random_move;
pub(crate) use rules::RuleTables;
#[cfg(test)]
use rules::{PreStep, next_stages, reward};

/// Refuel stage flags (REFERENCE-SIM §6.1), sticky within an episode.
pub(crate) mod stage {
    pub(crate) const ARRIVED: u8 = 1;
    pub(crate) const LANDED: u8 = 2;
    pub(crate) const REFUELED: u8 = 4;
    pub(crate) const ABOVE_90: u8 = 8;
}

/// One UAV during an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct UavState {
    pub x: i32,
    pub y: i32,
    pub z: i32,
    pub fuel: f64,
    pub max_fuel: f64,
    /// [`features::above_90_from`] of `max_fuel`.
    pub(crate) above_90_from: f64,
    pub(crate) refuel_rate: f64,
    pub(crate) depletion: f64,
    /// [`UavStart::tag`].
    pub(crate) tag: Option<char>,
    pub grounded: bool,
    /// False once the fuel ran out; an inactive UAV makes no more decisions.
    pub active: bool,
    pub destination: Option<(i32, i32)>,
    /// [`stage`] flags, kept in the refuel task (the only one that scores them).
    pub(crate) stages: u8,
    /// The state and action of the UAV's latest decision, and whether its buffer held five cells
    /// before it: with the task, all its reward reads ([`Uav::last_reward`]).
    pub(crate) last_state: Option<StateId>,
    pub(crate) last_action: Option<ActionId>,
    pub(crate) last_buffer_5: bool,
    /// Where the thresholds of the UAV's kind start in the domain's fuel-low table, and the
    /// altitude they were made for (a UAV whose altitude was changed since computes the rule).
    pub(crate) low_base: usize,
    pub(crate) low_z: i32,
}

impl UavState {
    fn new(start: &UavStart) -> Self {
        Self {
            x: start.x,
            y: start.y,
            z: start.z,
            fuel: start.fuel,
            max_fuel: start.max_fuel,
            above_90_from: start.above_90_from,
            refuel_rate: start.refuel_rate,
            depletion: start.depletion,
            tag: start.tag,
            grounded: start.grounded,
            active: true,
            destination: None,
            stages: 0,
            last_state: None,
            last_action: None,
            last_buffer_5: false,
            low_base: 0,
            low_z: start.z,
        }
    }

    /// The per-UAV credit of the refuel subtask.
    pub(crate) fn refuel_credit(&self) -> f64 {
        use stage::*;
        let s = self.stages;
        let has = |f: u8| s & f == f;
        if has(ARRIVED | LANDED | REFUELED | ABOVE_90) {
            1.0
        } else if has(ARRIVED | LANDED | REFUELED) {
            0.75
        } else if has(ARRIVED | LANDED) {
            0.5
        } else if has(ARRIVED) {
            0.25
        } else {
            0.0
        }
    }
}

/// The state of one episode.
#[derive(Clone, Debug, PartialEq)]
pub struct UavWorld {
    pub(crate) kind: TaskKind,
    pub(crate) subtask: SubtaskId,
    /// Time steps done.
    pub(crate) t: usize,
    pub time_steps: usize,
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub uavs: Vec<UavState>,
    /// Cells any UAV occupied after a step (the score's set).
    pub visited: Bitmap,
    pub visited_count: usize,
    /// Each UAV's own map of visited cells (its position and what others transmitted).
    pub team_maps: Vec<CellMap>,
    /// Each UAV's buffered cells `(x, y)`, duplicates kept.
    pub buffers: Vec<CellBuffer>,
}

impl UavWorld {
    pub(crate) fn new(width: usize, height: usize, agents: usize) -> Self {
        Self {
            kind: TaskKind::Survey,
            subtask: SubtaskId(0),
            t: 0,
            time_steps: 0,
            width,
            height,
            uavs: Vec::new(),
            visited: Bitmap::new(width, height),
            visited_count: 0,
            team_maps: vec![CellMap::new(width, height); agents],
            buffers: vec![CellBuffer::default(); agents],
        }
    }

    /// Starts an episode with the UAVs at their starts.
    pub(crate) fn reset(&mut self, kind: TaskKind, subtask: SubtaskId, time_steps: usize, starts: &[UavStart]) {
        self.kind = kind;
        self.subtask = subtask;
        self.t = 0;
        self.time_steps = time_steps;
        self.uavs.clear();
        self.uavs.extend(starts.iter().map(UavState::new));
        self.visited.clear();
        self.visited_count = 0;
        if self.team_maps.len() != starts.len() {
            // Only when the number of UAVs changes: a new map for the resize costs two allocations.
            self.team_maps.resize(starts.len(), CellMap::new(self.width, self.height));
        }
        self.team_maps.iter_mut().for_each(CellMap::clear);
        self.buffers.resize(starts.len(), CellBuffer::default());
        self.buffers.iter_mut().for_each(CellBuffer::clear);
    }

    /// The subtask score of the episode so far.
    pub(crate) fn score(&self) -> f64 {
        let n = self.uavs.len().max(1) as f64;
        match self.kind {
            TaskKind::Refuel => self.uavs.iter().map(UavState::refuel_credit).sum::<f64>() / n,
            TaskKind::TakeoffSurvey => {
                self.visited_count as f64 / (self.time_steps.saturating_sub(1).max(1) as f64 * n)
            }
            TaskKind::Survey => self.visited_count as f64 / (self.width * self.height).max(1) as f64,
        }
    }
}

/// The parts of an episode a time step changes, borrowed apart once for a run of steps: held in
/// locals, their addresses stay in registers instead of being read again after every write to a
/// UAV.
struct Parts<'w> {
    kind: TaskKind,
    time_steps: usize,
    uavs: &'w mut [UavState],
    buffers: &'w mut [CellBuffer],
    maps: &'w mut [CellMap],
    visited: &'w mut Bitmap,
    visited_count: usize,
}

impl<'w> Parts<'w> {
    fn of(w: &'w mut UavWorld) -> Self {
        // One length for the three (they have one since the episode's reset), so that a UAV's
        // index checked in one holds in the others.
        let n = w.uavs.len().min(w.buffers.len()).min(w.team_maps.len());
        Self {
            kind: w.kind,
            time_steps: w.time_steps,
            uavs: &mut w.uavs[..n],
            buffers: &mut w.buffers[..n],
            maps: &mut w.team_maps[..n],
            visited: &mut w.visited,
            visited_count: w.visited_count,
        }
    }
}

impl Uav {
    /// Fuel is low unless some depot is reachable with a margin of five steps (REFERENCE-SIM §3).
    pub fn fuel_low(&self, u: &UavState) -> bool {
        fuel_low(u, self.cells.get(u.x, u.y).map_or(f64::INFINITY, |c| c.depot_d2))
    }

    pub(crate) fn at_depot(&self, x: i32, y: i32) -> bool {
        self.cells.get(x, y).is_some_and(|c| c.is_depot)
    }

    /// One UAV's part of a time step (UAVs step in order within a time step). Returns whether it
    /// made a decision.
    pub fn step_uav<C: Chooser>(&self, w: &mut UavWorld, k: usize, chooser: &mut C, rng: &mut Rng) -> bool {
        let mut parts = Parts::of(w);
        let decided = parts.uavs.get(k).is_some_and(|u| u.active) && self.decide(&mut parts, k, chooser, rng).is_some();
        let counted = parts.visited_count;
        w.visited_count = counted;
        decided
    }

    /// Up to `steps` time steps of every UAV, fewer if the episode ends first; with `stop_idle`,
    /// the episode also ends once no UAV is active (the rest changes nothing). Returns the
    /// decisions made.
    #[inline(always)]
    pub(crate) fn run_steps<C: Chooser>(
        &self,
        w: &mut UavWorld,
        steps: usize,
        stop_idle: bool,
        chooser: &mut C,
        rng: &mut Rng,
    ) -> u64 {
        let (mut t, end) = (w.t, w.time_steps.min(w.t.saturating_add(steps)));
        let mut decisions = 0u64;
        let mut parts = Parts::of(w);
        // The masks of `run_settling` hold one bit a UAV.
        if C::READS_REWARDS || parts.uavs.len() > u64::BITS as usize {
            // A chooser that asks for rewards has no settled UAVs (their steps would earn some),
            // and for it the mask loop saves nothing: Q-learning `paper` at 200 episodes ran
            // 628,841,264 instructions with it against 622,556,436 with this one (at e7f8933).
            let mut any_active = parts.uavs.iter().any(|u| u.active);
            while t < end {
                if stop_idle && !any_active {
                    t = parts.time_steps;
                    break;
                }
                any_active = false;
                for k in 0..parts.uavs.len() {
                    if parts.uavs[k].active
                        && let Some(still_active) = self.decide(&mut parts, k, chooser, rng)
                    {
                        decisions += 1;
                        any_active |= still_active;
                    }
                }
                t += 1;
            }
        } else {
            (t, decisions) = self.run_settling(&mut parts, t, end, stop_idle, chooser, rng);
        }
        let counted = parts.visited_count;
        w.visited_count = counted;
        w.t = t;
        decisions
    }

    /// The step of active UAV `k`: whether the UAV is still active after it, `None` if there is
    /// no UAV `k`.
    #[inline(always)]
    fn decide<C: Chooser>(&self, w: &mut Parts<'_>, k: usize, chooser: &mut C, rng: &mut Rng) -> Option<bool> {
        let team = w.uavs.len() > 1;
        let (Some(u), Some(buffer), Some(map)) = (w.uavs.get_mut(k), w.buffers.get_mut(k), w.maps.get_mut(k)) else {
            return None;
        };
        let (x, y) = (u.x, u.y);
        let buffer_5 = buffer.len() >= 5;
        map.insert(x as usize, y as usize);
        buffer.push((x as u16, y as u16));
        if u.destination == Some((x, y)) {
            u.destination = None;
        }
        // Position, fuel and grounding do not change before the decision, so the state's
        // features are the pre-step flags too; the rules read them from the state.
        let state = self.state_of(u, buffer.len());
        let at_depot = state.0 & features::AT_DEPOT != 0;
        let action = chooser.choose(AgentId(k as u8), state, rng);
        if action == TRANSMIT {
            transmit(w.uavs, w.buffers, w.maps, k);
        } else {
            self.act(u, map, action, at_depot, rng);
        }
        let u = w.uavs.get_mut(k)?;
        // A grounded UAV did not move this step (every move needs it airborne, and landing does
        // not move it), so it stands where the pre-step flags were read.
        debug_assert!(!u.grounded || ((u.x, u.y) == (x, y) && self.at_depot(x, y) == at_depot));
        if !(u.grounded && at_depot) {
            u.fuel -= u.depletion;
        }
        if u.fuel <= 0.0 {
            u.active = false;
        }
        u.last_state = Some(state);
        u.last_action = Some(action);
        u.last_buffer_5 = buffer_5;
        if u.active {
            // Only the refuel task scores the stages.
            if w.kind == TaskKind::Refuel {
                u.stages = self.rules.next_stages(u.stages, state, action);
            }
            if C::READS_REWARDS {
                chooser.reward(AgentId(k as u8), self.rules.reward(w.kind, team, buffer_5, state, action));
            }
        }
        // Whether a UAV's cell is new is not predictable: counted, not branched on.
        w.visited_count += usize::from(w.visited.insert(u.x as usize, u.y as usize));
        Some(u.active)
    }

    /// The reward of UAV `k`'s latest decision, while it is active (an inactive UAV's last
    /// decision earned none).
    pub(crate) fn last_reward(&self, w: &UavWorld, k: usize) -> Option<f64> {
        let u = w.uavs.get(k).filter(|u| u.active)?;
        let (state, action) = (u.last_state?, u.last_action?);
        Some(self.rules.reward(w.kind, w.uavs.len() > 1, u.last_buffer_5, state, action))
    }
}
