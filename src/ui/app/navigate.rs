//! Moving around: jumps to a moment or to a forgetting event, the focus among the panels on
//! screen, and scrolling within them. Scrolling needs to know what the panels hold: the view
//! measures it on the frame's view model ([`Content`]), and the app keeps it; a scroll that an
//! action may leave outside shorter content is settled against the next measure.

use super::App;
use super::play::Goal;
use crate::engine::Moment;
use crate::metrics::events::ForgettingEvent;
use crate::ui::action::Action;
use crate::ui::layout::{PANELS, Panel, areas};

/// Lines a page scroll moves.
const PAGE: usize = 10;

/// What the panels on screen hold, as far as scrolling needs it, measured on a view model.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Content {
    /// How many lines each panel's content has (by [`Panel::index`]), the longest over the
    /// sides (they scroll together).
    pub(crate) lines: [usize; PANELS.len()],
    /// The states the lead side's Working memory shows, in order.
    pub(crate) working_rows: Vec<u16>,
    /// The states the lead side's Layer ends panel shows, in order.
    pub(crate) layer_end_rows: Vec<u16>,
    /// How far the help scrolls at the screen's height.
    pub(crate) help: HelpExtent,
}

/// How far the help scrolls: all its lines, and a page's at the screen's height.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HelpExtent {
    pub lines: usize,
    pub page: usize,
}

impl HelpExtent {
    /// The first line shown when the last page is at the bottom.
    pub fn last_top(self) -> usize {
        self.lines.saturating_sub(self.page)
    }
}

impl Content {
    fn rows(&self, panel: Panel) -> &[u16] {
        if panel == Panel::LayerEnds { &self.layer_end_rows } else { &self.working_rows }
    }
}

/// What an action leaves to be done once the content is measured again.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Unsettled {
    /// The selected row moved with the content (an inspected pair): scroll to show it.
    pub(super) follow: bool,
    /// The content may have shortened (back in time, another agent): keep scrolls inside it.
    pub(super) clamp: bool,
}

/// Whether `action` moves a scroll (the help's too), which reads the panels' measured content.
fn scrolls(action: Action) -> bool {
    matches!(
        action,
        Action::ScrollDown
            | Action::ScrollUp
            | Action::PageDown
            | Action::PageUp
            | Action::ScrollTop
            | Action::ScrollBottom
            | Action::Help
    )
}

impl App {
    /// Whether `action` needs the panels' content measured first: something an earlier action
    /// left unsettled, or a scroll (or the help's pages) with no measure of the current state.
    pub fn needs_content(&self, action: Action) -> bool {
        self.unsettled != Unsettled::default() || (scrolls(action) && self.content.is_none())
    }

    /// Whether the content measured before `action` still holds after it: scrolling and moving
    /// the focus or a memory row change no panel's content.
    pub(super) fn keeps_content(&self, action: Action) -> bool {
        self.overlays.is_empty() && (scrolls(action) || matches!(action, Action::FocusNext | Action::FocusPrev))
    }

    /// After `action`: the content measured is dropped unless it still holds, and a scroll the
    /// action may leave past the end of shorter content is clamped once it is measured.
    pub(super) fn unsettle(&mut self, action: Action, keeps_content: bool) {
        if !keeps_content {
            self.content = None;
        }
        let shortens = matches!(
            action,
            Action::BackStep
                | Action::BackEpisode
                | Action::Jump(_)
                | Action::PromptSubmit
                | Action::NextEvent
                | Action::PrevEvent
                | Action::NextAgent
                | Action::PrevAgent
                | Action::NextStep
                | Action::PrevStep
                | Action::RestartLesson
                | Action::GoToStep(_)
        );
        if shortens {
            self.unsettled.clamp = true;
        }
    }

    /// Takes the content measured on the current state: what was left unsettled is done
    /// against it, and scrolling uses it until the state changes.
    pub(crate) fn settle(&mut self, content: Content) {
        self.scroll = self.settled_scrolls(&content);
        self.unsettled = Unsettled::default();
        self.content = Some(content);
    }

    /// Where the panels are scrolled to once what is unsettled is done against `content`.
    pub(crate) fn settled_scrolls(&self, content: &Content) -> [usize; PANELS.len()] {
        let mut scroll = self.scroll;
        if self.unsettled.follow {
            self.follow_selection_in(&mut scroll, content);
        }
        if self.unsettled.clamp {
            for panel in PANELS {
                let i = panel.index();
                scroll[i] = scroll[i].min(content.lines[i].saturating_sub(1));
            }
        }
        scroll
    }

    /// The help's first line on screen (0-based).
    pub fn help_top(&self) -> usize {
        self.help_top
    }

