//! What happens inside and at the ends of episodes and layers: the learners' decisions,
//! acceptance, measuring every subtask, long-term memory, re-evaluation.

use super::{Engine, EpisodeOutcome, LayerEnd, PolicySnapshot};
use crate::domains::{Chooser, Domain};
use crate::ids::SubtaskId;
use crate::learners::qlearning::average_from_long_term;
use crate::learners::{EaActor, QActor, ea};
use crate::memory::LongTermMemory;
use crate::rng::Rng;
use crate::scenario::profile::{Evaluation, PairStats, QCll};
use crate::scenario::{LearnerKind, MemoryKind};

/// Runs one time step, or the rest of the episode, and tells the chooser when the episode ends.
fn drive<D: Domain, C: Chooser>(domain: &D, world: &mut D::World, chooser: &mut C, rng: &mut Rng, to_end: bool) -> u64 {
    let decisions =
        if to_end { domain.run_to_end(world, chooser, rng) } else { u64::from(domain.step(world, chooser, rng)) };
    if domain.is_finished(world) {
        chooser.finish_episode();
    }
    decisions
}

fn subtask_id(index: usize) -> SubtaskId {
    SubtaskId(u8::try_from(index).unwrap_or(u8::MAX))
}

impl<D: Domain> Engine<D> {
    /// One time step (or the rest of the episode) of training, then the episode's end if due.
    pub(super) fn advance(&mut self, to_end: bool) {
        if self.core.position.finished {
            return;
        }
        if !self.core.position.in_episode {
            self.begin_episode();
        }
        let decisions = self.train(to_end);
        self.core.counters.agent_steps += decisions;
        if self.domain.is_finished(&self.core.world) {
            self.end_episode();
        }
    }

    fn begin_episode(&mut self) {
        let subtask = self.plan().subtask;
        let ea = self.setup.learner() == LearnerKind::Ea;
        let core = &mut self.core;
        if ea {
            core.offspring.clone_from(&core.parent);
        }
        core.marks.iter_mut().for_each(|m| m.fill(0));
        core.trace.clear();
        self.domain.reset(&mut core.world, subtask, &mut core.rng);
        core.position.in_episode = true;
    }

    /// Q-learning's exploitation parameter for this episode (REFERENCE-SIM §7.5): the layer's fixed
    /// value or k / G, and 1 on the layer's last episode.
    fn epsilon(&self) -> f64 {
        let plan = self.plan();
        let k = self.core.position.layer_episode;
        if k + 1 >= plan.episodes { 1.0 } else { plan.epsilon.unwrap_or(k as f64 / plan.episodes as f64) }
    }

    fn train(&mut self, to_end: bool) -> u64 {
        let rate = self.plan().mutation_rate;
        let epsilon = self.epsilon();
        let final_cll = self.is_final_layer() && self.setup.memory() == MemoryKind::Cll;
        let (setup, domain, core) = (&self.setup, &self.domain, &mut self.core);
        match setup.learner() {
            LearnerKind::Ea => {
                let ea = setup.ea();
                let mut actor = EaActor {
                    tables: &mut core.offspring,
                    marks: &mut core.marks,
                    rate,
                    draw: ea.draw,
                    ltm: final_cll.then_some((&core.ltm[..], ea.ltm_probability)),
                    counters: &mut core.counters.decisions,
                };
                drive(domain, &mut core.world, &mut actor, &mut core.rng, to_end)
            }
            LearnerKind::Q => {
                let sample = final_cll && setup.options.q_cll == QCll::AverageAndSample;
                let mut actor = QActor {
                    tables: &mut core.parent,
                    marks: &mut core.marks,
                    trace: &mut core.trace,
                    epsilon,
                    learn: true,
                    params: setup.q(),
                    ltm: sample.then_some((&core.ltm[..], setup.scenario.ltm_probability)),
                    counters: &mut core.counters.decisions,
                };
                drive(domain, &mut core.world, &mut actor, &mut core.rng, to_end)
            }
        }
    }

