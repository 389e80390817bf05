//! What happens inside and at the ends of episodes and layers: training, acceptance, measuring
//! every subtask, long-term memory, re-evaluation. What the learner decides in each of them is
//! its own ([`crate::learners::Learner`]); this file names no learner.

use super::Engine;
use super::core::{Measure, Scratch};
use super::record::{EpisodeOutcome, LayerEnd, PolicySnapshot};
use super::setup::Setup;
use crate::domains::{Domain, Watch};
use crate::ids::SubtaskId;
use crate::learners::{DecisionCounters, Episode, Training, TriedPairs, marks as episode_marks};
use crate::memory::LongTermMemory;
use crate::memory::WorkingMemory;
use crate::rng::Rng;
use crate::scenario::MemoryKind;

fn subtask_id(index: usize) -> SubtaskId {
    SubtaskId(u8::try_from(index).unwrap_or(u8::MAX))
}

impl<D: Domain> Engine<D> {
    /// One time step (or the rest of the episode) of training, then the episode's end if due.
    pub(super) fn advance(&mut self, to_end: bool) {
        if self.core.position.finished {
            return;
        }
        self.checkpoint_if_due(!to_end);
        if !self.core.position.in_episode {
            self.begin_episode();
        }
        let decisions = self.train(to_end);
        self.core.counters.agent_steps += decisions;
        self.core.counters.trained_steps += decisions;
        if self.domain.is_finished(&self.core.world) {
            self.end_episode();
        }
    }

    fn begin_episode(&mut self) {
        let subtask = self.plan().subtask;
        if self.capture.as_ref().is_some_and(|c| c.subtask == subtask) {
            let training = self.training();
            if let Some(capture) = &mut self.capture {
                capture.seen_training(&self.core.rng, &self.core.parent, training);
            }
        }
        let copy = self.setup.learner().trains_copy();
        let core = &mut self.core;
        if copy {
            core.offspring.clone_from(&core.parent);
        }
        core.marks.iter_mut().for_each(|m| m.fill(0));
        core.trace.clear();
        self.domain.reset(&mut core.world, subtask, &mut core.rng);
        core.position.in_episode = true;
    }

    /// The settings of the running (or next) training episode.
    pub(super) fn training(&self) -> Training {
        let plan = self.plan();
        Training {
            layer_episode: self.core.position.layer_episode,
            layer_episodes: plan.episodes,
            mutation_rate: plan.mutation_rate,
            epsilon: plan.epsilon,
            final_cll: self.is_final_layer() && self.setup.memory() == MemoryKind::Cll,
        }
    }

    fn train(&mut self, to_end: bool) -> u64 {
        let training = self.training();
        let (setup, domain, core) = (&self.setup, &self.domain, &mut self.core);
        let tables = if setup.learner().trains_copy() { &mut core.offspring } else { &mut core.parent };
        let episode = Episode {
            world: &mut core.world,
            tables,
            marks: &mut core.marks,
            trace: &mut core.trace,
            rng: &mut core.rng,
            counters: &mut core.counters.decisions,
            tried: Some(&mut core.tried),
        };
        play_training(domain, setup, training, episode, &core.ltm, &mut (), to_end)
    }

    /// Plays `subtask` greedily, without changing the policy: the parent, or the copy the
    /// running episode trained. An evaluation that writes plays a throw-away copy.
    fn evaluate(&mut self, from_parent: bool, subtask: SubtaskId) -> f64 {
        if let Some(capture) = self.capture.as_mut().filter(|c| c.subtask == subtask) {
            let source = if from_parent { &self.core.parent } else { &self.core.offspring };
            capture.seen_evaluation(&self.core.rng, source);
        }
        // The episode whose end runs this evaluation (a layer's re-evaluation follows its last).
        let position = self.core.position;
        let during = if position.in_episode { position.episode } else { position.episode.saturating_sub(1) };
        if let Some(slot) = self.core.measured_at.get_mut(subtask.index()) {
            *slot = Measure::Evaluated(during);
        }
        let (setup, domain, core, scratch) = (&self.setup, &self.domain, &mut self.core, &mut self.scratch);
        let tables = if from_parent { &mut core.parent } else { &mut core.offspring };
        let source = if setup.rule().evaluation_writes() { Source::Copy(tables) } else { Source::InPlace(tables) };
        let steps = play_evaluation(
            domain,
            setup,
            scratch,
            source,
            subtask,
            &mut core.rng,
            &mut core.counters.decisions,
            &mut (),
        );
        core.counters.agent_steps += steps;
        domain.score(&scratch.world)
    }

