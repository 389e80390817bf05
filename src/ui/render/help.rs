//! Overlays: the help, generated from the keymap, and the episode prompt.

use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph};

use crate::ui::theme::Theme;

fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let [row] = Layout::vertical([Constraint::Length(height.min(area.height))]).flex(Flex::Center).areas(area);
    let [cell] = Layout::horizontal([Constraint::Length(width.min(area.width))]).flex(Flex::Center).areas(row);
    cell
}

pub fn draw(frame: &mut Frame<'_>, area: Rect, bindings: &[(String, String)], theme: Theme) {
    let key_width = bindings.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0);
    let entry = |(keys, what): &(String, String)| {
        vec![Span::styled(format!(" {keys:<key_width$}  "), theme.agent()), Span::raw(what.clone())]
    };
    // One binding a line, or two side by side when the screen is too short for one column.
    let columns = if bindings.len() + 5 > area.height as usize { 2 } else { 1 };
    let rows = bindings.len().div_ceil(columns);
    let entry_width = bindings.iter().map(|b| entry(b).iter().map(|s| s.width()).sum::<usize>()).max().unwrap_or(0);
    let mut lines: Vec<Line<'_>> = (0..rows)
        .map(|r| {
            let mut spans = Vec::new();
            for c in 0..columns {
                if let Some(b) = bindings.get(c * rows + r) {
                    let e = entry(b);
                    let used: usize = e.iter().map(|s| s.width()).sum();
                    spans.extend(e);
                    if c + 1 < columns {
                        spans.push(Span::raw(" ".repeat(entry_width + 2 - used)));
                    }
                }
            }
            Line::from(spans)
        })
        .collect();
    lines.push(Line::styled(" Marks: ▶ current state  Δ changed this layer  ↺ reverted", theme.dim()));
    lines.push(Line::styled(" * mutated  ≠ differs from the other run", theme.dim()));
    lines.push(Line::styled(" Origin: r random  m mutation  L long-term memory  g given", theme.dim()));
    lines
        .push(Line::styled(" World: A airborne a grounded ✗ out + target ▣ depot ▓░· seen all/some/none", theme.dim()));
    let width = lines.iter().map(|l| l.width() as u16).max().unwrap_or(20) + 2;
    let rect = centered(area, width, lines.len() as u16 + 2);
    let block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(" Help · ? or Esc closes ");
    frame.render_widget(Clear, rect);
    frame.render_widget(Paragraph::new(lines).block(block), rect);
}

/// The walkthrough's narration pane.
pub fn narration(frame: &mut Frame<'_>, area: Rect, n: &crate::ui::view::Narration, theme: Theme) {
    let title = format!(" Narration · {} · step {}/{} ", n.title, n.step, n.steps);
    let block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(title);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [text, hint] = Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
    frame.render_widget(Paragraph::new(n.text.as_str()).wrap(ratatui::widgets::Wrap { trim: true }), text);
    frame.render_widget(Paragraph::new(Line::styled(n.hint.as_str(), theme.dim())), hint);
}

pub fn prompt(frame: &mut Frame<'_>, area: Rect, digits: &str, theme: Theme) {
    let rect = centered(area, 40, 3);
    let block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(" Jump to episode ");
    frame.render_widget(Clear, rect);
    frame.render_widget(Paragraph::new(format!(" {digits}▏ Enter jumps, Esc cancels")).block(block), rect);
}
