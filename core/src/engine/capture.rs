//! What a replay records of one subtask's measurements while a probe looks for one
//! ([`super::probe`]).

use crate::ids::SubtaskId;
use crate::learners::Training;
use crate::memory::WorkingMemory;
use crate::rng::Rng;

/// What a replay of the run records of the measurements of one subtask.
#[derive(Clone, Debug)]
pub(super) struct Capture {
    pub(crate) subtask: SubtaskId,
    /// The curve row whose score is wanted, and whether a training episode measured it.
    pub(crate) row: usize,
    pub(crate) trained: bool,
    pub(crate) latest: Option<(Rng, Vec<WorkingMemory>, Option<Training>)>,
    pub(crate) taken: Option<(Rng, Vec<WorkingMemory>, Option<Training>)>,
}

impl Capture {
    /// An evaluation of the subtask is about to run with this stream on this policy.
    pub(crate) fn seen_evaluation(&mut self, rng: &Rng, source: &[WorkingMemory]) {
        if !self.trained {
            self.latest = Some((rng.clone(), source.to_vec(), None));
        }
    }

    /// A training episode of the subtask is about to start with this stream from this policy.
    pub(crate) fn seen_training(&mut self, rng: &Rng, start: &[WorkingMemory], training: Training) {
        if self.trained {
            self.latest = Some((rng.clone(), start.to_vec(), Some(training)));
        }
    }

    /// Curve row `row` has been recorded.
    pub(crate) fn recorded(&mut self, row: usize) {
        if row == self.row {
            self.taken = self.latest.clone();
        }
    }
}