    /// Counts the episode's mutations that drew an action an earlier layer's end had for the
    /// state (`DecisionCounters::prior_draws`), from the episode's marks, for learners that
    /// mutate.
    fn tally_prior_draws(&mut self) {
        let learner = self.setup.learner();
        if !self.prior_draws || !learner.mutates() || self.layer_ends.is_empty() {
            return;
        }
        let core = &mut self.core;
        let trained = if learner.trains_copy() { &core.offspring } else { &core.parent };
        for (agent, (marks, table)) in core.marks.iter().zip(trained).enumerate() {
            for (s, &m) in marks.iter().enumerate() {
                if m & episode_marks::MUTATED == 0 {
                    continue;
                }
                let Some(action) = table.action(crate::ids::StateId(s as u16)) else { continue };
                let prior = self
                    .layer_ends
                    .iter()
                    .filter_map(|e| e.policies.get(agent).and_then(|p| p.masks.get(s)))
                    .any(|mask| mask & (1 << action.0) != 0);
                if prior {
                    core.counters.decisions.prior_draws += 1;
                    if m & episode_marks::CHANGED != 0 {
                        core.counters.decisions.prior_changes += 1;
                    }
                }
            }
        }
    }

    fn end_episode(&mut self) {
        self.tally_prior_draws();
        let plan = self.plan();
        let (current, halt_at, budget) = (plan.subtask.index(), plan.halt_at, plan.episodes);
        let score = self.domain.score(&self.core.world);
        let copy = self.setup.learner().trains_copy();
        let best = self.core.best.get(current).copied().unwrap_or(0.0);
        let accepted = self.setup.rule().accepts(score, best, self.core.position.episode == 0);
        if accepted {
            let mut scores = self.core.best.clone();
            for (j, slot) in scores.iter_mut().enumerate() {
                // The trained policy: the accepted copy, or the policy trained in place.
                *slot = if j == current { score } else { self.evaluate(!copy, subtask_id(j)) };
            }
            if let Some(slot) = self.core.measured_at.get_mut(current) {
                *slot = Measure::Trained(self.core.position.episode);
            }
            if copy {
                std::mem::swap(&mut self.core.parent, &mut self.core.offspring);
            }
            self.core.best = scores;
        }
        self.curve.push(&self.core.best);
        self.core.recorded_measures.clone_from(&self.core.measured_at);
        if let Some(capture) = &mut self.capture {
            capture.recorded(self.curve.len() - 1);
        }
        let position = &mut self.core.position;
        self.core.last = Some(EpisodeOutcome { episode: position.episode, layer: position.layer, score, accepted });
        position.episode += 1;
        position.layer_episode += 1;
        position.in_episode = false;
        let halted = halt_at.is_some_and(|h| self.core.best.get(current).is_some_and(|b| *b >= h));
        let layer_end = position.layer_episode >= budget || halted;
        if layer_end {
            self.end_layer();
        }
        self.recorded_ahead(layer_end);
    }

