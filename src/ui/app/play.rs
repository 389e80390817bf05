//! Playing and running ahead, and their pacing, in one place: how much engine work a frame
//! does, when the next slice is due, and when a goal (the end of an episode or a layer, a
//! moment, the next event, a lesson's step) is reached. Every loop here stops at the next
//! episode once the lab is ending ([`crate::interrupt::is_ending`]).

use std::time::{Duration, Instant};

use super::App;
use crate::engine::Moment;

/// Engine work between two frames while the lab runs ahead: short enough that a key is
/// answered within 50 ms.
pub const SLICE: Duration = Duration::from_millis(20);
/// Time between frames when playing at a set pace.
pub const FRAME: Duration = Duration::from_millis(50);

/// How fast play runs: the work of one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speed {
    Steps(u32),
    Episodes(u32),
    /// Training as fast as the engine goes, with a redraw after every slice.
    Full,
}

pub const SPEEDS: [Speed; 6] =
    [Speed::Steps(1), Speed::Steps(10), Speed::Episodes(1), Speed::Episodes(10), Speed::Episodes(100), Speed::Full];

impl Speed {
    pub(crate) fn label(self) -> String {
        match self {
            Speed::Steps(1) => "1 step/f".into(),
            Speed::Steps(n) => format!("{n} steps/f"),
            Speed::Episodes(1) => "1 ep/f".into(),
            Speed::Episodes(n) => format!("{n} ep/f"),
            Speed::Full => "full speed".into(),
        }
    }
}

/// How much engine work one slice may do while the lab runs ahead (playing at full speed, or
/// finishing a layer, or seeking forward). The engine's results never depend on it: it only
/// decides where the lab pauses to redraw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Budget {
    /// Work until this much time has passed (the live terminal).
    Clock(Duration),
    /// Headless: every request completes at once; full-speed play does this many episodes a tick.
    Unlimited { episodes_per_tick: u64 },
}

/// Where the lab is running to, across slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    EndOfEpisode(u64),
    EndOfLayer(usize),
    Moment(Moment),
    /// Until a forgetting event beyond the first `n` known ones appears.
    NextEvent(usize),
    /// Until the trigger of the lesson's step `n` holds.
    Lesson(usize),
}

impl Goal {
    pub(crate) fn label(self) -> String {
        match self {
            Goal::EndOfEpisode(_) => "finishing the episode".into(),
            Goal::EndOfLayer(l) => format!("finishing layer {}", l + 1),
            Goal::Moment(m) => format!("running to episode {}", m.episode),
            Goal::NextEvent(_) => "running to the next forgetting event".into(),
            Goal::Lesson(_) => "running to the next step".into(),
        }
    }
}

impl App {
    /// How long a driver may wait for input before the next [`super::Action::Tick`] is due:
    /// zero while running ahead, the rest of the frame while playing at a pace, `None` (until
    /// input) when paused.
    pub fn wait(&self, now: Instant) -> Option<Duration> {
        if self.goal.is_some() || self.pending_history.is_some() || (self.playing && self.speed() == Speed::Full) {
            Some(Duration::ZERO)
        } else if self.playing {
            Some(self.next_frame.saturating_duration_since(now))
        } else {
            None
        }
    }

    pub(super) fn stop(&mut self) {
        self.playing = false;
        self.goal = None;
    }

    pub(super) fn start_goal(&mut self, goal: Goal) {
        self.playing = false;
        self.goal = Some(goal);
        self.work();
    }

    /// Every run has ended.
    pub fn all_finished(&self) -> bool {
        self.sides.iter().all(|r| r.lab.is_finished())
    }

    fn goal_reached(&self, goal: Goal) -> bool {
        let lab = self.lead();
        let p = lab.position();
        self.all_finished()
            || match goal {
                Goal::EndOfEpisode(target) => p.episode >= target,
                Goal::EndOfLayer(layer) => p.layer != layer,
                Goal::Moment(m) => lab.moment() >= m,
                Goal::NextEvent(known) => self.listed_events().len() > known,
                Goal::Lesson(i) => self.lesson_step_reached(i),
            }
    }

    /// One slice of engine work toward the goal, or of play.
    pub(super) fn work(&mut self) {
        if self.work_on_history() {
            return;
        }
        let deadline = match self.budget {
            Budget::Clock(d) => Some(Instant::now() + d),
            Budget::Unlimited { .. } => None,
        };
        if let Some(goal) = self.goal {
            while !self.goal_reached(goal) {
                self.advance_for(goal);
                if deadline.is_some_and(|d| Instant::now() >= d) || crate::interrupt::is_ending() {
                    break;
                }
            }
            if self.goal_reached(goal) {
                self.goal = None;
                match goal {
                    Goal::Lesson(i) => self.show_lesson_step(i),
                    // An event is found a few episodes after its drop began; the lab shows the drop.
                    Goal::NextEvent(known) => {
                        if let Some(&(side, event)) = self.listed_events().get(known) {
                            self.go_to_event(side, event);
                        }
                    }
                    _ => {}
                }
            }
        } else if self.playing {
            match self.speed() {
                Speed::Steps(n) => {
                    for _ in 0..n {
                        self.each_side(|side| side.step(true));
                    }
                }
                Speed::Episodes(n) => {
                    for _ in 0..n {
                        if crate::interrupt::is_ending() {
                            break;
                        }
                        self.each_side(super::Side::episode);
                    }
                }
                Speed::Full => match (deadline, self.budget) {
                    (Some(d), _) => {
                        while !self.all_finished() && Instant::now() < d && !crate::interrupt::is_ending() {
                            self.each_side(super::Side::episode);
                        }
                    }
                    (None, Budget::Unlimited { episodes_per_tick }) => {
                        for _ in 0..episodes_per_tick {
                            if crate::interrupt::is_ending() {
                                break;
                            }
                            self.each_side(super::Side::episode);
                        }
                    }
                    (None, Budget::Clock(_)) => {}
                },
            }
            self.next_frame = Instant::now() + FRAME;
            if self.all_finished() {
                self.playing = false;
            }
        }
        self.refresh();
    }

    /// The next unit of work toward a goal: one episode, or, inside a long episode, a few steps.
    fn advance_for(&mut self, goal: Goal) {
        match goal {
            Goal::Moment(m) if m.episode == self.lead().moment().episode => self.each_side(|side| side.lab.step()),
            Goal::NextEvent(_) => {
                self.each_side(super::Side::episode);
                self.each_side(super::Side::refresh_events);
            }
            Goal::Lesson(i) => {
                if self.lesson_step_by_time_step(i) {
                    self.each_side(|side| side.step(false));
                } else {
                    self.each_side(super::Side::episode);
                }
                self.each_side(super::Side::refresh_events);
            }
            _ => self.each_side(super::Side::episode),
        }
    }

    pub(super) fn each_side(&mut self, f: impl FnMut(&mut super::Side)) {
        self.sides.iter_mut().for_each(f);
    }
}
