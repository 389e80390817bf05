//! Replaying one recorded measurement: the random stream and the policy that produced a
//! subtask's score at one episode, so a driver can play that episode again on a changed policy
//! with the same stream ("what if these pairs had not changed?"). Nothing of this runs unless a
//! driver asks: the run only notes, per subtask, which episode measured its score and how.

use super::Engine;
use super::capture::Capture;
use super::core::Measure;
use super::episode::{Source, play_evaluation, play_training};
use super::snapshot::Moment;
use crate::domains::{Domain, Watch};
use crate::ids::SubtaskId;
use crate::learners::{DecisionCounters, Episode, QTrace, Training};
use crate::memory::{LongTermMemory, WorkingMemory};
use crate::rng::Rng;

/// How a probed score was measured.
#[derive(Clone, Debug)]
enum Kind {
    /// A greedy evaluation of the policy.
    Evaluation,
    /// A training episode's own score, with the episode's settings and the long-term memory it
    /// could draw from.
    Training(Training, Vec<LongTermMemory>),
}

/// The measurement behind a subtask's score at one curve row.
#[derive(Clone, Debug)]
pub struct Probe {
    pub row: usize,
    pub(crate) subtask: SubtaskId,
    /// The score the curve holds.
    pub recorded: f64,
    /// The policy whose score it is (every agent's).
    pub policy: Vec<WorkingMemory>,
    /// The policy the measuring episode starts from: the same for an evaluation; for a training
    /// episode, the policy before the episode changed it.
    pub played: Vec<WorkingMemory>,
    rng: Rng,
    kind: Kind,
}

impl Probe {
    /// Whether the score is a training episode's own (Q-learning explores in it; the EA's is
    /// its accepted offspring's), not a greedy evaluation's.
    pub fn trained(&self) -> bool {
        matches!(self.kind, Kind::Training(..))
    }
}

impl<D: Domain> Engine<D> {
    /// The measurement behind `subtask`'s score at curve row `row`, found by replaying the run
    /// from the latest checkpoint before it; `None` for a row not reached yet, or when the lab
    /// is ending ([`crate::interrupt::is_ending`]) before the replay is done.
    pub(crate) fn probe(&self, row: usize, subtask: SubtaskId) -> Option<Probe> {
        let recorded = self.curve.episode(row).get(subtask.index()).copied()?;
        let end = Moment { episode: row as u64 + 1, time_step: 0 };
        let mut at_row = self.clone();
        at_row.seek(end);
        let (measured, trained) = match *at_row.core.recorded_measures.get(subtask.index())? {
            Measure::Never => return None,
            Measure::Evaluated(e) => (e, false),
            Measure::Trained(e) => (e, true),
        };
        let start = Moment { episode: measured, time_step: 0 };
        let mut replay = self.clone();
        replay.rewind(start);
        if replay.moment() > start {
            return None;
        }
        replay.capture = Some(Capture { subtask, row, trained, latest: None, taken: None });
        // Played, not skipped ahead: the capture must see the measurement happen.
        while !replay.core.position.finished && replay.moment() < end {
            if crate::interrupt::is_ending() {
                return None;
            }
            replay.run_episode();
        }
        let (rng, played, training) = replay.capture.take()?.taken?;
        let (policy, kind) = match training {
            // The policy the episode left, before any averaging at its layer's end.
            Some(training) => (at_row.recorded_policies().to_vec(), Kind::Training(training, at_row.core.ltm.clone())),
            None => (played.clone(), Kind::Evaluation),
        };
        Some(Probe { row, subtask, recorded, policy, played, rng, kind })
    }

    /// The probe's episode played again from `played` instead of the probe's own starting
    /// policy (which gives the recorded score), with `watch` seeing every decision.
    pub(crate) fn replay_probe<W: Watch>(&self, probe: &Probe, played: &[WorkingMemory], watch: &mut W) -> f64 {
        let mut rng = probe.rng.clone();
        let mut counters = DecisionCounters::default();
        match &probe.kind {
            Kind::Evaluation => {
                let mut scratch = self.scratch.clone();
                let source = Source::Copy(played);
                play_evaluation(
                    &self.domain,
                    &self.setup,
                    &mut scratch,
                    source,
                    probe.subtask,
                    &mut rng,
                    &mut counters,
                    watch,
                );
                self.domain.score(&scratch.world)
            }
            Kind::Training(training, ltm) => {
                let info = self.domain.info();
                let mut world = self.domain.new_world();
                let mut tables = played.to_vec();
                let mut marks = vec![vec![0u8; info.states]; info.agents()];
                let mut trace = QTrace::new(info.agents());
                self.domain.reset(&mut world, probe.subtask, &mut rng);
                let episode = Episode {
                    world: &mut world,
                    tables: &mut tables,
                    marks: &mut marks,
                    trace: &mut trace,
                    rng: &mut rng,
                    counters: &mut counters,
                    tried: None,
                };
                play_training(&self.domain, &self.setup, *training, episode, ltm, watch, true);
                self.domain.score(&world)
            }
        }
    }
}
