//! The Long-term memory panel: per state of the selected agent, its stored pairs
//! (`action@layer`, in storing order).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, fit, fit_state, visible};
use crate::scenario::MemoryKind;
use crate::text::clean;

#[derive(Clone, Debug, PartialEq)]
pub struct LongTermPanel {
    pub frame: PanelFrame,
    pub(crate) memory: MemoryKind,
    pub(crate) agent_name: String,
    pub rows: Vec<LtmRow>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LtmRow {
    pub label: String,
    /// The state's number, for a label cut to fit (`…#17`).
    pub(crate) state: u16,
    /// `action@layer` per stored entry, in storing order.
    pub(crate) entries: Vec<String>,
}

impl LongTermPanel {
    pub(crate) fn build(input: &PanelInput<'_>, frame: PanelFrame) -> Self {
        let snap = &input.snap;
        let labels = &snap.info.action_labels;
        let rows = snap
            .ltm
            .get(input.agent)
            .map(|memory| {
                memory
                    .states()
                    .filter(|s| {
                        // The search and the inspected event's rows apply here too.
                        let choice = &input.rows;
                        let named = choice.filter != crate::ui::app::RowFilter::Named || choice.named.contains(&s.0);
                        named && choice.keeps(s.0, &clean(&input.lab.state_label(*s)), true, true, true)
                    })
                    .map(|s| LtmRow {
                        label: clean(&input.lab.state_label(s)),
                        state: s.0,
                        entries: memory
                            .entries(s)
                            .iter()
                            .map(|e| {
                                format!("{}@L{}", labels.get(e.action.index()).copied().unwrap_or("?"), e.layer + 1)
                            })
                            .collect(),
                    })
                    .collect()
            })
            .unwrap_or_default();
        Self {
            frame,
            memory: snap.setup.memory(),
            agent_name: clean(snap.info.agent_names.get(input.agent).map_or("", String::as_str)),
            rows,
        }
    }

    /// The content's lines at `width`: two a state, the state and then its entries, each cut
    /// with a mark (`…#17`, `…`) where it is wider.
    fn content(&self, width: usize) -> Vec<Line<'static>> {
        let theme = self.frame.theme;
        let cut = |text: &str| if text.chars().count() <= width { text.to_string() } else { fit(text, width) };
        if self.memory == MemoryKind::Ll {
            return vec![Line::styled(cut("none: LL keeps no long-term memory"), theme.dim())];
        }
        if self.rows.is_empty() {
            return vec![Line::styled(cut("empty until a layer ends"), theme.dim())];
        }
        self.rows
            .iter()
            .flat_map(|r| {
                let entries = r.entries.join(" ");
                let label = if r.label.chars().count() <= width {
                    r.label.clone()
                } else {
                    fit_state(&r.label, r.state, width)
                };
                let entries =
                    if entries.chars().count() + 2 <= width { entries } else { fit(&entries, width.saturating_sub(2)) };
                [Line::raw(label), Line::from(vec![Span::raw("  "), Span::styled(entries, theme.long_term())])]
            })
            .collect()
    }

    pub(crate) fn lines(&self) -> usize {
        if self.rows.is_empty() { 0 } else { self.content(usize::MAX).len() }
    }
}

impl Widget for &LongTermPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let total: usize = self.rows.iter().map(|r| r.entries.len()).sum();
        let note =
            if self.memory == MemoryKind::Cll { format!("{} · {total}", self.agent_name) } else { String::new() };
        let inner = self.frame.draw(&note, area, buf);
        let lines = visible(self.content(usize::from(inner.width)), self.frame.scroll, inner.height, self.frame.theme);
        Paragraph::new(lines).render(inner, buf);
    }
}
