//! The Working memory panel: every known state of the selected agent's policy in words, with
//! its action (EA) or its Q-row with the greedy actions starred, and the marks of each pair.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::{PanelFrame, PanelInput, fit, fit_state, origin_char, visible};
use crate::learners::marks;
use crate::memory::ActionMask;
use crate::memory::TableKind;
use crate::metrics::reverted;
use crate::text::clean;
use crate::ui::theme::Theme;

/// Width of one Q-value column.
const VALUE_WIDTH: usize = 6;
/// The marks column: five marks, the origin and the inspected event's mark (`!`).
const MARKS_WIDTH: usize = 7;

#[derive(Clone, Debug, PartialEq)]
pub struct WorkingPanel {
    pub frame: PanelFrame,
    pub agent_name: String,
    /// Q-learning: the short action names heading the value columns.
    pub(crate) q_actions: Option<Vec<String>>,
    pub pairs: Vec<PairRow>,
    /// The policy shown is the offspring of the running EA episode, not the parent.
    pub offspring: bool,
    /// The filter or search in force, in words (empty: every row).
    pub(crate) filter: String,
    /// The selected row in full: its state in words, id, action and origin.
    pub(crate) detail: Option<String>,
}

/// One known state of the selected agent's working memory.
#[derive(Clone, Debug, PartialEq)]
pub struct PairRow {
    pub state: u16,
    pub label: String,
    /// The action (EA) or the greedy actions (Q-learning), by short name.
    pub action: String,
    /// Q-learning: the row of values; the greedy ones are in `greedy`.
    pub(crate) values: Option<Vec<f64>>,
    pub(crate) greedy: ActionMask,
    /// Differs from the pair at the start of the layer.
    pub(crate) changed: bool,
    /// Back to an earlier layer end's pair after a later layer end had lost it
    /// ([`crate::metrics::reverted`]).
    pub(crate) reverted: bool,
    /// Mutated (or redrawn) in the running episode.
    pub(crate) mutated: bool,
    /// Differs from the other run's pair (`--memory both`).
    pub(crate) differs: bool,
    pub(crate) origin: char,
    /// The selected agent's latest state.
    pub(crate) current: bool,
    /// Named by the inspected event.
    pub named: bool,
    /// Named by the lesson's step.
    pub spotlit: bool,
    pub selected: bool,
}

impl WorkingPanel {
    pub(crate) fn build(input: &PanelInput<'_>, frame: PanelFrame) -> Self {
        let snap = &input.snap;
        let info = snap.info;
        let agent = input.agent;
        let labels = &info.action_labels;
        let q = snap.setup.rule().table_kind() != TableKind::Actions;
        let history = |s: usize| -> Vec<ActionMask> {
            snap.layer_ends
                .iter()
                .map(|e| e.policies.get(agent).and_then(|p| p.masks.get(s)).copied().unwrap_or(0))
                .collect()
        };
        let current_state = snap.world.shape(None).agents.get(agent).and_then(|a| a.last_state);
        let mut pairs = Vec::new();
        if let Some(policy) = input.shown_policy() {
            for s in policy.known_states() {
                let mask = policy.pair_mask(s);
                let past = history(s.index());
                let start = past.last().copied().unwrap_or(0);
                let m = snap.marks.get(agent).and_then(|m| m.get(s.index())).copied().unwrap_or(0);
                let row = PairRow {
                    state: s.0,
                    label: clean(&input.lab.state_label(s)),
                    action: info.mask_label(mask),
                    values: q.then(|| policy.values(s).to_vec()),
                    greedy: mask,
                    changed: start != 0 && start != mask,
                    reverted: reverted(&past, mask),
                    mutated: m & (marks::MUTATED | marks::FROM_LTM) != 0,
                    differs: false,
                    origin: origin_char(policy.origin(s)),
                    current: current_state == Some(s),
                    named: input.rows.named.contains(&s.0),
                    spotlit: input.rows.spotlight.contains(&s.0),
                    selected: input.rows.selected == Some(s.0),
                };
                if input.rows.keeps(row.state, &row.label, row.changed, row.reverted, row.origin == 'L') {
                    pairs.push(row);
                }
            }
        }
        let detail = pairs
            .iter()
            .find(|p| p.selected)
            .map(|p| format!("▸ #{} {}: {} (origin {})", p.state, p.label, p.action, p.origin));
        let mut filter = input.rows.filter.label().to_string();
        if let Some(words) = &input.rows.search {
            filter = if filter.is_empty() { format!("/{words}") } else { format!("{filter} /{words}") };
        }
        Self {
            frame,
            agent_name: clean(info.agent_names.get(agent).map_or("", String::as_str)),
            q_actions: q.then(|| labels.iter().map(|l| l.to_string()).collect()),
            pairs,
            offspring: snap.candidate.is_some(),
            filter,
            detail,
        }
    }