    fn end_layer(&mut self) {
        let layer = self.core.position.layer;
        let final_layer = self.is_final_layer();
        let learner = *self.setup.rule();
        let policies = self.core.parent.iter().map(|t| PolicySnapshot::of(&learner.layer_end_reading(t))).collect();
        let scores = self.core.best.clone();
        // A prefix runs as LL and keeps the tables a fork into CLL stores ([`super::fork`]).
        if let Some(kept) = self.prefix_tables.as_mut().filter(|_| !final_layer) {
            kept.push(self.core.parent.clone());
        }
        let cll = self.setup.memory() == MemoryKind::Cll && self.prefix_tables.is_none();
        let mut before_averaging = None;
        if cll && !final_layer {
            let tag = u16::try_from(layer).unwrap_or(u16::MAX);
            for (ltm, table) in self.core.ltm.iter_mut().zip(&self.core.parent) {
                ltm.store_layer(table, tag);
            }
            if learner.kind().merges_long_term() && layer + 2 == self.setup.layers.len() {
                // Kept: the layer's last scores measured these tables, not the merged ones.
                before_averaging = Some(self.core.parent.clone());
                for (table, ltm) in self.core.parent.iter_mut().zip(&self.core.ltm) {
                    learner.merge_long_term(table, ltm);
                }
            }
        }
        let reevaluated = (learner.kind().reevaluates_at_layer_end() && !final_layer).then(|| {
            let fresh: Vec<f64> = (0..self.core.best.len()).map(|j| self.evaluate(true, subtask_id(j))).collect();
            self.core.best.clone_from(&fresh);
            fresh
        });
        self.layer_ends.push(LayerEnd {
            layer,
            episodes: self.core.position.layer_episode,
            end_episode: self.core.position.episode,
            scores,
            reevaluated,
            policies,
            before_averaging,
            ltm_entries: self.core.ltm.iter().map(LongTermMemory::len).collect(),
            counters: self.core.counters,
            tried: self.core.tried.iter().map(TriedPairs::count).collect(),
        });
        self.core.tried.iter_mut().for_each(TriedPairs::clear);
        let position = &mut self.core.position;
        if final_layer {
            position.finished = true;
        } else {
            position.layer += 1;
            position.layer_episode = 0;
            self.pin();
        }
    }
}

/// The policy an evaluation plays: a copy (when the evaluation writes, as the EA's and a learning
/// Q-learning evaluation do), or the policy itself (a frozen Q-learning evaluation).
pub(super) enum Source<'a> {
    Copy(&'a [WorkingMemory]),
    InPlace(&'a mut [WorkingMemory]),
}

/// One evaluation episode of `subtask` in the scratch world: the one definition of how a policy
/// is measured, used by the run and by replays of its evaluations ([`super::probe`]). `watch`
/// sees every decision. Returns the agent decisions made.
#[allow(clippy::too_many_arguments)]
pub(super) fn play_evaluation<D: Domain, W: Watch>(
    domain: &D,
    setup: &Setup,
    scratch: &mut Scratch<D>,
    source: Source<'_>,
    subtask: SubtaskId,
    rng: &mut Rng,
    counters: &mut DecisionCounters,
    watch: &mut W,
) -> u64 {
    scratch.marks.iter_mut().for_each(|m| m.fill(0));
    scratch.trace.clear();
    domain.reset(&mut scratch.world, subtask, rng);
    let tables = match source {
        Source::Copy(tables) => {
            scratch.tables.clone_from_slice(tables);
            &mut scratch.tables[..]
        }
        Source::InPlace(tables) => tables,
    };
    let episode = Episode {
        world: &mut scratch.world,
        tables,
        marks: &mut scratch.marks,
        trace: &mut scratch.trace,
        rng,
        counters,
        tried: None,
    };
    setup.rule().play_evaluation(domain, episode, watch)
}

/// One time step (or the rest) of a training episode: the one definition of how the learners
/// train, used by the run and by replays of its episodes ([`super::probe`]). `watch` sees every
/// decision. Returns the agent decisions made.
pub(super) fn play_training<D: Domain, W: Watch>(
    domain: &D,
    setup: &Setup,
    training: Training,
    episode: Episode<'_, D::World>,
    ltm: &[LongTermMemory],
    watch: &mut W,
    to_end: bool,
) -> u64 {
    setup.rule().play_training(domain, training, episode, ltm, watch, to_end)
}