    /// Plays `subtask` greedily, without changing the policy: the EA on a throw-away copy with
    /// mutation off; Q-learning frozen, or on a learning throw-away copy (`compat-2014`).
    fn evaluate(&mut self, from_parent: bool, subtask: SubtaskId) -> f64 {
        let (setup, domain, core, scratch) = (&self.setup, &self.domain, &mut self.core, &mut self.scratch);
        scratch.marks.iter_mut().for_each(|m| m.fill(0));
        scratch.trace.clear();
        domain.reset(&mut scratch.world, subtask, &mut core.rng);
        let steps = match setup.learner() {
            LearnerKind::Ea => {
                scratch.tables.clone_from(if from_parent { &core.parent } else { &core.offspring });
                ea::play_unmutated(
                    domain,
                    &mut scratch.world,
                    &mut scratch.tables,
                    &mut scratch.marks,
                    setup.ea().draw,
                    &mut core.counters.decisions,
                    &mut core.rng,
                )
            }
            LearnerKind::Q => {
                let learning = setup.options.evaluation == Evaluation::Learning;
                let tables = if learning {
                    scratch.tables.clone_from(&core.parent);
                    &mut scratch.tables
                } else {
                    &mut core.parent
                };
                let mut actor = QActor {
                    tables,
                    marks: &mut scratch.marks,
                    trace: &mut scratch.trace,
                    epsilon: 1.0,
                    learn: learning,
                    params: setup.q(),
                    ltm: None,
                    counters: &mut core.counters.decisions,
                };
                drive(domain, &mut scratch.world, &mut actor, &mut core.rng, true)
            }
        };
        core.counters.agent_steps += steps;
        domain.score(&scratch.world)
    }

    fn end_episode(&mut self) {
        let plan = self.plan();
        let (current, halt_at, budget) = (plan.subtask.index(), plan.halt_at, plan.episodes);
        let score = self.domain.score(&self.core.world);
        let ea = self.setup.learner() == LearnerKind::Ea;
        let accepted = !ea || {
            let best = self.core.best.get(current).copied().unwrap_or(0.0);
            self.core.position.episode == 0 || score > best || (self.setup.ea().accept_ties && score >= best)
        };
        if accepted {
            let mut scores = self.core.best.clone();
            for (j, slot) in scores.iter_mut().enumerate() {
                *slot = if j == current { score } else { self.evaluate(!ea, subtask_id(j)) };
            }
            if ea {
                std::mem::swap(&mut self.core.parent, &mut self.core.offspring);
            }
            self.core.best = scores;
        }
        self.curve.push(&self.core.best);
        let position = &mut self.core.position;
        self.core.last = Some(EpisodeOutcome { episode: position.episode, layer: position.layer, score, accepted });
        position.episode += 1;
        position.layer_episode += 1;
        position.in_episode = false;
        let halted = halt_at.is_some_and(|h| self.core.best.get(current).is_some_and(|b| *b >= h));
        if position.layer_episode >= budget || halted {
            self.end_layer();
        }
    }

    fn end_layer(&mut self) {
        let layer = self.core.position.layer;
        let final_layer = self.is_final_layer();
        let ea = self.setup.learner() == LearnerKind::Ea;
        let q = self.setup.q();
        let updated = !ea && self.setup.options.pair_stats == PairStats::UpdatedRow;
        let policies = self
            .core
            .parent
            .iter()
            .map(|t| if updated { PolicySnapshot::after_update(t, q.alpha, q.gamma) } else { PolicySnapshot::of(t) })
            .collect();
        let scores = self.core.best.clone();
        let cll = self.setup.memory() == MemoryKind::Cll;
        if cll && !final_layer {
            let tag = u16::try_from(layer).unwrap_or(u16::MAX);
            for (ltm, table) in self.core.ltm.iter_mut().zip(&self.core.parent) {
                ltm.store_layer(table, tag);
            }
            if !ea && layer + 2 == self.setup.layers.len() {
                for (table, ltm) in self.core.parent.iter_mut().zip(&self.core.ltm) {
                    average_from_long_term(table, ltm);
                }
            }
        }
        let reevaluated = (ea && !final_layer).then(|| {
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
            ltm_entries: self.core.ltm.iter().map(LongTermMemory::len).collect(),
        });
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