    /// How far the help scrolls at the screen's height (as last measured by `ui::update`).
    pub fn help_extent(&self) -> HelpExtent {
        self.content.as_ref().map_or_else(HelpExtent::default, |c| c.help)
    }

    /// `?`: opens the help, turns to its next page, and closes it after the last.
    pub(super) fn turn_help(&mut self) {
        let extent = self.help_extent();
        if !self.help {
            (self.help, self.help_top) = (true, 0);
        } else if self.help_top < extent.last_top() {
            self.help_top = (self.help_top + extent.page).min(extent.last_top());
        } else {
            (self.help, self.help_top) = (false, 0);
        }
    }

    /// The scroll keys in the help: `delta` lines down (up when negative), staying open at
    /// either end.
    fn scroll_help(&mut self, delta: isize) {
        let last = self.help_extent().last_top();
        self.help_top = self.help_top.min(last).saturating_add_signed(delta).min(last);
    }

    /// Acts on what was typed into the prompt, and closes it.
    pub(super) fn submit_prompt(&mut self) {
        match self.prompt.take() {
            Some(super::Prompt { kind: super::PromptKind::Episode, text }) => {
                if let Ok(n) = text.parse::<u64>() {
                    self.jump_to_episode(n);
                }
            }
            Some(super::Prompt { kind: super::PromptKind::Step, text }) => {
                if let Ok(n) = text.parse::<usize>() {
                    self.go_to_step(n);
                }
            }
            Some(super::Prompt { kind: super::PromptKind::Search, text }) => {
                let words = text.trim().to_string();
                self.search = (!words.is_empty()).then_some(words);
                self.scroll[Panel::WorkingMemory.index()] = 0;
                self.scroll[Panel::LayerEnds.index()] = 0;
            }
            None => {}
        }
    }

    /// Moves every run to `target`: back to the nearest saved moment before it, then forward
    /// as a goal (in slices, like any run ahead).
    pub(super) fn jump(&mut self, target: Moment) {
        self.stop();
        let total = self.lead().setup().total_episodes();
        let target = Moment { episode: target.episode.min(total), time_step: target.time_step };
        for side in &mut self.sides {
            side.lab.rewind(target);
            side.lab.fast_forward(target);
        }
        self.start_goal(Goal::Moment(target));
    }

    /// Forgetting events of every run, by episode, with the side they happened in.
    pub fn all_events(&self) -> Vec<(usize, ForgettingEvent)> {
        let mut all: Vec<(usize, ForgettingEvent)> =
            self.sides.iter().enumerate().flat_map(|(i, r)| r.events.events.iter().map(move |e| (i, *e))).collect();
        all.sort_by_key(|(i, e)| (e.drop.episode, *i, e.subtask));
        all
    }

    /// Moves to the moment after `episode` episodes, or says why it cannot.
    pub(super) fn jump_to_episode(&mut self, episode: u64) {
        let total = self.lead().setup().total_episodes();
        if let Some(end) = self.reached_end_before(episode) {
            self.notice = Some(format!("the run ends after episode {end}; it has no episode {episode}"));
            return;
        }
        if episode > total {
            self.notice = Some(format!("episode {episode} is past the run's budget ({total} episodes)"));
            return;
        }
        self.jump(Moment { episode, time_step: 0 });
        if let Some(end) = self.reached_end_before(episode) {
            self.notice = Some(format!("the run ends after episode {end}; it has no episode {episode}"));
        }
    }

    /// The run's last episode, if the run ended (a layer halted early) before `episode`.
    pub(crate) fn reached_end_before(&self, episode: u64) -> Option<u64> {
        let m = self.lead().moment();
        (self.all_finished() && m.episode < episode).then_some(m.episode)
    }

    /// The moment a listed event is shown at: just after its drop's first episode.
    fn event_moment(event: &ForgettingEvent) -> Moment {
        Moment { episode: event.drop.episode as u64 + 1, time_step: 0 }
    }

    /// Goes to an event and says what it is.
    pub(super) fn go_to_event(&mut self, side: usize, event: ForgettingEvent) {
        self.jump(Self::event_moment(&event));
        self.current_event = Some((side, event));
        // Shown from its onset, though the rule knew of it only rows later.
        self.notice = Some(format!("{} · {}", self.describe_event(side, &event), Self::found_words(&event)));
    }

    pub(super) fn next_event(&mut self) {
        let now = self.lead().moment();
        let next = self.listed_events().into_iter().find(|(_, e)| Self::event_moment(e) > now);
        match next {
            Some((side, event)) => self.go_to_event(side, event),
            None if self.all_finished() => self.notice = Some(self.none_listed("later")),
            None => {
                let known = self.listed_events().len();
                self.start_goal(Goal::NextEvent(known));
            }
        }
    }

