//! Moving through a run: saved moments (checkpoints) to go back to, and the records of a later
//! point the run had reached, kept when it goes back, to go forward again without training.
//!
//! A run is deterministic, so a checkpoint restored and stepped replays it exactly, and a
//! record kept from ahead is what the run would record again. Checkpoints come in tiers, each
//! bounded, so that any moment a driver has reached is at most `spacing` episodes
//! (or [`STEP_SPACING`] time steps) of replay away:
//! - `Pinned`: the run's start and every layer's start, kept for good (layers + 1);
//! - `Sparse`: with navigation on, one every `spacing` episodes (`spacing` is the run's budget
//!   over [`SPARSE`], at least 16), so at most [`SPARSE`] + 1 of them;
//! - `Recent`: those a driver asks for ([`Engine::remember`]), the latest [`RECENT`];
//! - `Step`: with navigation on, one every [`STEP_SPACING`] time steps while the run moves a
//!   step at a time, in the latest two episodes only.
//!
//! Nothing here runs during training unless a driver turned navigation on or asked for a moment
//! (`cll run` and `cll batch` pay nothing).

use super::Engine;
use super::saved::{Ahead, Checkpoint, RECENT, STEP_SPACING, Tier};
use super::snapshot::Moment;
use crate::domains::Domain;

impl<D: Domain> Engine<D> {
    /// Turns on the checkpoints that keep every moment of the run close (see the module's doc).
    pub(crate) fn navigate(&mut self) {
        self.timeline.navigation = true;
    }

    /// Saves the current moment so that [`Engine::seek`] can return to it quickly; the latest
    /// [`RECENT`] such moments are kept.
    pub(crate) fn remember(&mut self) {
        self.save(Tier::Recent);
        let recent: Vec<usize> = self
            .timeline
            .checkpoints
            .iter()
            .enumerate()
            .filter(|(_, c)| c.tier == Tier::Recent)
            .map(|(i, _)| i)
            .collect();
        if recent.len() > RECENT {
            let drop: Vec<usize> = recent[..recent.len() - RECENT].to_vec();
            let mut i = 0;
            self.timeline.checkpoints.retain(|_| {
                i += 1;
                !drop.contains(&(i - 1))
            });
        }
    }

    /// Saves the current moment for good (the run's start, a layer's start).
    pub(super) fn pin(&mut self) {
        self.save(Tier::Pinned);
    }

    /// Called before every step of training: the sparse and step checkpoints due now.
    pub(super) fn checkpoint_if_due(&mut self, single_step: bool) {
        if !self.timeline.navigation {
            return;
        }
        let m = self.moment();
        if m.time_step == 0 && m.episode.is_multiple_of(self.timeline.spacing) && !self.saved_at(m) {
            self.save(Tier::Sparse);
        } else if single_step && m.time_step > 0 && m.time_step.is_multiple_of(STEP_SPACING) && !self.saved_at(m) {
            self.save(Tier::Step);
            // Step checkpoints of the latest two episodes only.
            let keep_from = m.episode.saturating_sub(1);
            self.timeline.checkpoints.retain(|c| c.tier != Tier::Step || c.moment.episode >= keep_from);
        }
    }

    fn saved_at(&self, m: Moment) -> bool {
        self.timeline.checkpoints.last().is_some_and(|c| c.moment == m)
    }

    fn save(&mut self, tier: Tier) {
        let moment = self.moment();
        let checkpoints = &mut self.timeline.checkpoints;
        // A moment saved twice keeps the longer-lived tier.
        if let Some(last) = checkpoints.last_mut().filter(|c| c.moment == moment) {
            if tier == Tier::Pinned || (tier == Tier::Sparse && last.tier != Tier::Pinned) {
                last.tier = tier;
            }
            return;
        }
        let checkpoint = Checkpoint {
            core: self.core.clone(),
            curve_len: self.curve.len(),
            layer_ends_len: self.layer_ends.len(),
            moment,
            tier,
        };
        let at = checkpoints.partition_point(|c| c.moment < moment);
        checkpoints.insert(at, checkpoint);
    }

