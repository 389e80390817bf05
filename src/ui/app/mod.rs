//! The lab's state and its one way to change: [`App::update`]. The state is private; drivers
//! read it through the accessors below and change it only with actions.

mod history;
mod inspect;
mod lesson;
mod navigate;
mod play;
mod side;

use std::time::Instant;

pub use history::PendingHistory;
pub use inspect::{EventFilter, EventMoment, Overlay, RowFilter};
pub use lesson::LessonRun;
pub use navigate::{Content, HelpExtent};
pub use play::{Budget, FRAME, Goal, SLICE, SPEEDS, Speed};
pub use side::Side;

use super::action::Action;
use super::layout::{PANELS, Panel, Shape};
use crate::engine::Moment;
use crate::lab::Lab;
use crate::lesson::Lesson;

/// What a prompt asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PromptKind {
    /// An episode to jump to.
    Episode,
    /// Words the memory rows' states must contain.
    Search,
    /// A lesson's step to go to.
    Step,
}

#[derive(Clone, Debug, PartialEq, Eq)]
struct Prompt {
    kind: PromptKind,
    text: String,
}

/// Everything the lab shows besides the engine's own state.
#[derive(Clone, Debug)]
pub struct App {
    sides: Vec<Side>,
    playing: bool,
    /// Index into [`SPEEDS`].
    speed: usize,
    agent: usize,
    focus: Panel,
    scroll: [usize; PANELS.len()],
    help: bool,
    /// The help's first line on screen (0-based).
    help_top: usize,
    /// The open prompt and what is typed in it.
    prompt: Option<Prompt>,
    /// Lists and views over the panels, the topmost last.
    overlays: Vec<Overlay>,
    event_filter: EventFilter,
    /// The event the user last went to (its side, and the event).
    current_event: Option<(usize, crate::metrics::ForgettingEvent)>,
    row_filter: RowFilter,
    /// Words a memory row's state must contain.
    search: Option<String>,
    /// The selected state of the memory panels.
    selected: Option<u16>,
    /// The pairs (side, agent, state) the inspected event names.
    named: Vec<(usize, usize, u16)>,
    goal: Option<Goal>,
    /// A pair's history being replayed, a slice per tick, its progress in the status bar.
    pending_history: Option<PendingHistory>,
    quit: bool,
    /// A one-line message for the status bar.
    notice: Option<String>,
    budget: Budget,
    size: (u16, u16),
    /// Colours on (off with `NO_COLOR`); marks always carry a symbol too.
    color: bool,
    /// The lesson being followed, and its step on screen.
    lesson_run: Option<LessonRun>,
    /// The presenter layout of a lesson.
    present: bool,
    /// Frames for a printed handout: no narration pane (the handout prints it) and no key hints.
    handout: bool,
    /// When the next frame of paced play is due.
    next_frame: Instant,
    /// The panels' content as last measured, while the state it was measured on lasts.
    content: Option<Content>,
    unsettled: navigate::Unsettled,
}

impl App {
    /// A lab over these runs (one, or LL and CLL of the same seed).
    pub fn new(labs: Vec<Lab>, budget: Budget) -> Self {
        Self {
            sides: labs.into_iter().map(Side::new).collect(),
            playing: false,
            speed: 0,
            agent: 0,
            focus: Panel::World,
            scroll: [0; PANELS.len()],
            help: false,
            help_top: 0,
            prompt: None,
            overlays: Vec::new(),
            event_filter: EventFilter::default(),
            current_event: None,
            row_filter: RowFilter::default(),
            search: None,
            selected: None,
            named: Vec::new(),
            goal: None,
            pending_history: None,
            quit: false,
            notice: None,
            budget,
            size: (80, 24),
            color: true,
            lesson_run: None,
            present: false,
            handout: false,
            next_frame: Instant::now(),
            content: None,
            unsettled: navigate::Unsettled::default(),
        }
    }

    /// A lab following a lesson, on the lesson's run, showing its first step.
    pub fn following_lesson(lesson: Lesson, budget: Budget) -> crate::error::Result<Self> {
        let mut app = Self::new(vec![crate::lesson::open(&lesson.run)?], budget);
        app.lesson_run = Some(LessonRun::new(lesson));
        app.act(Action::NextStep);
        Ok(app)
    }

