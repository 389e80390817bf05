//! The lab's state and its one way to change: [`App::update`].

use std::time::{Duration, Instant};

use super::action::Action;
use crate::engine::Moment;
use crate::lab::Lab;
use crate::lesson::{Lesson, Since};
use crate::metrics::events::{DEFAULT_DROP, EventFinder, ForgettingEvent};
use crate::scenario::MemoryKind;

/// The panels, in focus order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Panel {
    World,
    Agents,
    WorkingMemory,
    LongTermMemory,
    LayerEnds,
    Scores,
}

pub const PANELS: [Panel; 6] =
    [Panel::World, Panel::Agents, Panel::WorkingMemory, Panel::LongTermMemory, Panel::LayerEnds, Panel::Scores];

impl Panel {
    pub fn title(self) -> &'static str {
        match self {
            Panel::World => "World",
            Panel::Agents => "Agents",
            Panel::WorkingMemory => "Working memory",
            Panel::LongTermMemory => "Long-term memory",
            Panel::LayerEnds => "Layer ends",
            Panel::Scores => "Scores",
        }
    }

    fn index(self) -> usize {
        PANELS.iter().position(|p| *p == self).unwrap_or(0)
    }
}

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
    pub fn label(self) -> String {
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
    pub fn label(self) -> String {
        match self {
            Goal::EndOfEpisode(_) => "finishing the episode".into(),
            Goal::EndOfLayer(l) => format!("finishing layer {}", l + 1),
            Goal::Moment(m) => format!("running to episode {}", m.episode),
            Goal::NextEvent(_) => "running to the next forgetting event".into(),
            Goal::Lesson(_) => "running to the next step".into(),
        }
    }
}

/// One run shown by the lab (two with `--memory both`).
#[derive(Clone, Debug)]
pub struct Run {
    pub lab: Lab,
    pub events: EventFinder,
}

impl Run {
    pub fn new(lab: Lab) -> Self {
        let mut run = Self { lab, events: EventFinder::default() };
        run.refresh_events();
        run
    }

    fn refresh_events(&mut self) {
        let maxes: Vec<f64> = self.lab.snapshot().info.subtasks.iter().map(|s| s.max).collect();
        self.events.update(self.lab.curve(), &maxes, DEFAULT_DROP);
    }

    pub fn memory(&self) -> MemoryKind {
        self.lab.setup().memory()
    }
}

/// Saved moments: one every this many episodes while running, for fast stepping back.
const CHECKPOINT_EVERY: u64 = 10;
/// Lines a page scroll moves.
const PAGE: usize = 10;

/// Guided mode: the lesson and the step on screen.
#[derive(Clone, Debug)]
pub struct Guide {
    pub lesson: Lesson,
    /// The step whose narration is shown (none before the first).
    pub shown: Option<usize>,
    /// What had happened when the wait for the next step began.
    since: Since,
}

/// Everything the lab shows besides the engine's own state.
#[derive(Clone, Debug)]
pub struct App {
    pub runs: Vec<Run>,
    pub playing: bool,
    pub speed: usize,
    pub agent: usize,
    pub focus: Panel,
    pub scroll: [usize; PANELS.len()],
    pub help: bool,
    /// The episode prompt's digits, when open.
    pub prompt: Option<String>,
    pub goal: Option<Goal>,
    pub quit: bool,
    /// A one-line message for the status bar.
    pub notice: Option<String>,
    pub budget: Budget,
    pub size: (u16, u16),
    /// Colours on (off with `NO_COLOR`); marks always carry a symbol too.
    pub color: bool,
    pub guide: Option<Guide>,
}

impl App {
    /// A lab over these runs (one, or LL and CLL of the same seed).
    pub fn new(labs: Vec<Lab>, budget: Budget) -> Self {
        Self {
            runs: labs.into_iter().map(Run::new).collect(),
            playing: false,
            speed: 0,
            agent: 0,
            focus: Panel::World,
            scroll: [0; PANELS.len()],
            help: false,
            prompt: None,
            goal: None,
            quit: false,
            notice: None,
            budget,
            size: (80, 24),
            color: true,
            guide: None,
        }
    }

