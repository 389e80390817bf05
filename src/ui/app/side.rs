//! One run as the lab shows it (two with `--memory both`, the LL side and the CLL side): the
//! run and the forgetting events found in it so far.

use crate::engine::Moment;
use crate::lab::Lab;
use crate::metrics::events::EventFinder;
use crate::scenario::MemoryKind;

/// Saved moments: one every this many episodes while running, for fast stepping back.
const CHECKPOINT_EVERY: u64 = 10;

#[derive(Clone, Debug)]
pub struct Side {
    pub lab: Lab,
    pub(crate) events: EventFinder,
}

impl Side {
    pub(crate) fn new(mut lab: Lab) -> Self {
        lab.navigate();
        lab.count_prior_draws();
        let mut side = Self { lab, events: EventFinder::default() };
        side.refresh_events();
        side
    }

    pub(super) fn refresh_events(&mut self) {
        self.lab.update_events(&mut self.events);
    }

    /// The forgetting events up to the present.
    pub fn events_now(&self) -> &[crate::metrics::ForgettingEvent] {
        self.events.up_to(self.lab.curve().len())
    }

    pub(crate) fn memory(&self) -> MemoryKind {
        self.lab.setup().memory()
    }

    /// Saves the moment before an episode starts, every [`CHECKPOINT_EVERY`] episodes, or always
    /// when `always` (stepping by hand).
    pub(super) fn remember_at_episode_start(&mut self, always: bool) {
        let m = self.lab.moment();
        if m.time_step == 0 && !self.lab.is_finished() && (always || m.episode.is_multiple_of(CHECKPOINT_EVERY)) {
            self.lab.remember();
        }
    }

    /// One time step, saving the moment first if it starts an episode.
    pub(super) fn step(&mut self, always_remember: bool) {
        self.remember_at_episode_start(always_remember);
        self.lab.step();
    }

    /// The rest of the current (or the next) episode.
    pub(super) fn episode(&mut self) {
        self.remember_at_episode_start(false);
        self.lab.run_episode();
    }

    /// Back one time step; from an episode's start, to the last step of the episode before.
    pub(super) fn back_one_step(&mut self) {
        let m = self.lab.moment();
        if m.time_step > 0 {
            self.lab.seek(Moment { episode: m.episode, time_step: m.time_step - 1 });
        } else if m.episode > 0 {
            let start = Moment { episode: m.episode - 1, time_step: 0 };
            self.lab.seek(start);
            let length = self.lab.snapshot().episode_length;
            if length > 1 {
                self.lab.seek(Moment { episode: m.episode - 1, time_step: length - 1 });
            }
        }
    }
}
