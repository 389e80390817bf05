//! The Agents panel: per agent its condition, fuel, decoded state, last action and reward.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::{PanelFrame, block, fit, visible};
use crate::ui::theme::Theme;
use crate::ui::view::RunView;

pub fn draw(frame: &mut Frame<'_>, area: Rect, run: &RunView, pf: PanelFrame, scroll: usize, theme: Theme) {
    let block = block(&pf, "", theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let width = inner.width as usize;
    let lines = run
        .agents
        .iter()
        .map(|a| {
            let head = format!("{}{} ", if a.selected { '▶' } else { ' ' }, a.name);
            let mut spans = vec![Span::styled(head, if a.selected { theme.selected() } else { theme.agent() })];
            if !a.condition.is_empty() {
                spans.push(Span::raw(format!("{:<3} ", a.condition)));
            }
            if let Some(fuel) = a.fuel {
                spans.push(Span::raw(format!("fuel {:<6}", format!("{fuel:.1}"))));
            }
            // A fixed-width tail, so the actions line up.
            let reward = a.reward.map_or(String::new(), |r| format!("r {r}"));
            let tail = format!("→ {:<8} {reward:<5}", a.action);
            let used: usize = spans.iter().map(|s| s.content.chars().count()).sum();
            let state_width = width.saturating_sub(used + tail.chars().count() + 1);
            spans.push(Span::styled(fit(&a.state, state_width), theme.dim()));
            spans.push(Span::raw(format!(" {tail}")));
            Line::from(spans)
        })
        .collect();
    frame.render_widget(Paragraph::new(visible(lines, scroll, inner.height, theme)), inner);
}
