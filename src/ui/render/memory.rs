//! The Working memory and Long-term memory panels of the selected agent.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::{PanelFrame, block, fit, visible};
use crate::scenario::MemoryKind;
use crate::ui::theme::Theme;
use crate::ui::view::{PairRow, RunView};

/// Width of one Q-value column.
const VALUE_WIDTH: usize = 6;

/// The marks of a pair, one symbol each so that no meaning rests on colour.
fn marks(p: &PairRow, theme: Theme) -> Vec<Span<'static>> {
    let one = |on: bool, symbol: &'static str, style| Span::styled(if on { symbol } else { " " }, style);
    vec![
        one(p.current, "▶", theme.agent()),
        one(p.changed, "Δ", theme.changed()),
        one(p.reverted, "↺", theme.reverted()),
        one(p.mutated, "*", theme.changed()),
        one(p.differs, "≠", theme.warning()),
        Span::styled(p.origin.to_string(), if p.origin == 'L' { theme.long_term() } else { theme.dim() }),
        Span::raw(" "),
    ]
}

pub fn working(frame: &mut Frame<'_>, area: Rect, run: &RunView, pf: PanelFrame, scroll: usize, theme: Theme) {
    let note = format!("{} · {} pairs", run.agent_name, run.pairs.len());
    let block = block(&pf, &note, theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let width = inner.width as usize;
    let marks_width = 7;
    let mut lines = Vec::new();
    let show_values = run.q_actions.as_ref().filter(|a| width >= marks_width + 14 + a.len() * VALUE_WIDTH);
    if let Some(actions) = show_values {
        let label_width = width - marks_width - actions.len() * VALUE_WIDTH;
        let head: String =
            actions.iter().map(|a| format!("{:>w$}", fit(a, VALUE_WIDTH - 1), w = VALUE_WIDTH)).collect();
        lines
            .push(Line::styled(format!("{}{}{head}", " ".repeat(marks_width), fit("state", label_width)), theme.dim()));
    }
    if run.pairs.is_empty() {
        lines.push(Line::styled("no state met yet", theme.dim()));
    }
    for p in &run.pairs {
        let mut spans = marks(p, theme);
        match (show_values, &p.values) {
            (Some(actions), Some(values)) => {
                let label_width = width - marks_width - actions.len() * VALUE_WIDTH;
                spans.push(Span::raw(fit(&p.label, label_width)));
                for (a, v) in values.iter().enumerate() {
                    let greedy = p.greedy & (1 << a) != 0;
                    let text = format!("{:>w$}", format!("{v:.2}{}", if greedy { "*" } else { " " }), w = VALUE_WIDTH);
                    spans.push(Span::styled(text, if greedy { theme.agent() } else { theme.dim() }));
                }
            }
            _ => {
                // A space, then the longest label (8) with a tie count (`+6`).
                let action_width = 11.min(width.saturating_sub(marks_width));
                let label_width = width.saturating_sub(marks_width + action_width);
                spans.push(Span::raw(fit(&p.label, label_width)));
                let style = if p.reverted {
                    theme.reverted()
                } else if p.changed {
                    theme.changed()
                } else {
                    ratatui::style::Style::new()
                };
                spans.push(Span::styled(fit(&format!(" {}", p.action), action_width), style));
            }
        }
        lines.push(Line::from(spans));
    }
    // The header stays; the rows scroll.
    let keep = usize::from(show_values.is_some());
    let rows = lines.split_off(keep);
    lines.extend(visible(rows, scroll, inner.height.saturating_sub(keep as u16), theme));
    frame.render_widget(Paragraph::new(lines), inner);
}

pub fn long_term(frame: &mut Frame<'_>, area: Rect, run: &RunView, pf: PanelFrame, scroll: usize, theme: Theme) {
    let total: usize = run.ltm.iter().map(|r| r.entries.len()).sum();
    let note = if run.memory == MemoryKind::Cll { format!("{} · {total}", run.agent_name) } else { String::new() };
    let block = block(&pf, &note, theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let lines = if run.memory == MemoryKind::Ll {
        vec![Line::styled("none: LL keeps no long-term memory", theme.dim())]
    } else if run.ltm.is_empty() {
        vec![Line::styled("empty until a layer ends", theme.dim())]
    } else {
        // Each state, then its entries under it.
        run.ltm
            .iter()
            .flat_map(|r| {
                let entries = Span::styled(r.entries.join(" "), theme.long_term());
                [Line::raw(r.label.clone()), Line::from(vec![Span::raw("  "), entries])]
            })
            .collect()
    };
    let wrapped = lines;
    frame.render_widget(Paragraph::new(visible(wrapped, scroll, inner.height, theme)), inner);
}
