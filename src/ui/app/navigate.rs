//! Moving around: jumps to a moment or to a forgetting event, the focus among the panels on
//! screen, and scrolling within them.

use super::App;
use super::play::Goal;
use crate::engine::Moment;
use crate::metrics::events::ForgettingEvent;
use crate::ui::layout::{Panel, areas};

/// Lines a page scroll moves.
const PAGE: usize = 10;

impl App {
    /// Moves every run to `target`: back to the nearest saved moment before it, then forward
    /// as a goal (in slices, like any run ahead).
    pub(super) fn jump(&mut self, target: Moment) {
        self.stop();
        let total = self.lead().setup().total_episodes();
        let target = Moment { episode: target.episode.min(total), time_step: target.time_step };
        for side in &mut self.sides {
            side.lab.rewind(target);
        }
        self.start_goal(Goal::Moment(target));
    }

    /// Forgetting events of every run, by episode, with the side they happened in.
    pub fn all_events(&self) -> Vec<(usize, ForgettingEvent)> {
        let mut all: Vec<(usize, ForgettingEvent)> =
            self.sides.iter().enumerate().flat_map(|(i, r)| r.events.events.iter().map(move |e| (i, *e))).collect();
        all.sort_by_key(|(i, e)| (e.episode, *i, e.subtask));
        all
    }

    pub(super) fn next_event(&mut self) {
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

    pub(super) fn prev_event(&mut self) {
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

    /// The panels on screen, in focus order ([`crate::ui::layout`] decides).
    pub fn panels_on_screen(&self) -> Vec<Panel> {
        let (w, h) = self.size;
        areas(ratatui::layout::Rect::new(0, 0, w, h), &self.shape()).panels()
    }

    pub(super) fn move_focus(&mut self, step: isize) {
        let panels = self.panels_on_screen();
        let at = panels.iter().position(|p| *p == self.focus).unwrap_or(0) as isize;
        let n = panels.len() as isize;
        self.focus = panels[(at + step).rem_euclid(n) as usize];
    }

    /// Scrolls the focused panel, within its content (the panel's own line count).
    pub(super) fn scroll_by(&mut self, delta: isize) {
        let i = self.focus.index();
        let lines = crate::ui::view::content_lines(self, self.focus);
        let at = self.scroll[i].min(lines.saturating_sub(1));
        self.scroll[i] = at.saturating_add_signed(delta).min(lines.saturating_sub(1));
    }

    /// Keeps every scroll inside its panel's content, after an action that can shorten it
    /// (going back in time, another agent, another run).
    pub(super) fn clamp_scrolls(&mut self) {
        for panel in crate::ui::layout::PANELS {
            let lines = crate::ui::view::content_lines(self, panel);
            let i = panel.index();
            self.scroll[i] = self.scroll[i].min(lines.saturating_sub(1));
        }
    }

    pub(super) fn page(&mut self, down: bool) {
        self.scroll_by(if down { PAGE as isize } else { -(PAGE as isize) });
    }
}
