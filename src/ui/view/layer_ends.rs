//! The Layer ends panel: every state known at a layer end × the layer ends, with the action at
//! each end, changes and reversions marked.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, fit, fit_state, visible};
use crate::engine::LayerEnd;
use crate::ids::StateId;
use crate::memory::{ActionMask, PairOrigin};
use crate::metrics::reverted;
use crate::text::clean;

/// Widest layer-end column: a mark and the longest action label with a tie count.
const CELL: usize = 11;
/// Narrowest state label.
const LABEL: usize = 8;

#[derive(Clone, Debug, PartialEq, Default)]
pub struct LayerEndsPanel {
    pub frame: PanelFrame,
    /// `L1`, `L2`, ... for the layer ends so far.
    pub headers: Vec<String>,
    pub rows: Vec<EndRow>,
}

/// One state's pairs at the layer ends.
#[derive(Clone, Debug, PartialEq)]
pub struct EndRow {
    pub state: u16,
    pub label: String,
    pub cells: Vec<EndCell>,
    pub selected: bool,
    pub named: bool,
    /// Named by the lesson's step.
    pub spotlit: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct EndCell {
    pub action: String,
    pub(crate) changed: bool,
    pub(crate) reverted: bool,
}

/// The states known at any layer end of `agent`, in id order.
fn layer_end_states(ends: &[LayerEnd], agent: usize) -> Vec<usize> {
    let states = ends.first().and_then(|e| e.policies.get(agent)).map_or(0, |p| p.masks.len());
    (0..states).filter(|&s| ends.iter().any(|e| e.policies.get(agent).is_some_and(|p| p.masks[s] != 0))).collect()
}

impl LayerEndsPanel {
    pub(crate) fn build(input: &PanelInput<'_>, frame: PanelFrame) -> Self {
        let (ends, agent) = (input.snap.layer_ends, input.agent);
        let info = input.snap.info;
        let headers = ends.iter().map(|e| format!("L{}", e.layer + 1)).collect();
        let policy = input.shown_policy();
        let rows = layer_end_states(ends, agent)
            .into_iter()
            .map(|s| {
                let history: Vec<ActionMask> =
                    ends.iter().map(|e| e.policies.get(agent).map_or(0, |p| p.masks[s])).collect();
                let cells: Vec<EndCell> = history
                    .iter()
                    .enumerate()
                    .map(|(j, &mask)| EndCell {
                        action: info.mask_label(mask),
                        changed: j > 0 && history[j - 1] != 0 && history[j - 1] != mask,
                        reverted: reverted(&history[..j], mask),
                    })
                    .collect();
                let state = s as u16;
                EndRow {
                    state,
                    label: clean(&input.lab.state_label(StateId(state))),
                    selected: input.rows.selected == Some(state),
                    named: input.rows.named.contains(&state),
                    spotlit: input.rows.spotlight.contains(&state),
                    cells,
                }
            })
            .filter(|row| {
                let from_ltm = policy.and_then(|p| p.origin(StateId(row.state))) == Some(PairOrigin::LongTerm);
                let changed = row.cells.iter().any(|c| c.changed);
                let reverted = row.cells.iter().any(|c| c.reverted);
                input.rows.keeps(row.state, &row.label, changed, reverted, from_ltm)
            })
            .collect();
        Self { frame, headers, rows }
    }

    pub fn lines(&self) -> usize {
        self.rows.len()
    }
}

impl Widget for &LayerEndsPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.frame.theme;
        let inner = self.frame.draw("Δ ↺", area, buf);
        if self.headers.is_empty() {
            Paragraph::new(Line::styled("no layer has ended yet", theme.dim())).render(inner, buf);
            return;
        }
        let width = inner.width as usize;
        // Every layer end keeps a column: narrower ones when there are many.
        let cell = (width.saturating_sub(LABEL) / self.headers.len()).clamp(3, CELL);
        let label_width = width.saturating_sub(self.headers.len() * cell);
        let head: String = self.headers.iter().map(|h| fit(&format!(" {h}"), cell)).collect();
        let mut lines = vec![Line::styled(format!("{}{head}", fit("state", label_width)), theme.dim())];
        let rows = self
            .rows
            .iter()
            .map(|row| {
                let mark = if row.named {
                    "!"
                } else if row.spotlit {
                    "»"
                } else {
                    ""
                };
                let label = format!("{mark}{}", row.label);
                let style = if row.selected {
                    theme.selected()
                } else if row.spotlit {
                    theme.title(true)
                } else {
                    Style::new()
                };
                let mut spans = vec![Span::styled(fit_state(&label, row.state, label_width), style)];
                for c in &row.cells {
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
        lines.extend(visible(rows, self.frame.scroll, inner.height.saturating_sub(1), theme));
        Paragraph::new(lines).render(inner, buf);
    }
}
