//! The Layer ends panel: every state known at a layer end × the layer ends, with changes and
//! reversions marked.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::{PanelFrame, block, fit, visible};
use crate::ui::theme::Theme;
use crate::ui::view::RunView;

/// Widest layer-end column: a mark and the longest action label with a tie count.
const CELL: usize = 11;
/// Narrowest state label.
const LABEL: usize = 8;

pub fn draw(frame: &mut Frame<'_>, area: Rect, run: &RunView, pf: PanelFrame, scroll: usize, theme: Theme) {
    let model = &run.layer_ends;
    let block = block(&pf, "Δ ↺", theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    if model.headers.is_empty() {
        let line = Line::styled("no layer has ended yet", theme.dim());
        frame.render_widget(Paragraph::new(line), inner);
        return;
    }
    let width = inner.width as usize;
    // Every layer end keeps a column: narrower ones when there are many.
    let cell = (width.saturating_sub(LABEL) / model.headers.len()).clamp(3, CELL);
    let label_width = width.saturating_sub(model.headers.len() * cell);
    let head: String = model.headers.iter().map(|h| fit(&format!(" {h}"), cell)).collect();
    let mut lines = vec![Line::styled(format!("{}{head}", fit("state", label_width)), theme.dim())];
    let rows = model
        .rows
        .iter()
        .map(|(label, cells)| {
            let mut spans = vec![Span::raw(fit(label, label_width))];
            for c in cells {
                let (mark, style) = if c.reverted {
                    ("↺", theme.reverted())
                } else if c.changed {
                    ("Δ", theme.changed())
                } else {
                    (" ", Style::new())
                };
                spans.push(Span::styled(fit(&format!("{mark}{}", c.action), cell), style));
            }
            Line::from(spans)
        })
        .collect();
    lines.extend(visible(rows, scroll, inner.height.saturating_sub(1), theme));
    frame.render_widget(Paragraph::new(lines), inner);
}