    /// The same lab drawn with colours or without (`NO_COLOR`).
    pub fn with_color(mut self, color: bool) -> Self {
        self.color = color;
        self
    }

    /// The same lab with another work budget (how its driver paces it).
    pub fn with_budget(mut self, budget: Budget) -> Self {
        self.budget = budget;
        self
    }

    pub fn sides(&self) -> &[Side] {
        &self.sides
    }

    /// The first run, which every run moves in step with.
    pub fn lead(&self) -> &Lab {
        &self.sides[0].lab
    }

    pub fn playing(&self) -> bool {
        self.playing
    }

    pub fn speed(&self) -> Speed {
        SPEEDS[self.speed]
    }

    /// The selected agent.
    pub fn agent(&self) -> usize {
        self.agent
    }

    pub fn focus(&self) -> Panel {
        self.focus
    }

    pub fn scroll_of(&self, panel: Panel) -> usize {
        self.scroll[panel.index()]
    }

    pub fn help_open(&self) -> bool {
        self.help
    }

    /// The open prompt's text.
    pub fn prompt(&self) -> Option<&str> {
        self.prompt.as_ref().map(|p| p.text.as_str())
    }

    pub(crate) fn prompt_kind(&self) -> Option<PromptKind> {
        self.prompt.as_ref().map(|p| p.kind)
    }

    pub fn overlays(&self) -> &[Overlay] {
        &self.overlays
    }

    pub(crate) fn event_filter(&self) -> EventFilter {
        self.event_filter
    }

    pub fn row_filter(&self) -> RowFilter {
        self.row_filter
    }

    pub(crate) fn search(&self) -> Option<&str> {
        self.search.as_deref()
    }

    /// The selected state of the memory panels.
    pub fn selected(&self) -> Option<u16> {
        self.selected
    }

    /// The pairs (side, agent, state) the inspected event names.
    pub fn named(&self) -> &[(usize, usize, u16)] {
        &self.named
    }

    /// Who takes the keys now.
    pub(crate) fn mode(&self) -> super::keymap::Mode {
        use super::keymap::Mode;
        match self.prompt_kind() {
            Some(PromptKind::Episode | PromptKind::Step) => Mode::Digits,
            Some(PromptKind::Search) => Mode::Text,
            None if !self.overlays.is_empty() => Mode::List,
            None => Mode::Lab,
        }
    }

    pub fn goal(&self) -> Option<Goal> {
        self.goal
    }

    pub fn quit(&self) -> bool {
        self.quit
    }

    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    pub fn size(&self) -> (u16, u16) {
        self.size
    }

    pub(crate) fn color(&self) -> bool {
        self.color
    }

    /// The lesson being followed, if any.
    pub fn lesson_run(&self) -> Option<&LessonRun> {
        self.lesson_run.as_ref()
    }

    /// What the layout depends on besides the screen's size.
    pub(crate) fn shape(&self) -> Shape {
        let labs: Vec<&Lab> = self.sides.iter().map(|s| &s.lab).collect();
        Shape::of(&labs, self.lesson_run.is_some() && !self.handout, self.present).presenting(self.presented_panels())
    }

    /// playing, paused, finished, or what the lab is running to.
    pub(crate) fn activity(&self) -> String {
        if let Some(goal) = self.goal {
            format!("{}…", goal.label())
        } else if self.all_finished() {
            "finished".into()
        } else if self.playing {
            "playing".into()
        } else {
            "paused".into()
        }
    }

    /// Applies one action, with the content measured when [`App::needs_content`] says so
    /// ([`App::update`], where the view is at hand, does that).
    pub(super) fn act(&mut self, action: Action) {
        self.notice = None;
        let keeps_content = self.keeps_content(action);
        self.apply(action);
        self.unsettle(action, keeps_content);
    }