    /// A lab in guided mode, on the lesson's run, showing its first step.
    pub fn guided(lesson: Lesson, budget: Budget) -> crate::error::Result<Self> {
        let mut app = Self::new(vec![crate::lesson::open(&lesson.run)?], budget);
        app.guide = Some(Guide { lesson, shown: None, since: Since::default() });
        app.update(Action::Advance);
        Ok(app)
    }

    /// Whether every step of the lesson has been shown.
    pub fn lesson_done(&self) -> bool {
        self.guide.as_ref().is_some_and(|g| g.shown.is_some_and(|i| i + 1 >= g.lesson.steps.len()))
    }

    fn advance_lesson(&mut self) {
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
                    self.runs = vec![Run::new(lab)];
                    self.agent = 0;
                }
                Err(e) => {
                    self.notice = Some(e.to_string());
                    return;
                }
            }
        }
        let since =
            Since { ltm_draws: self.lead().counters().decisions.ltm_draws, events: self.runs[0].events.events.len() };
        if let Some(guide) = &mut self.guide {
            guide.since = since;
        }
        self.start_goal(Goal::Lesson(next));
    }

    /// The first run, which every run moves in step with.
    pub fn lead(&self) -> &Lab {
        &self.runs[0].lab
    }

    pub fn scroll_of(&self, panel: Panel) -> usize {
        self.scroll[panel.index()]
    }

    /// True while the engine has work to do without a key: playing or running to a goal.
    pub fn is_busy(&self) -> bool {
        self.goal.is_some() || self.playing
    }

    /// Applies one action. The only place the lab's state changes.
    pub fn update(&mut self, action: Action) {
        self.notice = None;
        match action {
            Action::Quit => self.quit = true,
            Action::ToggleHelp => self.help = !self.help,
            Action::TogglePlay => {
                if self.goal.take().is_some() {
                    self.playing = false;
                } else if self.all_finished() {
                    self.notice = Some("the run has ended; step back or jump to an earlier episode".into());
                } else {
                    self.playing = !self.playing;
                }
            }
            Action::Step => self.manual(|run| {
                run.remember_at_episode_start(true);
                run.lab.step();
            }),
            Action::FinishEpisode => {
                let target = self.lead().position().episode + 1;
                self.start_goal(Goal::EndOfEpisode(target));
            }
            Action::FinishLayer => {
                let layer = self.lead().position().layer;
                self.start_goal(Goal::EndOfLayer(layer));
            }
            Action::BackStep => {
                self.stop();
                for run in &mut self.runs {
                    run.back_one_step();
                }
                self.refresh();
            }
            Action::BackEpisode => {
                let m = self.lead().moment();
                let episode = if m.time_step > 0 { m.episode } else { m.episode.saturating_sub(1) };
                self.jump(Moment { episode, time_step: 0 });
            }
            Action::Faster => self.speed = (self.speed + 1).min(SPEEDS.len() - 1),
            Action::Slower => self.speed = self.speed.saturating_sub(1),
            Action::OpenJump => self.prompt = Some(String::new()),
            Action::PromptChar(c) => {
                if let Some(p) = &mut self.prompt
                    && c.is_ascii_digit()
                    && p.len() < 12
                {
                    p.push(c);
                }
            }
            Action::PromptBackspace => {
                if let Some(p) = &mut self.prompt {
                    p.pop();
                }
            }
            Action::PromptCancel => self.prompt = None,
            Action::PromptSubmit => {
                if let Some(n) = self.prompt.take().and_then(|p| p.parse::<u64>().ok()) {
                    self.jump(Moment { episode: n, time_step: 0 });
                }
            }
            Action::JumpTo(n) => self.jump(Moment { episode: n, time_step: 0 }),
            Action::NextEvent => self.next_event(),
            Action::PrevEvent => self.prev_event(),
            Action::NextAgent => self.agent = (self.agent + 1) % self.agents(),
            Action::PrevAgent => self.agent = (self.agent + self.agents() - 1) % self.agents(),
            Action::FocusNext => self.move_focus(1),
            Action::FocusPrev => self.move_focus(-1),
            Action::ScrollDown => self.scroll_by(1),
            Action::ScrollUp => self.scroll_by(-1),
            Action::PageDown => self.scroll_by(PAGE as isize),
            Action::PageUp => self.scroll_by(-(PAGE as isize)),
            Action::Advance => self.advance_lesson(),
            Action::Tick => self.work(),
            Action::Resize(w, h) => {
                self.size = (w, h);
                if !self.panels_on_screen().contains(&self.focus) {
                    self.focus = Panel::World;
                }
            }
        }
    }

    /// The panels on screen, in focus order: all of them for one run; side by side, those the
    /// columns have room for (see `render::compare_column`).
    pub fn panels_on_screen(&self) -> Vec<Panel> {
        if self.runs.len() == 1 {
            return PANELS.to_vec();
        }
        let tall = self.size.1.saturating_sub(1) >= super::render::COMPARE_TALL;
        PANELS.into_iter().filter(|p| *p != Panel::Agents && (tall || *p != Panel::LayerEnds)).collect()
    }

    fn move_focus(&mut self, step: isize) {
        let panels = self.panels_on_screen();
        let at = panels.iter().position(|p| *p == self.focus).unwrap_or(0) as isize;
        let n = panels.len() as isize;
        self.focus = panels[(at + step).rem_euclid(n) as usize];
    }

    fn agents(&self) -> usize {
        self.lead().snapshot().info.agents().max(1)
    }

    fn stop(&mut self) {
        self.playing = false;
        self.goal = None;
    }

    /// A request that acts on every run at once and stops play.
    fn manual(&mut self, mut f: impl FnMut(&mut Run)) {
        self.stop();
        for run in &mut self.runs {
            f(run);
        }
        self.refresh();
    }

    fn refresh(&mut self) {
        for run in &mut self.runs {
            run.refresh_events();
        }
        self.clamp_scrolls();
    }

    fn start_goal(&mut self, goal: Goal) {
        self.playing = false;
        self.goal = Some(goal);
        self.work();
    }

    /// Moves every run to `target`: back to the nearest saved moment before it, then forward
    /// as a goal (in slices, like any run ahead).
    fn jump(&mut self, target: Moment) {
        self.stop();
        let total = self.lead().setup().total_episodes();
        let target = Moment { episode: target.episode.min(total), time_step: target.time_step };
        for run in &mut self.runs {
            run.lab.rewind(target);
        }
        self.start_goal(Goal::Moment(target));
    }

    /// Forgetting events of every run, by episode.
    pub fn all_events(&self) -> Vec<(usize, ForgettingEvent)> {
        let mut all: Vec<(usize, ForgettingEvent)> =
            self.runs.iter().enumerate().flat_map(|(i, r)| r.events.events.iter().map(move |e| (i, *e))).collect();
        all.sort_by_key(|(i, e)| (e.episode, *i, e.subtask));
        all
    }

    fn next_event(&mut self) {
        let done = self.lead().moment().episode;
        let next = self.all_events().into_iter().map(|(_, e)| e.episode as u64 + 1).find(|&end| end > done);
        match next {
            Some(end) => self.jump(Moment { episode: end, time_step: 0 }),
            None if self.all_finished() => self.notice = Some("no later forgetting event".into()),
            None => {
                let known = self.all_events().len();
                self.start_goal(Goal::NextEvent(known));
            }
        }
    }

    fn prev_event(&mut self) {
        let m = self.lead().moment();
        let prev = self
            .all_events()
            .into_iter()
            .map(|(_, e)| e.episode as u64 + 1)
            .rfind(|&end| Moment { episode: end, time_step: 0 } < m);
        match prev {
            Some(end) => self.jump(Moment { episode: end, time_step: 0 }),
            None => self.notice = Some("no earlier forgetting event".into()),
        }
    }

    /// Every run has ended.
    pub fn all_finished(&self) -> bool {
        self.runs.iter().all(|r| r.lab.is_finished())
    }

    fn goal_reached(&self, goal: Goal) -> bool {
        let lab = self.lead();
        let p = lab.position();
        self.all_finished()
            || match goal {
                Goal::EndOfEpisode(target) => p.episode >= target,
                Goal::EndOfLayer(layer) => p.layer != layer,
                Goal::Moment(m) => lab.moment() >= m,
                Goal::NextEvent(known) => self.all_events().len() > known,
                Goal::Lesson(i) => self
                    .guide
                    .as_ref()
                    .and_then(|g| g.lesson.steps.get(i).map(|s| (g, s)))
                    .is_none_or(|(g, s)| s.when.holds(lab, g.since, &self.runs[0].events.events)),
            }
    }

    /// One slice of engine work toward the goal, or of play.
    fn work(&mut self) {
        let deadline = match self.budget {
            Budget::Clock(d) => Some(Instant::now() + d),
            Budget::Unlimited { .. } => None,
        };
        if let Some(goal) = self.goal {
            while !self.goal_reached(goal) {
                self.advance_for(goal);
                if deadline.is_some_and(|d| Instant::now() >= d) {
                    break;
                }
            }
            if self.goal_reached(goal) {
                self.goal = None;
                if let (Goal::Lesson(i), Some(guide)) = (goal, &mut self.guide) {
                    guide.shown = Some(i);
                }
            }
        } else if self.playing {
            match SPEEDS[self.speed] {
                Speed::Steps(n) => {
                    for _ in 0..n {
                        self.each_run(|run| {
                            run.remember_at_episode_start(true);
                            run.lab.step();
                        });
                    }
                }
                Speed::Episodes(n) => {
                    for _ in 0..n {
                        self.each_run(Run::episode);
                    }
                }
                Speed::Full => match (deadline, self.budget) {
                    (Some(d), _) => {
                        while !self.all_finished() && Instant::now() < d {
                            self.each_run(Run::episode);
                        }
                    }
                    (None, Budget::Unlimited { episodes_per_tick }) => {
                        for _ in 0..episodes_per_tick {
                            self.each_run(Run::episode);
                        }
                    }
                    (None, Budget::Clock(_)) => {}
                },
            }
            if self.all_finished() {
                self.playing = false;
            }
        }
        self.refresh();
    }

    /// The next unit of work toward a goal: one episode, or, inside a long episode, a few steps.
    fn advance_for(&mut self, goal: Goal) {
        match goal {
            Goal::Moment(m) if m.episode == self.lead().moment().episode => self.each_run(|run| run.lab.step()),
            Goal::NextEvent(_) => {
                self.each_run(Run::episode);
                for run in &mut self.runs {
                    run.refresh_events();
                }
            }
            Goal::Lesson(i) => {
                let by_step =
                    self.guide.as_ref().and_then(|g| g.lesson.steps.get(i)).is_some_and(|s| s.when.by_time_step());
                if by_step {
                    self.each_run(|run| {
                        run.remember_at_episode_start(false);
                        run.lab.step();
                    });
                } else {
                    self.each_run(Run::episode);
                }
                for run in &mut self.runs {
                    run.refresh_events();
                }
            }
            _ => self.each_run(Run::episode),
        }
    }

    fn each_run(&mut self, f: impl FnMut(&mut Run)) {
        self.runs.iter_mut().for_each(f);
    }

    fn scroll_by(&mut self, delta: isize) {
        let i = self.focus.index();
        self.scroll[i] = self.scroll[i].saturating_add_signed(delta);
        self.clamp_scrolls();
    }

    /// Keeps every scroll inside its panel's content (the view decides the lines).
    fn clamp_scrolls(&mut self) {
        for panel in PANELS {
            let lines = super::view::content_lines(self, panel);
            let i = panel.index();
            self.scroll[i] = self.scroll[i].min(lines.saturating_sub(1));
        }
    }
}

impl Run {
    /// Saves the moment before an episode starts, every [`CHECKPOINT_EVERY`] episodes, or always
    /// when `always` (stepping by hand).
    fn remember_at_episode_start(&mut self, always: bool) {
        let m = self.lab.moment();
        if m.time_step == 0 && !self.lab.is_finished() && (always || m.episode.is_multiple_of(CHECKPOINT_EVERY)) {
            self.lab.remember();
        }
    }

    fn episode(&mut self) {
        self.remember_at_episode_start(false);
        self.lab.run_episode();
    }

    /// Back one time step; from an episode's start, to the last step of the episode before.
    fn back_one_step(&mut self) {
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
