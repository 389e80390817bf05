//! The overlays that explain forgetting: the list of events, one event's inspector (the pairs
//! behind its drop and what restoring them gives back), and one pair's history.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use super::panel::{fit, visible};
use crate::domains::DomainInfo;
use crate::experiment::explain::{ExplainedEvent, Measured, PairHistory};
use crate::named::Named;
use crate::text::count;
use crate::ui::app::{App, EventMoment, Overlay};
use crate::ui::theme::Theme;

/// The topmost explaining overlay, ready to draw.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct OverlayView {
    pub(crate) theme: Theme,
    pub(crate) title: String,
    /// Lines above the rows (a summary), always shown.
    pub(crate) head: Vec<String>,
    pub(crate) rows: Vec<String>,
    /// The selected row, if the rows are a list to choose from.
    pub(crate) selected: Option<usize>,
    pub(crate) hint: String,
}

fn score(x: f64, integral: bool) -> String {
    if integral { format!("{x:.0}") } else { format!("{x:.2}") }
}

/// Where an overlay is drawn on a screen of `area`: nearly all of a narrow screen, nine tenths
/// of a wide one.
fn frame(area: Rect) -> Rect {
    let w = if area.width < 100 { area.width.saturating_sub(2).max(area.width.min(60)) } else { area.width * 9 / 10 };
    let h = (area.height * 4 / 5).max(area.height.min(12));
    Rect { x: area.x + (area.width - w) / 2, y: area.y + (area.height - h) / 2, width: w, height: h }
}

/// Characters a row has on a screen of `size` (inside the border, after the selection mark).
fn row_room(size: (u16, u16)) -> usize {
    usize::from(frame(Rect::new(0, 0, size.0, size.1)).width.saturating_sub(3))
}

/// Widest of `texts` (in characters), at least `least`.
fn widest<'a>(texts: impl Iterator<Item = &'a str>, least: usize) -> usize {
    texts.map(|t| t.chars().count()).max().unwrap_or(0).max(least)
}

/// Table cells, each padded to its column's width; the last column takes the rest.
fn cells(values: &[String], widths: &[usize]) -> String {
    values.iter().zip(widths).map(|(v, &w)| fit(v, w)).collect::<Vec<_>>().join(" ")
}

impl OverlayView {
    pub(crate) fn build(app: &App, theme: Theme) -> Option<Self> {
        let room = row_room(app.size());
        let view = match app.overlays().last()? {
            Overlay::Events { selected } => {
                let filter = app.event_filter();
                let info = app.lead().snapshot().info;
                let subtask = filter.subtask.and_then(|j| info.subtasks.get(j)).map_or("every subtask", |s| s.id);
                let layer = filter.layer.map_or("every layer".to_string(), |l| format!("layer {}", l + 1));
                // Lowest points move while the run reads on; an event is found a few rows
                // after its onset (the rule's lag), and the list says when.
                let so_far = if app.all_finished() { "" } else { ", lowest so far" };
                let rows: Vec<String> = app
                    .listed_events()
                    .iter()
                    .map(|(side, e)| format!("{} · {}{so_far}", app.describe_event(*side, e), App::found_words(e)))
                    .collect();
                let head = vec![format!("{} of {subtask}, {layer}", count(rows.len(), "event"))];
                Self {
                    theme,
                    title: "Forgetting events".into(),
                    head,
                    selected: (!rows.is_empty()).then_some(*selected),
                    rows,
                    hint: "j / k select · Enter explains · f subtask · l layer · Esc closes".into(),
                }
            }
            Overlay::Inspect { side, event, explained, selected, moment, .. } => {
                inspector(app, theme, (*side, event, *moment), explained, *selected, room)
            }
            Overlay::History { history, scroll } => history_view(theme, app.lead().snapshot().info, history, *scroll),
        };
        Some(view)
    }
}

