//! Guided mode: a lesson's steps, shown one at a time as their triggers hold.

use super::play::Goal;
use super::{App, Side};
use crate::claim::Verdict;
use crate::lesson::{Lesson, Since};

/// The lesson and the step on screen.
#[derive(Clone, Debug)]
pub struct Guide {
    pub lesson: Lesson,
    /// The step whose narration is shown (none before the first).
    pub shown: Option<usize>,
    /// What had happened when the wait for the next step began.
    since: Since,
    /// The shown step's claims, measured when it was shown.
    pub verdicts: Vec<Verdict>,
}

impl Guide {
    pub fn new(lesson: Lesson) -> Self {
        Self { lesson, shown: None, since: Since::default(), verdicts: Vec::new() }
    }
}

impl App {
    /// Whether every step of the lesson has been shown.
    pub fn lesson_done(&self) -> bool {
        self.guide.as_ref().is_some_and(|g| g.shown.is_some_and(|i| i + 1 >= g.lesson.steps.len()))
    }

    /// Runs on to the lesson's next step (opening its run first if it names one).
    pub(super) fn advance_lesson(&mut self) {
        let Some(guide) = &self.guide else {
            self.notice = Some("Enter moves a walkthrough on; this is not one (try cll walkthrough)".into());
            return;
        };
        let next = guide.shown.map_or(0, |i| i + 1);
        let Some(open) = guide.lesson.steps.get(next).map(|s| s.open.clone()) else {
            self.notice = Some("the lesson is over; q quits".into());
            return;
        };
        self.stop();
        if let Some(open) = open {
            match crate::lesson::open(&open) {
                Ok(lab) => {
                    self.sides = vec![Side::new(lab)];
                    self.agent = 0;
                }
                Err(e) => {
                    self.notice = Some(e.to_string());
                    return;
                }
            }
        }
        let since =
            Since { ltm_draws: self.lead().counters().decisions.ltm_draws, events: self.sides[0].events_now().len() };
        if let Some(guide) = &mut self.guide {
            guide.since = since;
        }
        self.start_goal(Goal::Lesson(next));
    }

    /// Whether the trigger of step `i` holds (a missing step holds at once).
    pub(super) fn lesson_step_reached(&self, i: usize) -> bool {
        self.guide
            .as_ref()
            .and_then(|g| g.lesson.steps.get(i).map(|s| (g, s)))
            .is_none_or(|(g, s)| s.when.holds(self.lead(), g.since, self.sides[0].events_now()))
    }

    /// Whether the wait for step `i` goes a time step at a time.
    pub(super) fn lesson_step_by_time_step(&self, i: usize) -> bool {
        self.guide.as_ref().and_then(|g| g.lesson.steps.get(i)).is_some_and(|s| s.when.by_time_step())
    }

    pub(super) fn show_lesson_step(&mut self, i: usize) {
        let claims = self.guide.as_ref().and_then(|g| g.lesson.steps.get(i)).map(|s| s.claims()).unwrap_or_default();
        let verdicts = claims.iter().map(|c| c.judge(self.lead(), self.sides[0].events_now())).collect();
        if let Some(guide) = &mut self.guide {
            guide.shown = Some(i);
            guide.verdicts = verdicts;
        }
    }
}
