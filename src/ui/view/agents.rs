//! The Agents panel: per agent its condition, fuel, decoded state, last action and reward.
//! A row spans two moments: the condition and fuel are the agent's now (after its last
//! action), the state is the one it decided that action in; the header says which is which.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, fit, fit_state, visible};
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
    /// The state's id: a cut label keeps it (`…#17`), so cut rows stay apart.
    pub(crate) state_id: Option<u16>,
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
            state_id: a.last_state.map(|s| s.0),
            action: a.action,
            reward: match a.reward {
                AgentReward::Step(reward) => reward,
                AgentReward::LastEpisode => snap.last.map(|o| o.score),
            },
        })
        .collect()
}

/// Width of the action column (the longest short name, `transmit`).
const ACTION_WIDTH: usize = 8;
/// Width of the reward column.
const REWARD_WIDTH: usize = 6;

/// One row's text cells: the condition and fuel (now), the state (before), the action taken in
/// it and its reward; `None` for a column the row has not.
struct Cells {
    head: String,
    condition: Option<String>,
    fuel: Option<String>,
    tail: String,
}

impl AgentRow {
    fn cells(&self) -> Cells {
        let reward = self.reward.map_or(String::new(), |r| format!("{r}"));
        Cells {
            head: format!("{}{} ", if self.selected { '▶' } else { ' ' }, self.name),
            condition: (!self.condition.is_empty()).then(|| format!("{:<3} ", self.condition)),
            fuel: self.fuel.map(|f| format!("{:<6}", format!("{f:.1}"))),
            tail: format!("→ {:<ACTION_WIDTH$} {reward:<REWARD_WIDTH$}", self.action),
        }
    }
}

impl AgentsPanel {
    /// The header over the rows, its columns where the rows have theirs: `now` over what holds
    /// after the last action, `before` over the state that action was decided in.
    fn header(&self, width: usize) -> Option<String> {
        let first = self.rows.first()?.cells();
        let mut head = " ".repeat(first.head.chars().count());
        if first.condition.is_some() {
            head.push_str("now ");
        }
        if first.fuel.is_some() {
            head.push_str("fuel  ");
        }
        let tail = format!("→ {:<ACTION_WIDTH$} {:<REWARD_WIDTH$}", "action", "reward");
        let state_width = width.saturating_sub(head.chars().count() + tail.chars().count() + 1);
        head.push_str(&fit("state before", state_width));
        head.push_str(&format!(" {tail}"));
        Some(head)
    }
}

impl Widget for &AgentsPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.frame.theme;
        let inner = self.frame.draw("", area, buf);
        let width = inner.width as usize;
        let mut lines: Vec<Line<'_>> = self.header(width).map(|h| Line::styled(h, theme.dim())).into_iter().collect();
        let keep = lines.len();
        for a in &self.rows {
            let cells = a.cells();
            let style = if a.selected { theme.selected() } else { theme.agent() };
            let mut spans = vec![Span::styled(cells.head, style)];
            spans.extend(cells.condition.map(Span::raw));
            spans.extend(cells.fuel.map(Span::raw));
            // A fixed-width tail, so the actions line up.
            let used: usize = spans.iter().map(|s| s.content.chars().count()).sum();
            let state_width = width.saturating_sub(used + cells.tail.chars().count() + 1);
            let state = match a.state_id {
                Some(id) => fit_state(&a.state, id, state_width),
                None => fit(&a.state, state_width),
            };
            spans.push(Span::styled(state, theme.dim()));
            spans.push(Span::raw(format!(" {}", cells.tail)));
            lines.push(Line::from(spans));
        }
        let rows = lines.split_off(keep);
        let height = usize::from(inner.height);
        if keep > 0 && height <= keep + 1 && rows.len() > height.saturating_sub(keep) {
            // Room for the header and one line only: that line would say `↓ N more` and show
            // no agent; an agent's row and the mark say more than the columns' names.
            lines.clear();
        }
        let keep = lines.len();
        lines.extend(visible(rows, self.frame.scroll, inner.height.saturating_sub(keep as u16), theme));
        Paragraph::new(lines).render(inner, buf);
    }
}