fn inspector(
    app: &App,
    theme: Theme,
    (side, event, moment): (usize, &crate::metrics::ForgettingEvent, EventMoment),
    e: &ExplainedEvent,
    selected: usize,
    room: usize,
) -> OverlayView {
    let n = e.integral;
    let summary = match &e.restoring {
        Some(r) => format!(
            "restoring {} gives {} back {} (from {}; it was {})",
            count(r.pairs.len(), "pair"),
            e.subtask,
            score(r.score, n),
            score(e.unrestored_score, n),
            score(e.reference.score, n)
        ),
        None if e.pairs.is_empty() => {
            format!("no pair changed: the drop to {} is in the measure, not forgetting", score(e.unrestored_score, n))
        }
        None => format!(
            "restoring them, best first, never ends the drop: all give {} (needs {})",
            score(e.restored_all_score, n),
            score(e.ended_from, n)
        ),
    };
    let mut head = vec![
        summary,
        format!(
            "{} changed from ep {} to ep {}; all restored: {}",
            count(e.pairs.len(), "pair"),
            e.reference.episode,
            e.explained.episode,
            score(e.restored_all_score, n)
        ),
    ];
    if !e.pairs.is_empty() && e.reference_measured_by == Measured::Training && e.reference_policy_score < e.ended_from {
        head.push(format!(
            "the reference {} was a training episode's (exploring); greedily that policy scores {}",
            score(e.reference.score, n),
            score(e.reference_policy_score, n)
        ));
    }
    let lab = app.sides().get(side).map_or(app.lead(), |s| &s.lab);
    let info = lab.snapshot().info;
    let table: Vec<[String; 7]> = e
        .pairs
        .iter()
        .map(|p| {
            let member = e.restoring.as_ref().is_some_and(|r| r.pairs.contains(&(p.agent, p.state)));
            [
                format!("{}{}", score(p.restored_score, n), if member { "!" } else { "" }),
                p.agent_name.clone(),
                format!("#{} {}", p.state, p.state_label),
                format!("{} → {}", info.mask_label(p.before), info.mask_label(p.after)),
                match (p.changed_at, p.at_layer_start) {
                    (None, _) => "–".into(),
                    (Some(c), None) => c.to_string(),
                    (Some(c), Some(l)) => format!("{c}→L{l}"),
                },
                p.cause.map_or("–", Named::name).to_string(),
                format!("{}/{}", p.visits_reference, p.visits_drop),
            ]
        })
        .collect();
    let titles = ["alone", "agent", "state", "change", "at ep", "cause", "visits"];
    let mut widths: Vec<usize> =
        (0..titles.len()).map(|c| widest(table.iter().map(|r| r[c].as_str()), titles[c].chars().count())).collect();
    // The state's words take what is left; on a narrow screen the visits, then the cause, go.
    let mut columns: Vec<usize> = (0..titles.len()).collect();
    let fixed = |columns: &[usize], widths: &[usize]| -> usize {
        columns.iter().filter(|&&c| c != 2).map(|&c| widths[c] + 1).sum()
    };
    for dropped in [6, 5] {
        if room.saturating_sub(fixed(&columns, &widths)) >= 14 {
            break;
        }
        columns.retain(|&c| c != dropped);
    }
    widths[2] = widths[2].min(room.saturating_sub(fixed(&columns, &widths)).max(5));
    let pick =
        |row: &[String]| -> (Vec<String>, Vec<usize>) { columns.iter().map(|&c| (row[c].clone(), widths[c])).unzip() };
    let (names, name_widths) = pick(&titles.map(String::from));
    head.push(format!(" {}", cells(&names, &name_widths)));
    // The state's cell leads with its id, so a cut one (`#112 airborne b…`) still tells the
    // rows apart; it needs no id again at its end.
    let rows = table
        .iter()
        .map(|row| {
            let (values, widths) = pick(row);
            cells(&values, &widths)
        })
        .collect();
    OverlayView {
        theme,
        // The moment first: a narrow screen cuts the title's end.
        title: format!("Event {} (ep {}) · {}", moment.words(), e.explained.episode, app.describe_event(side, event)),
        head,
        rows,
        selected: Some(selected),
        hint: match e.restoring {
            Some(_) => {
                "! the smallest set that ends the drop · m lowest/onset/now · j / k · Enter history · Esc".into()
            }
            None => "m lowest / onset / now · j / k select · Enter history · Esc closes".into(),
        },
    }
}

fn history_view(theme: Theme, info: &DomainInfo, h: &PairHistory, scroll: usize) -> OverlayView {
    let p = &h.pair;
    let ends: Vec<String> =
        p.layer_ends.iter().map(|v| format!("L{} {}", v.layer, info.mask_label(v.action))).collect();
    let stored: Vec<String> =
        p.long_term.iter().map(|v| format!("{}@L{}", info.mask_label(v.action), v.layer)).collect();
    let ids: Vec<&str> =
        h.history.first().map(|c| c.scores.iter().map(|(id, _)| id.as_str()).collect()).unwrap_or_default();
    let table: Vec<Vec<String>> = h
        .history
        .iter()
        .map(|c| {
            let mut row = vec![
                match c.at_layer_start {
                    None => c.episode.to_string(),
                    Some(l) => format!("{}→L{l}", c.episode),
                },
                format!("{} → {}", info.mask_label(c.before), info.mask_label(c.after)),
                c.cause.name().to_string(),
            ];
            row.extend(
                c.scores.iter().map(|(_, v)| if v.fract() == 0.0 { format!("{v:.0}") } else { format!("{v:.2}") }),
            );
            row
        })
        .collect();
    let mut titles: Vec<String> = ["after ep", "change", "cause"].map(String::from).to_vec();
    titles.extend(ids.iter().map(|id| id.to_string()));
    let widths: Vec<usize> =
        (0..titles.len()).map(|c| widest(table.iter().map(|r| r[c].as_str()), titles[c].chars().count())).collect();
    let mut head = vec![
        format!("at the layer ends: {}", if ends.is_empty() { "none yet".into() } else { ends.join(", ") }),
        format!("in long-term memory: {}", if stored.is_empty() { "nothing".into() } else { stored.join(" ") }),
    ];
    let mut rows: Vec<String> = table.iter().map(|r| cells(r, &widths)).collect();
    if rows.is_empty() {
        rows.push("the pair has not changed up to now".into());
    } else {
        head.push(format!(" {}", cells(&titles, &widths)));
    }
    let rows = rows.split_off(scroll.min(rows.len().saturating_sub(1)));
    OverlayView {
        theme,
        title: format!("History · {} in #{} {}", p.agent_name, p.state, p.state_label),
        head,
        rows,
        selected: None,
        hint: "j / k scroll · Esc closes".into(),
    }
}

impl Widget for &OverlayView {
    /// Drawn over most of `area` (the whole screen).
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let rect = frame(area);
        let title = format!(" {} ", crate::text::clean(&self.title));
        let block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(title);
        let inner = block.inner(rect);
        Clear.render(rect, buf);
        block.render(rect, buf);
        let width = inner.width as usize;
        let mut lines: Vec<Line<'_>> = self.head.iter().map(|l| Line::styled(fit(l, width), theme.dim())).collect();
        let room = inner.height.saturating_sub(lines.len() as u16 + 1);
        // The selected row stays on screen, above the `↓ n more` line where rows follow it.
        let (n, room_rows) = (self.rows.len(), room as usize);
        let scroll = match self.selected {
            Some(s) if n > room_rows => s.saturating_sub(room_rows.saturating_sub(2)).min(n - room_rows),
            _ => 0,
        };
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
