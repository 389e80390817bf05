//! The Agents panel: per agent its condition, fuel, decoded state, last action and reward.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, fit, visible};
use crate::domains::AgentReward;
use crate::text::clean;

#[derive(Clone, Debug, PartialEq)]
pub struct AgentsPanel {
    pub frame: PanelFrame,
    pub rows: Vec<AgentRow>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AgentRow {
    pub name: String,
    pub selected: bool,
    /// e.g. `air`, `gnd`, `out`; empty for none.
    pub(crate) condition: String,
    pub(crate) fuel: Option<f64>,
    pub state: String,
    pub(crate) action: String,
    pub(crate) reward: Option<f64>,
}

impl AgentsPanel {
    pub(crate) fn build(input: &PanelInput<'_>, frame: PanelFrame) -> Self {
        Self { frame, rows: rows(input) }
    }

    pub(crate) fn lines(&self) -> usize {
        self.rows.len()
    }
}

fn rows(input: &PanelInput<'_>) -> Vec<AgentRow> {
    let (snap, selected) = (&input.snap, input.agent);
    let names = &snap.info.agent_names;
    snap.world
        .shape(None)
        .agents
        .into_iter()
        .enumerate()
        .map(|(k, a)| AgentRow {
            name: clean(names.get(k).map_or("?", String::as_str)),
            selected: k == selected,
            condition: a.condition,
            fuel: a.fuel,
            state: clean(&a.state),
            action: a.action,
            reward: match a.reward {
                AgentReward::Step(reward) => reward,
                AgentReward::LastEpisode => snap.last.map(|o| o.score),
            },
        })
        .collect()
}

impl Widget for &AgentsPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.frame.theme;
        let inner = self.frame.draw("", area, buf);
        let width = inner.width as usize;
        let lines = self
            .rows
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
        Paragraph::new(visible(lines, self.frame.scroll, inner.height, theme)).render(inner, buf);
    }
}