    fn apply(&mut self, action: Action) {
        match action {
            Action::Quit => self.quit = true,
            Action::Close => self.close(),
            Action::Help => self.turn_help(),
            Action::Play => {
                if self.goal.take().is_some() {
                    self.playing = false;
                } else if self.all_finished() {
                    self.notice = Some("the run has ended; step back or jump to an earlier episode".into());
                } else {
                    self.playing = !self.playing;
                }
            }
            Action::Step => self.manual(|side| side.step(true)),
            Action::FinishEpisode => {
                let target = self.lead().position().episode + 1;
                self.start_goal(Goal::EndOfEpisode(target));
            }
            Action::FinishLayer => {
                let layer = self.lead().position().layer;
                self.start_goal(Goal::EndOfLayer(layer));
            }
            Action::BackStep => self.manual(Side::back_one_step),
            Action::BackEpisode => {
                let m = self.lead().moment();
                let episode = if m.time_step > 0 { m.episode } else { m.episode.saturating_sub(1) };
                self.jump(Moment { episode, time_step: 0 });
            }
            Action::Faster => self.speed = (self.speed + 1).min(SPEEDS.len() - 1),
            Action::Slower => self.speed = self.speed.saturating_sub(1),
            Action::OpenJump => self.prompt = Some(Prompt { kind: PromptKind::Episode, text: String::new() }),
            Action::Search => {
                let text = self.search.clone().unwrap_or_default();
                self.prompt = Some(Prompt { kind: PromptKind::Search, text });
            }
            Action::PromptChar(c) => {
                if let Some(p) = &mut self.prompt {
                    let fits = match p.kind {
                        PromptKind::Episode | PromptKind::Step => c.is_ascii_digit() && p.text.len() < 12,
                        PromptKind::Search => !c.is_control() && p.text.chars().count() < 40,
                    };
                    if fits {
                        p.text.push(c);
                    }
                }
            }
            Action::PromptBackspace => {
                if let Some(p) = &mut self.prompt {
                    p.text.pop();
                }
            }
            Action::PromptCancel => self.prompt = None,
            Action::PromptSubmit => self.submit_prompt(),
            Action::Events => self.toggle_events(),
            Action::EventSubtask => self.cycle_event_subtask(),
            Action::EventLayer => self.cycle_event_layer(),
            Action::Inspect => self.inspect_key(),
            Action::EventMoment => self.cycle_event_moment(),
            Action::History => self.history(),
            Action::MemoryFilter => self.cycle_row_filter(),
            Action::Select => self.select(),
            Action::Jump(n) => self.jump_to_episode(n),
            Action::NextEvent => self.next_event(),
            Action::PrevEvent => self.prev_event(),
            Action::NextAgent => self.agent = (self.agent + 1) % self.agents(),
            Action::PrevAgent => self.agent = (self.agent + self.agents() - 1) % self.agents(),
            Action::FocusNext => self.move_focus(1),
            Action::FocusPrev => self.move_focus(-1),
            Action::ScrollDown => self.move_by(1),
            Action::ScrollUp => self.move_by(-1),
            Action::PageDown => self.page(true),
            Action::PageUp => self.page(false),
            Action::ScrollTop => self.scroll_to_end(false),
            Action::ScrollBottom => self.scroll_to_end(true),
            Action::NextStep => self.advance_lesson(),
            Action::PrevStep => self.back_lesson_step(),
            Action::RestartLesson => self.restart_lesson(),
            Action::OpenGoToStep => self.open_go_to_step(),
            Action::GoToStep(n) => self.go_to_step(n),
            Action::Tick => self.work(),
            Action::Resize(w, h) => {
                self.size = (w, h);
                if !self.panels_on_screen().contains(&self.focus) {
                    self.focus = Panel::World;
                }
            }
        }
    }

    fn agents(&self) -> usize {
        self.lead().snapshot().info.agents().max(1)
    }

    /// A request that acts on every run at once and stops play.
    fn manual(&mut self, f: impl FnMut(&mut Side)) {
        self.stop();
        self.each_side(f);
        self.refresh();
    }

    /// Brings the forgetting events up to date with the runs.
    pub(super) fn refresh(&mut self) {
        self.each_side(Side::refresh_events);
    }
}
