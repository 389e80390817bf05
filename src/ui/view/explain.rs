//! The overlays that explain forgetting: the list of events, one event's inspector (the pairs
//! behind its drop and what restoring them gives back), and one pair's history.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use super::panel::{fit, fit_state, visible};
use crate::named::Named;
use crate::ui::app::{App, Overlay};
use crate::ui::theme::Theme;

/// The topmost explaining overlay, ready to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct OverlayView {
    pub theme: Theme,
    pub title: String,
    /// Lines above the rows (a summary), always shown.
    pub head: Vec<String>,
    pub rows: Vec<String>,
    /// The selected row, if the rows are a list to choose from.
    pub selected: Option<usize>,
    pub hint: String,
}

fn score(x: f64, integral: bool) -> String {
    if integral { format!("{x:.0}") } else { format!("{x:.2}") }
}

impl OverlayView {
    pub fn build(app: &App, theme: Theme) -> Option<Self> {
        let view = match app.overlays().last()? {
            Overlay::Events { selected } => {
                let filter = app.event_filter();
                let info = app.lead().snapshot().info;
                let subtask = filter.subtask.and_then(|j| info.subtasks.get(j)).map_or("every subtask", |s| s.id);
                let layer = filter.layer.map_or("every layer".to_string(), |l| format!("layer {}", l + 1));
                let rows: Vec<String> = app
                    .listed_events()
                    .iter()
                    .map(|(side, e)| {
                        let integral = info.subtasks.get(e.subtask).is_some_and(|s| s.integral);
                        format!(
                            "{} · lowest {} at ep {}",
                            app.describe_event(*side, e),
                            score(e.lowest.score, integral),
                            e.lowest.episode
                        )
                    })
                    .collect();
                let head = vec![format!("{} events of {subtask}, {layer}", rows.len())];
                Self {
                    theme,
                    title: "Forgetting events".into(),
                    head,
                    selected: (!rows.is_empty()).then_some(*selected),
                    rows,
                    hint: "j / k select · Enter explains · f subtask · l layer · Esc closes".into(),
                }
            }
            Overlay::Inspect { side, event, explained, selected } => {
                let e = explained;
                let n = e.integral;
                let restoring = &e.restoring;
                let head_line = format!(
                    "restoring {} pair{} returns {} from {} to {} of its {}",
                    restoring.pairs.len(),
                    if restoring.pairs.len() == 1 { "" } else { "s" },
                    e.subtask,
                    score(e.unrestored_score, n),
                    score(restoring.score, n),
                    score(e.reference.score, n)
                );
                let agent_w = e.pairs.iter().map(|p| p.agent_name.chars().count()).max().unwrap_or(1).clamp(5, 9);
                let state_w = e
                    .pairs
                    .iter()
                    .map(|p| format!("#{} {}", p.state, p.state_label).chars().count())
                    .max()
                    .unwrap_or(5)
                    .clamp(5, 30);
                let move_w = e
                    .pairs
                    .iter()
                    .map(|p| p.before.chars().count() + p.after.chars().count() + 3)
                    .max()
                    .unwrap_or(6)
                    .clamp(6, 21);
                let head = vec![
                    head_line,
                    format!(
                        "{} pairs changed since ep {}; all restored: {}",
                        e.pairs.len(),
                        e.reference.episode,
                        score(e.restored_all_score, n)
                    ),
                    format!(
                        "{:>8}  {:<agent_w$} {:<state_w$} {:<move_w$} {:>7} {:<11} {:>9}",
                        "restored", "agent", "state", "change", "at ep", "cause", "visits r/d"
                    ),
                ];
                let rows = e
                    .pairs
                    .iter()
                    .map(|p| {
                        let member = restoring.pairs.contains(&(p.agent, p.state));
                        format!(
                            "{:>8}{} {:<agent_w$} {} {:<move_w$} {:>7} {:<11} {:>4}/{:<4}",
                            score(p.restored_score, n),
                            if member { "!" } else { " " },
                            fit(&p.agent_name, agent_w),
                            fit_state(&format!("#{} {}", p.state, p.state_label), p.state, state_w),
                            fit(&format!("{} → {}", p.before, p.after), move_w),
                            p.changed_at.map_or("–".into(), |c| c.to_string()),
                            p.cause.map_or("–", Named::name),
                            p.visits_reference,
                            p.visits_drop
                        )
                    })
                    .collect();
                Self {
                    theme,
                    title: format!("Event · {}", app.describe_event(*side, event)),
                    head,
                    rows,
                    selected: Some(*selected),
                    hint: "! the smallest set that ends the drop · j / k select · Enter history · Esc closes".into(),
                }
            }
            Overlay::History { history, scroll } => {
                let h = history;
                let ends: Vec<String> = h.layer_ends.iter().map(|(l, a)| format!("L{l} {a}")).collect();
                let head = vec![
                    format!("at the layer ends: {}", if ends.is_empty() { "none yet".into() } else { ends.join(", ") }),
                    format!(
                        "in long-term memory: {}",
                        if h.long_term.is_empty() { "nothing".into() } else { h.long_term.join(" ") }
                    ),
                ];
                let mut rows: Vec<String> = h
                    .history
                    .iter()
                    .map(|c| {
                        let scores: Vec<String> = c
                            .scores
                            .iter()
                            .map(
                                |(id, v)| {
                                    if v.fract() == 0.0 { format!("{id} {v:.0}") } else { format!("{id} {v:.2}") }
                                },
                            )
                            .collect();
                        format!(
                            "after ep {:>7}  {:<20} {:<11} {}",
                            c.episode,
                            format!("{} → {}", c.before, c.after),
                            c.cause.name(),
                            scores.join(" ")
                        )
                    })
                    .collect();
                if rows.is_empty() {
                    rows.push("the pair has not changed up to now".into());
                }
                let rows = rows.split_off((*scroll).min(rows.len().saturating_sub(1)));
                Self {
                    theme,
                    title: format!("History · {} in #{} {}", h.agent_name, h.state, h.state_label),
                    head,
                    rows,
                    selected: None,
                    hint: "j / k scroll · Esc closes".into(),
                }
            }
        };
        Some(view)
    }
}

