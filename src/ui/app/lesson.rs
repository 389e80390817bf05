//! Following a lesson: its steps, shown one at a time as their triggers hold.

use super::play::Goal;
use super::{App, Side};
use crate::claim::Verdict;
use crate::engine::Moment;
use crate::lesson::{Lesson, Since};
use crate::scenario::Request;

/// The lesson and the step on screen.
#[derive(Clone, Debug)]
pub struct LessonRun {
    pub lesson: Lesson,
    /// The step whose narration is shown (none before the first).
    pub shown: Option<usize>,
    /// What had happened when the wait for the next step began.
    since: Since,
    /// The shown step's claims, measured when it was shown.
    pub(crate) verdicts: Vec<Verdict>,
    /// Where each step shown so far was shown, by step: going back returns there.
    stops: Vec<Stop>,
    /// A step further on that going to a step runs on to, a step at a time.
    target: Option<usize>,
    /// The shown step asks a question and its answer is not shown yet.
    pub(crate) asking: bool,
    /// The runs the claims name besides the one on screen, planned, each run once and kept as
    /// its values.
    runs: crate::claim::runs::Runs,
}

/// The moment a step was shown, and its claims as measured then.
#[derive(Clone, Debug)]
struct Stop {
    moment: Moment,
    verdicts: Vec<Verdict>,
}

impl LessonRun {
    pub fn new(lesson: Lesson) -> Self {
        Self {
            runs: crate::lesson::claim_runs(&lesson),
            lesson,
            shown: None,
            since: Since::default(),
            verdicts: Vec::new(),
            stops: Vec::new(),
            target: None,
            asking: false,
        }
    }

    /// The step whose run is on screen at step `i`: the last one up to `i` that opens a run
    /// (none: the lesson's own run).
    fn opener(&self, i: usize) -> Option<usize> {
        (0..=i).rev().find(|&j| self.lesson.steps.get(j).is_some_and(|s| s.open.is_some()))
    }

    fn run_of(&self, opener: Option<usize>) -> &Request {
        opener.and_then(|j| self.lesson.steps[j].open.as_ref()).unwrap_or(&self.lesson.run)
    }
}

impl App {
    /// The same lab in the presenter layout (a lesson's narration large).
    pub fn with_present(mut self, present: bool) -> Self {
        self.present = present;
        self
    }

    /// The same lab drawn for a printed handout: no narration pane, no key hints.
    pub(crate) fn with_handout(mut self, handout: bool) -> Self {
        self.handout = handout;
        self
    }

    /// Whether frames are drawn for a handout.
    pub(crate) fn handout(&self) -> bool {
        self.handout
    }

    /// Whether the presenter layout is on.
    pub(crate) fn present(&self) -> bool {
        self.present
    }

    /// Opens the prompt for a step to go to.
    pub(super) fn open_go_to_step(&mut self) {
        if self.lesson_run.is_some() {
            self.prompt = Some(super::Prompt { kind: super::PromptKind::Step, text: String::new() });
        } else {
            self.notice = Some("G goes to a step of a walkthrough; this is not one".into());
        }
    }

    /// Whether every step of the lesson has been shown (the last one's answer too).
    pub fn lesson_done(&self) -> bool {
        self.lesson_run
            .as_ref()
            .is_some_and(|run| !run.asking && run.shown.is_some_and(|i| i + 1 >= run.lesson.steps.len()))
    }

    /// Runs on to the lesson's next step (opening its run first if it names one).
    pub(super) fn advance_lesson(&mut self) {
        let Some(lesson_run) = &self.lesson_run else {
            self.notice = Some("Enter moves a walkthrough on; this is not one (try cll walkthrough)".into());
            return;
        };
        if lesson_run.asking {
            // The answer to the step's question: its narration and claims.
            if let Some(lesson_run) = &mut self.lesson_run {
                lesson_run.asking = false;
            }
            return;
        }
        let next = lesson_run.shown.map_or(0, |i| i + 1);
        let Some(open) = lesson_run.lesson.steps.get(next).map(|s| s.open.clone()) else {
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
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.since = since;
        }
        self.start_goal(Goal::Lesson(next));
    }

    /// Whether the trigger of step `i` holds (a missing step holds at once).
    pub(super) fn lesson_step_reached(&self, i: usize) -> bool {
        self.lesson_run
            .as_ref()
            .and_then(|run| run.lesson.steps.get(i).map(|s| (run, s)))
            .is_none_or(|(run, s)| s.when.holds(self.lead(), run.since, self.sides[0].events_now()))
    }

    /// Whether the wait for step `i` goes a time step at a time.
    pub(super) fn lesson_step_by_time_step(&self, i: usize) -> bool {
        self.lesson_run.as_ref().and_then(|run| run.lesson.steps.get(i)).is_some_and(|s| s.when.by_time_step())
    }