    pub(crate) fn lines(&self) -> usize {
        self.pairs.len()
    }
}

/// The selected row stands out (its detail line names it too, without colour).
fn row_style(p: &PairRow, theme: Theme) -> Style {
    if p.selected {
        theme.selected()
    } else if p.spotlit {
        theme.title(true)
    } else {
        Style::new()
    }
}

/// The marks of a pair, one symbol each so that no meaning rests on colour.
fn marks_of(p: &PairRow, theme: Theme) -> Vec<Span<'static>> {
    let one = |on: bool, symbol: &'static str, style| Span::styled(if on { symbol } else { " " }, style);
    vec![
        one(p.current, "▶", theme.agent()),
        one(p.changed, "Δ", theme.changed()),
        one(p.reverted, "↺", theme.reverted()),
        one(p.mutated, "*", theme.changed()),
        one(p.differs, "≠", theme.warning()),
        Span::styled(p.origin.to_string(), if p.origin == 'L' { theme.long_term() } else { theme.dim() }),
        if p.named { one(true, "!", theme.warning()) } else { one(p.spotlit, "»", theme.title(true)) },
    ]
}

impl Widget for &WorkingPanel {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.frame.theme;
        let whose = if self.offspring { " · offspring" } else { "" };
        let shown = if self.filter.is_empty() { String::new() } else { format!(" · {}", self.filter) };
        let (name, n) = (&self.agent_name, self.pairs.len());
        let notes = [
            format!("{name}{whose} · {n} pairs{shown}"),
            format!("{name}{whose} · {n}{shown}"),
            format!("{name}{whose}{shown}"),
            format!("{name}{shown}"),
        ];
        let note = self.frame.fitting_note(&notes, area.width);
        let inner = self.frame.draw(note, area, buf);
        let width = inner.width as usize;
        let mut lines = Vec::new();
        let show_values = self.q_actions.as_ref().filter(|a| width >= MARKS_WIDTH + 14 + a.len() * VALUE_WIDTH);
        if let Some(actions) = show_values {
            let label_width = width - MARKS_WIDTH - actions.len() * VALUE_WIDTH;
            let head: String =
                actions.iter().map(|a| format!("{:>w$}", fit(a, VALUE_WIDTH - 1), w = VALUE_WIDTH)).collect();
            lines.push(Line::styled(
                format!("{}{}{head}", " ".repeat(MARKS_WIDTH), fit("state", label_width)),
                theme.dim(),
            ));
        }
        if self.pairs.is_empty() {
            let why = if self.filter.is_empty() {
                "no state met yet".to_string()
            } else {
                format!("no row is {}", self.filter)
            };
            lines.push(Line::styled(why, theme.dim()));
        }
        for p in &self.pairs {
            let mut spans = marks_of(p, theme);
            match (show_values, &p.values) {
                (Some(actions), Some(values)) => {
                    let label_width = width - MARKS_WIDTH - actions.len() * VALUE_WIDTH;
                    spans.push(Span::styled(fit_state(&p.label, p.state, label_width), row_style(p, theme)));
                    for (a, v) in values.iter().enumerate() {
                        let greedy = p.greedy & (1 << a) != 0;
                        let text =
                            format!("{:>w$}", format!("{v:.2}{}", if greedy { "*" } else { " " }), w = VALUE_WIDTH);
                        spans.push(Span::styled(text, if greedy { theme.agent() } else { theme.dim() }));
                    }
                }
                _ => {
                    // A space, then the longest label (8) with a tie count (`+6`).
                    let action_width = 11.min(width.saturating_sub(MARKS_WIDTH));
                    let label_width = width.saturating_sub(MARKS_WIDTH + action_width);
                    spans.push(Span::styled(fit_state(&p.label, p.state, label_width), row_style(p, theme)));
                    let style = if p.reverted {
                        theme.reverted()
                    } else if p.changed {
                        theme.changed()
                    } else {
                        Style::new()
                    };
                    spans.push(Span::styled(fit(&format!(" {}", p.action), action_width), style));
                }
            }
            lines.push(Line::from(spans));
        }
        // The header stays; the rows scroll; the selected row's detail takes the last line.
        let keep = usize::from(show_values.is_some());
        let detail = u16::from(self.detail.is_some());
        let rows = lines.split_off(keep);
        lines.extend(visible(rows, self.frame.scroll, inner.height.saturating_sub(keep as u16 + detail), theme));
        Paragraph::new(lines).render(inner, buf);
        if let Some(text) = &self.detail
            && inner.height > 0
        {
            let last = Rect { y: inner.y + inner.height - 1, height: 1, ..inner };
            Paragraph::new(Line::styled(fit(text, width), theme.selected())).render(last, buf);
        }
    }
}