    /// Returns the run to the latest checkpoint not after `target` (if `target` is earlier than
    /// now), keeping what it had recorded beyond it; stepping forward from there reaches `target`
    /// exactly.
    pub(crate) fn rewind(&mut self, target: Moment) {
        if target >= self.moment() {
            return;
        }
        let Some(at) = self.timeline.checkpoints.iter().rposition(|c| c.moment <= target) else { return };
        let checkpoint = self.timeline.checkpoints[at].clone();
        // Everything recorded after the checkpoint goes ahead, in front of what was ahead already.
        let values = self.curve.split_off(checkpoint.curve_len);
        let ends = self.layer_ends.split_off(checkpoint.layer_ends_len);
        let later = self.timeline.checkpoints.split_off(at + 1);
        let ahead = match self.timeline.ahead.take() {
            Some(old) => Ahead {
                values: [values, old.values[old.used..].to_vec()].concat(),
                used: 0,
                layer_ends: [ends, old.layer_ends[old.used_ends..].to_vec()].concat(),
                used_ends: 0,
                checkpoints: later.into_iter().chain(old.checkpoints).collect(),
            },
            None => Ahead { values, used: 0, layer_ends: ends, used_ends: 0, checkpoints: later },
        };
        self.timeline.ahead = Some(ahead);
        self.core = checkpoint.core;
    }

    /// Moves the run to `target`: backwards by restoring the latest checkpoint not after it and
    /// replaying; forwards by restoring a checkpoint kept from ahead (if the run had been there)
    /// and stepping. Stops early at the end of the run, or if the lab is ending.
    pub(crate) fn seek(&mut self, target: Moment) {
        self.rewind(target);
        self.fast_forward(target);
        while !self.core.position.finished && self.moment() < target && !crate::interrupt::is_ending() {
            if target.episode > self.core.position.episode {
                self.run_episode();
            } else {
                self.step();
            }
        }
    }

    /// Jumps to the latest checkpoint kept from ahead that is not after `target` (if the run
    /// had been there), so that stepping from it reaches `target` without training again.
    pub(crate) fn fast_forward(&mut self, target: Moment) {
        let now = self.moment();
        let Some(ahead) = &mut self.timeline.ahead else { return };
        let Some(at) = ahead.checkpoints.iter().rposition(|c| c.moment <= target && c.moment > now) else { return };
        let rest = ahead.checkpoints.split_off(at + 1);
        let passed = std::mem::replace(&mut ahead.checkpoints, rest);
        let Some(checkpoint) = passed.last().cloned() else { return };
        let rows = checkpoint.curve_len.saturating_sub(self.curve.len());
        let stride = self.curve.subtasks();
        let end = (ahead.used + rows * stride).min(ahead.values.len());
        self.curve.extend(&ahead.values[ahead.used..end]);
        ahead.used = end;
        let ends = checkpoint.layer_ends_len.saturating_sub(self.layer_ends.len());
        let end = (ahead.used_ends + ends).min(ahead.layer_ends.len());
        self.layer_ends.extend_from_slice(&ahead.layer_ends[ahead.used_ends..end]);
        ahead.used_ends = end;
        self.timeline.checkpoints.extend(passed);
        self.core = checkpoint.core;
    }

    /// The run has just recorded a curve row (and maybe a layer end): what was kept from ahead
    /// is now behind by that much.
    pub(super) fn recorded_ahead(&mut self, layer_end: bool) {
        let now = self.moment();
        let stride = self.curve.subtasks();
        let Some(ahead) = &mut self.timeline.ahead else { return };
        ahead.used = (ahead.used + stride).min(ahead.values.len());
        if layer_end {
            ahead.used_ends = (ahead.used_ends + 1).min(ahead.layer_ends.len());
        }
        ahead.checkpoints.retain(|c| c.moment > now);
        if ahead.used >= ahead.values.len() && ahead.checkpoints.is_empty() {
            self.timeline.ahead = None;
        }
    }
}