impl Widget for &OverlayView {
    /// Drawn over most of `area` (the whole screen).
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let (w, h) = ((area.width * 9 / 10).max(area.width.min(60)), (area.height * 4 / 5).max(area.height.min(12)));
        let rect = Rect { x: area.x + (area.width - w) / 2, y: area.y + (area.height - h) / 2, width: w, height: h };
        let title = format!(" {} ", crate::text::clean(&self.title));
        let block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(title);
        let inner = block.inner(rect);
        Clear.render(rect, buf);
        block.render(rect, buf);
        let width = inner.width as usize;
        let mut lines: Vec<Line<'_>> = self.head.iter().map(|l| Line::styled(fit(l, width), theme.dim())).collect();
        let room = inner.height.saturating_sub(lines.len() as u16 + 1);
        // The selected row stays on screen.
        let scroll = self.selected.map_or(0, |s| s.saturating_sub(room.saturating_sub(1) as usize));
        let rows: Vec<Line<'_>> = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let chosen = self.selected == Some(i);
                let text = format!("{}{}", if chosen { "▸" } else { " " }, r);
                if chosen { Line::styled(fit(&text, width), theme.selected()) } else { Line::raw(fit(&text, width)) }
            })
            .collect();
        lines.extend(visible(rows, scroll, room, theme));
        Paragraph::new(lines).render(inner, buf);
        if inner.height > 0 {
            let last = Rect { y: inner.y + inner.height - 1, height: 1, ..inner };
            Paragraph::new(Line::from(Span::styled(fit(&self.hint, width), theme.dim()))).render(last, buf);
        }
    }
}