    pub(super) fn show_lesson_step(&mut self, i: usize) {
        let claims =
            self.lesson_run.as_ref().and_then(|run| run.lesson.steps.get(i)).map(|s| s.claims()).unwrap_or_default();
        let mut verdicts: Vec<Verdict> = Vec::new();
        if let Some(lesson_run) = &mut self.lesson_run {
            let request = lesson_run.run_of(lesson_run.opener(i)).clone();
            let (lab, events) = (&self.sides[0].lab, self.sides[0].events_now());
            verdicts = claims.iter().map(|c| lesson_run.runs.judge(c, lab, events, &request)).collect();
        }
        let moment = self.lead().moment();
        let asks = self.lesson_run.as_ref().and_then(|run| run.lesson.steps.get(i)).is_some_and(|s| s.ask.is_some());
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.shown = Some(i);
            lesson_run.asking = asks;
            lesson_run.stops.truncate(i);
            lesson_run.stops.push(Stop { moment, verdicts: verdicts.clone() });
            lesson_run.verdicts = verdicts;
        }
        // Going to a later step shows every step on the way, as Enter would (a question's
        // answer too).
        let onward = self.lesson_run.as_ref().and_then(|run| run.target).is_some_and(|t| t > i);
        if onward {
            if asks && let Some(lesson_run) = &mut self.lesson_run {
                lesson_run.asking = false;
            }
            self.advance_lesson();
        } else if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.target = None;
        }
    }

    /// Opens `request` as the only run on screen, or says why it cannot.
    fn reopen(&mut self, request: &Request) -> bool {
        match crate::lesson::open(request) {
            Ok(lab) => {
                self.sides = vec![Side::new(lab)];
                self.agent = 0;
                true
            }
            Err(e) => {
                self.notice = Some(e.to_string());
                false
            }
        }
    }

    /// Back to the moment the previous step was shown, on its run, with its claims as measured.
    pub(super) fn back_lesson_step(&mut self) {
        let Some(lesson_run) = &self.lesson_run else {
            self.notice = Some("p goes back a step of a walkthrough; this is not one".into());
            return;
        };
        let Some(i) = lesson_run.shown.filter(|&i| i > 0) else {
            self.notice = Some("this is the lesson's first step".into());
            return;
        };
        self.back_to(i - 1);
    }

    /// Back to the moment step `i` (shown before the one on screen) was shown.
    fn back_to(&mut self, i: usize) {
        let Some(lesson_run) = &self.lesson_run else { return };
        let Some(stop) = lesson_run.stops.get(i).cloned() else { return };
        let asks = lesson_run.lesson.steps.get(i).is_some_and(|s| s.ask.is_some());
        let request = lesson_run.run_of(lesson_run.opener(i)).clone();
        self.stop();
        // A fresh run, not a jump back in this one: this one knows events found after that
        // moment, and the step must look exactly as it did.
        if !self.reopen(&request) {
            return;
        }
        self.jump(stop.moment);
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.shown = Some(i);
            lesson_run.stops.truncate(i + 1);
            lesson_run.verdicts = stop.verdicts;
            lesson_run.target = None;
            // A step is entered at its first frame: its question, when it asks one.
            lesson_run.asking = asks;
        }
    }

    /// To step `n` (from 1): back to it if it was shown before, or on through every step up to
    /// it, so it looks exactly as going forward shows it.
    pub(super) fn go_to_step(&mut self, n: usize) {
        let Some(lesson_run) = &self.lesson_run else {
            self.notice = Some("go-to-step moves within a walkthrough; this is not one".into());
            return;
        };
        let steps = lesson_run.lesson.steps.len();
        if !(1..=steps).contains(&n) {
            self.notice = Some(format!("the lesson has steps 1 to {steps}; there is no step {n}"));
            return;
        }
        let i = n - 1;
        match lesson_run.shown {
            // Already there: to its first frame (its question, when it asks one).
            Some(shown) if shown == i => {
                let asks = lesson_run.lesson.steps.get(i).is_some_and(|s| s.ask.is_some());
                if let Some(lesson_run) = &mut self.lesson_run {
                    lesson_run.asking = asks;
                }
            }
            Some(shown) if i < shown => self.back_to(i),
            _ => {
                if let Some(lesson_run) = &mut self.lesson_run {
                    lesson_run.target = Some(i);
                    // On past the question of the step on screen.
                    lesson_run.asking = false;
                }
                self.advance_lesson();
            }
        }
    }

    /// The lesson from its first step, on a fresh copy of its run.
    pub(super) fn restart_lesson(&mut self) {
        let Some(lesson_run) = &self.lesson_run else {
            self.notice = Some("r restarts a walkthrough; this is not one".into());
            return;
        };
        let request = lesson_run.lesson.run.clone();
        self.stop();
        if !self.reopen(&request) {
            return;
        }
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.shown = None;
            lesson_run.stops.clear();
            lesson_run.verdicts.clear();
            lesson_run.target = None;
            lesson_run.asking = false;
        }
        self.advance_lesson();
    }
}