    pub(super) fn prev_event(&mut self) {
        let now = self.lead().moment();
        let prev = self.listed_events().into_iter().rfind(|(_, e)| Self::event_moment(e) < now);
        match prev {
            Some((side, event)) => self.go_to_event(side, event),
            None => self.notice = Some(self.none_listed("earlier")),
        }
    }

    /// `no later forgetting event`, naming the filter if one hides events.
    fn none_listed(&self, which: &str) -> String {
        match self.filter_words() {
            words if words.is_empty() => format!("no {which} forgetting event"),
            words => format!("no {which} forgetting event of {words} (f / l change the filter)"),
        }
    }

    /// The panels on screen, in focus order ([`crate::ui::layout`] decides).
    pub(crate) fn panels_on_screen(&self) -> Vec<Panel> {
        let (w, h) = self.size;
        areas(ratatui::layout::Rect::new(0, 0, w, h), &self.shape()).panels()
    }

    pub(super) fn move_focus(&mut self, step: isize) {
        let panels = self.panels_on_screen();
        let at = panels.iter().position(|p| *p == self.focus).unwrap_or(0) as isize;
        let n = panels.len() as isize;
        self.focus = panels[(at + step).rem_euclid(n) as usize];
    }

    /// `j` / `k`: scrolls the help when it is open, else moves the topmost list's selection, the selected memory row (Working memory
    /// and Layer ends share it), or scrolls the focused panel.
    pub(super) fn move_by(&mut self, delta: isize) {
        if self.help {
            self.scroll_help(delta);
        } else if !self.overlays.is_empty() {
            self.move_in_overlay(delta);
        } else if matches!(self.focus, Panel::WorkingMemory | Panel::LayerEnds) {
            self.move_selection(delta);
        } else {
            self.scroll_by(delta);
        }
    }

    /// Moves the selected memory row and scrolls so that it is on screen.
    fn move_selection(&mut self, delta: isize) {
        // The rows do not depend on which one is selected: the content measured still holds.
        let Some(content) = self.content.take() else { return };
        let rows = content.rows(self.focus);
        if !rows.is_empty() {
            let at = self.selected.and_then(|s| rows.iter().position(|r| *r == s));
            let next = match at {
                Some(i) => i.saturating_add_signed(delta).min(rows.len() - 1),
                // From no selection, the first row is one move: j selects it, End the last.
                None => delta.unsigned_abs().saturating_sub(1).min(rows.len() - 1) * usize::from(delta > 0),
            };
            self.selected = Some(rows[next]);
            let mut scroll = self.scroll;
            self.follow_selection_in(&mut scroll, &content);
            self.scroll = scroll;
        }
        self.content = Some(content);
    }

    /// Scrolls Working memory and Layer ends so that both show the selected state.
    fn follow_selection_in(&self, scroll: &mut [usize; PANELS.len()], content: &Content) {
        let Some(state) = self.selected else { return };
        for panel in [Panel::WorkingMemory, Panel::LayerEnds] {
            let Some(at) = content.rows(panel).iter().position(|r| *r == state) else { continue };
            let height = self.visible_rows(panel).max(1);
            let i = panel.index();
            if at < scroll[i] {
                scroll[i] = at;
            } else if at >= scroll[i] + height {
                scroll[i] = at + 1 - height;
            }
        }
    }

    /// Rows a panel shows at once (its height within the borders, less its header lines).
    pub(super) fn visible_rows(&self, panel: Panel) -> usize {
        let (w, h) = self.size;
        let area = areas(ratatui::layout::Rect::new(0, 0, w, h), &self.shape()).area(0, panel);
        area.map_or(1, |a| usize::from(a.height.saturating_sub(4)))
    }

    /// Scrolls the focused panel, within its content (the panel's own line count).
    pub(super) fn scroll_by(&mut self, delta: isize) {
        let i = self.focus.index();
        let Some(lines) = self.content.as_ref().map(|c| c.lines[i]) else { return };
        let at = self.scroll[i].min(lines.saturating_sub(1));
        self.scroll[i] = at.saturating_add_signed(delta).min(lines.saturating_sub(1));
    }

    /// PgDn / PgUp: a page of the help (its height on screen) or [`PAGE`] rows elsewhere.
    pub(super) fn page(&mut self, down: bool) {
        let page = if self.help { self.help_extent().page.max(1) } else { PAGE } as isize;
        self.move_by(if down { page } else { -page });
    }

    /// End / Home: as far down or up as the help, the list, the rows or the panel go.
    pub(super) fn scroll_to_end(&mut self, down: bool) {
        self.move_by(if down { isize::MAX } else { -isize::MAX });
    }
}
