//! Following a lesson: its steps, shown one at a time as their triggers hold; a step that asks
//! shows its question first, before the run is played to it.
//!
//! Longer than 400 lines: every move through a lesson (on, back, to a step, restart) reads and
//! writes the same stops and question state; split, each part would need the others' insides.

use super::play::Goal;
use super::{App, Side};
use crate::claim::Verdict;
use crate::engine::Moment;
use crate::lesson::{Lesson, Since};
use crate::scenario::Request;
use crate::ui::layout::Panel;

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
    /// The answer's claims as measured when the question was asked (none of those reading the
    /// run on screen may hold yet).
    pub(crate) unseen: Vec<Verdict>,
    /// Lines of the narration scrolled past (Enter shows the rest of a long one).
    pub(crate) narration_scroll: usize,
    /// Rows of the narration below its pane, as measured before the key now acted on.
    narration_rest: Option<usize>,
    /// The runs the claims name besides the one on screen, planned, each run once and kept as
    /// its values.
    runs: crate::claim::runs::Runs,
}

/// The moment a step's trigger held, the moment it was shown (its inspector may move the run),
/// and its claims as measured then.
#[derive(Clone, Debug)]
struct Stop {
    reached: Moment,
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
            unseen: Vec::new(),
            narration_scroll: 0,
            narration_rest: None,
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

    /// The panels a presenter's screen shows: the one the step on screen is about and Scores
    /// beside it (World and Scores for a step about none); none outside the presenter layout.
    pub(crate) fn presented_panels(&self) -> [Option<Panel>; 2] {
        if !self.present {
            return [None, None];
        }
        let focus = self
            .lesson_run
            .as_ref()
            .and_then(|run| run.shown.and_then(|i| run.lesson.steps.get(i)))
            .and_then(|s| s.focus.as_deref())
            .and_then(Panel::by_title);
        match focus {
            Some(Panel::Scores) => [Some(Panel::World), Some(Panel::Scores)],
            Some(panel) => [Some(panel), Some(Panel::Scores)],
            None => [Some(Panel::World), Some(Panel::Scores)],
        }
    }

    /// Whether a list or the inspector is open over the panels.
    pub(crate) fn has_overlay(&self) -> bool {
        !self.overlays.is_empty()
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

    /// Runs on to the lesson's next step (opening its run first if it names one). A step that
    /// asks shows its question first, before the run is played to it; the next key runs to the
    /// step and shows the answer. A narration longer than its pane shows its rest first.
    pub(super) fn advance_lesson(&mut self) {
        let Some(lesson_run) = &self.lesson_run else {
            self.notice = Some("Enter moves a walkthrough on; this is not one (try cll walkthrough)".into());
            return;
        };
        // A narration longer than its pane shows its rest first (not on the way to a step).
        if self.goal.is_none()
            && lesson_run.target.is_none()
            && let Some(rest) = lesson_run.narration_rest
        {
            if let Some(lesson_run) = &mut self.lesson_run {
                lesson_run.narration_scroll += rest;
                lesson_run.narration_rest = None;
            }
            return;
        }
        if lesson_run.asking {
            // The question is on screen: on to the moment that answers it.
            if let Some(i) = lesson_run.shown {
                self.stop();
                self.wait_for_step(i);
            }
            return;
        }
        let next = lesson_run.shown.map_or(0, |i| i + 1);
        let Some((open, asks)) = lesson_run.lesson.steps.get(next).map(|s| (s.open.clone(), s.ask.is_some())) else {
            self.notice = Some("the lesson is over; q quits".into());
            return;
        };
        // Going on to a step further on passes the questions on the way.
        let ask_first = asks && lesson_run.target.is_none_or(|t| t <= next);
        self.stop();
        self.close_step_overlays();
        if let Some(open) = open
            && !self.reopen(&open)
        {
            return;
        }
        if ask_first { self.ask_step(next) } else { self.wait_for_step(next) }
    }

    /// Step `i`'s question on screen, the run where it stands: the answer's claims measured
    /// now, when none that reads the run on screen may hold yet.
    fn ask_step(&mut self, i: usize) {
        let claims = self.lesson_run.as_ref().and_then(|run| run.lesson.steps.get(i)).map(|s| s.answers());
        let unseen = self.judge(i, &claims.unwrap_or_default());
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.shown = Some(i);
            lesson_run.asking = true;
            lesson_run.verdicts.clear();
            lesson_run.unseen = unseen;
            lesson_run.stops.truncate(i);
            lesson_run.target = None;
            lesson_run.narration_scroll = 0;
        }
    }

