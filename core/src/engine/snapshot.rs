//! What drivers read from the engine: where the run is and what every memory holds.

use super::record::{Counters, EpisodeOutcome, LayerEnd, ScoreCurve};
use super::setup::Setup;
use crate::domains::{DomainInfo, WorldRef};
use crate::memory::{LongTermMemory, WorkingMemory};

/// Where a run stands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Position {
    /// Current layer (0-based; the last layer once finished).
    pub layer: usize,
    /// Episodes finished in the current layer.
    pub layer_episode: u64,
    /// Episodes finished in the whole run.
    pub episode: u64,
    /// An episode has started and not yet ended.
    pub in_episode: bool,
    /// Every layer has ended.
    pub finished: bool,
}

/// A point in a run's time: `time_step` steps into episode `episode` (0-based). Moments are
/// totally ordered; `(e, 0)` is the moment before episode `e` starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct Moment {
    pub episode: u64,
    pub time_step: usize,
}

impl Position {
    /// The moment of this position, given the time step of the running episode.
    pub(crate) fn at(self, time_step: usize) -> Moment {
        Moment { episode: self.episode, time_step: if self.in_episode { time_step } else { 0 } }
    }
}

/// A borrowed view of the whole engine at one moment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot<'a> {
    pub setup: &'a Setup,
    pub info: &'a DomainInfo,
    pub position: Position,
    /// Time steps done in the running episode (0 between episodes).
    pub time_step: usize,
    /// Time steps an episode of the current layer lasts.
    pub episode_length: usize,
    /// Every agent's policy (the EA's parent).
    pub policies: &'a [WorkingMemory],
    /// The copy the running episode trains (the EA's offspring), for a learner that trains a
    /// copy, while an episode runs.
    pub candidate: Option<&'a [WorkingMemory]>,
    /// Per agent and state, the marks of the running or last episode (see `learners::marks`).
    pub marks: &'a [Vec<u8>],
    pub ltm: &'a [LongTermMemory],
    /// The best (recorded) score of every subtask.
    pub(crate) best: &'a [f64],
    pub world: WorldRef<'a>,
    pub last: Option<EpisodeOutcome>,
    pub curve: &'a ScoreCurve,
    pub layer_ends: &'a [LayerEnd],
    pub counters: Counters,
    /// For a learner that explores in training (Q-learning): the subtask whose latest score is
    /// its training episode's own (that episode explores; World's `episode` row shows what it
    /// played), not a greedy evaluation of the policy the other panels show.
    pub scored_in_training: Option<usize>,
}

impl Snapshot<'_> {
    pub fn moment(&self) -> Moment {
        self.position.at(self.time_step)
    }
}