    /// Runs on until step `i`'s trigger holds, counting from what has happened so far.
    fn wait_for_step(&mut self, i: usize) {
        let since =
            Since { ltm_draws: self.lead().counters().decisions.ltm_draws, events: self.sides[0].events_now().len() };
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.since = since;
        }
        self.start_goal(Goal::Lesson(i));
    }

    /// `claims` of step `i` judged on the run on screen now; claims that read other runs are
    /// judged too (on their own runs), marked by [`Verdict::on_screen`] false.
    fn judge(&mut self, i: usize, claims: &[crate::claim::Claim]) -> Vec<Verdict> {
        let Some(lesson_run) = &mut self.lesson_run else { return Vec::new() };
        let request = lesson_run.run_of(lesson_run.opener(i)).clone();
        let (lab, events) = (&self.sides[0].lab, self.sides[0].events_now());
        let (memory, learner) = (lab.setup().memory(), lab.setup().learner());
        claims
            .iter()
            .map(|c| {
                let mut verdict = lesson_run.runs.judge(c, lab, events, &request);
                verdict.on_screen = c.terms().iter().all(|t| t.pick.is_on_screen(memory, learner));
                verdict
            })
            .collect()
    }

    /// Closes what a step opened over the panels (its inspector, and the pair it selected)
    /// when the lesson moves on, so that a step looks the same however it is reached.
    fn close_step_overlays(&mut self) {
        if !self.overlays.is_empty() {
            self.overlays.clear();
            self.named.clear();
            self.selected = None;
            self.current_event = None;
            self.agent = 0;
            self.scroll = Default::default();
            self.unsettled.follow = false;
        }
    }

    /// Opens the inspector a step asks for, if it asks.
    fn open_step_inspector(&mut self, i: usize) {
        let subtask = self.lesson_run.as_ref().and_then(|run| run.lesson.steps.get(i)).and_then(|s| s.inspect.clone());
        if let Some(subtask) = subtask {
            self.inspect_latest_of(&subtask);
        }
    }

    /// Notes the rows of the narration below its pane as the view measured them before Enter
    /// (none when it fits or no pane is drawn): Enter scrolls that far before moving on.
    pub(crate) fn note_narration_rest(&mut self, rest: Option<usize>) {
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.narration_rest = rest;
        }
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
        let reached = self.lead().moment();
        self.open_step_inspector(i);
        let claims =
            self.lesson_run.as_ref().and_then(|run| run.lesson.steps.get(i)).map(|s| s.claims()).unwrap_or_default();
        let verdicts = self.judge(i, &claims);
        let moment = self.lead().moment();
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.shown = Some(i);
            lesson_run.asking = false;
            lesson_run.narration_scroll = 0;
            lesson_run.stops.truncate(i);
            lesson_run.stops.push(Stop { reached, moment, verdicts: verdicts.clone() });
            lesson_run.verdicts = verdicts;
        }
        // Going to a later step shows every step on the way, as Enter would.
        let onward = self.lesson_run.as_ref().and_then(|run| run.target).is_some_and(|t| t > i);
        if onward {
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

    /// Back to step `i` (shown before the one on screen) as it was first shown: its question
    /// where it was asked, when it asks one, else the moment it was shown.
    fn back_to(&mut self, i: usize) {
        let Some(lesson_run) = &self.lesson_run else { return };
        let Some(stop) = lesson_run.stops.get(i).cloned() else { return };
        let step = lesson_run.lesson.steps.get(i);
        let asks = step.is_some_and(|s| s.ask.is_some());
        // A question is asked where the step before left its run, or on the step's new run.
        let asked_at = match (i.checked_sub(1), step.is_some_and(|s| s.open.is_some())) {
            (Some(before), false) => lesson_run.stops.get(before).map(|s| s.moment),
            _ => None,
        };
        let request = lesson_run.run_of(lesson_run.opener(i)).clone();
        self.stop();
        self.close_step_overlays();
        // A fresh run, not a jump back in this one: this one knows events found after that
        // moment, and the step must look exactly as it did.
        if !self.reopen(&request) {
            return;
        }
        if asks {
            if let Some(moment) = asked_at {
                self.jump(moment);
            }
            return self.ask_step(i);
        }
        self.jump(stop.reached);
        self.open_step_inspector(i);
        if let Some(lesson_run) = &mut self.lesson_run {
            lesson_run.shown = Some(i);
            lesson_run.asking = false;
            lesson_run.narration_scroll = 0;
            lesson_run.stops.truncate(i + 1);
            lesson_run.verdicts = stop.verdicts;
            lesson_run.target = None;
        }
    }

    /// To step `n` (from 1): back to it if it was shown before, or on through every step up to
    /// it, so it looks exactly as going forward shows it (its question, when it asks one).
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
        let asks = lesson_run.lesson.steps.get(i).is_some_and(|s| s.ask.is_some());
        match lesson_run.shown {
            // Already there: to its first frame (its question, when it asks one).
            Some(shown) if shown == i => {
                if asks && !lesson_run.asking {
                    self.back_to(i);
                }
            }
            Some(shown) if i < shown => self.back_to(i),
            shown => {
                let asking = lesson_run.asking;
                if let Some(lesson_run) = &mut self.lesson_run {
                    lesson_run.target = Some(i);
                }
                match shown {
                    // On past the question of the step on screen: to its answer first.
                    Some(s) if asking => {
                        self.stop();
                        self.wait_for_step(s);
                    }
                    _ => self.advance_lesson(),
                }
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
            lesson_run.narration_scroll = 0;
        }
        self.close_step_overlays();
        self.advance_lesson();
    }
}
