//! What is drawn over or below the panels: the help (generated from the keymap), the episode
//! prompt, and a walkthrough's narration pane.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Padding, Paragraph, Widget, Wrap};

use crate::ui::app::PromptKind;
use crate::ui::keymap::BINDINGS;
use crate::ui::theme::Theme;

fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let [row] = Layout::vertical([Constraint::Length(height.min(area.height))]).flex(Flex::Center).areas(area);
    let [cell] = Layout::horizontal([Constraint::Length(width.min(area.width))]).flex(Flex::Center).areas(row);
    cell
}

/// What every mark and short word on screen means.
pub const LEGEND: [&str; 8] = [
    " Marks: ▶ current state  Δ changed this layer  ↺ reverted  * mutated",
    " ▸ selected ! event's ≠ other run · Origin: r random m mutation L LTM g given",
    " unvisit/depot: closest unvisited cell/depot; +6: 6 more tie; …#17: state 17",
    " low, >90%: fuel; depot: at one; buf≥5: 5+ cells buffered; air/gnd/out",
    " World: A airborne a grounded ✗ out + target ▣ depot ▓░· seen all/some/none",
    " LO*TZ: L/T prefix/suffix ^ mutated ? tie offspr. offspring ▀ event",
    " Scores: 0.81~ scored by Q-learning's exploring episode (World: episode)",
    " Events: ep k from 0, shown at ep k+1 t 0 (after it), found 5 episodes in",
];

/// The help overlay: every binding, then the legend of marks.
#[derive(Clone, Debug, PartialEq)]
pub struct Help {
    pub theme: Theme,
    /// (keys, what they do), in the keymap's order.
    pub bindings: Vec<(String, String)>,
}

impl Help {
    pub fn new(theme: Theme) -> Self {
        Self { theme, bindings: BINDINGS.iter().map(|b| (b.label.to_string(), b.help.to_string())).collect() }
    }
}

impl Widget for &Help {
    /// Drawn centred in `area` (the whole screen).
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (theme, bindings) = (self.theme, &self.bindings);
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
        for legend in LEGEND {
            lines.push(Line::styled(legend, theme.dim()));
        }
        let width = lines.iter().map(|l| l.width() as u16).max().unwrap_or(20) + 2;
        let rect = centered(area, width, lines.len() as u16 + 2);
        let block =
            Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(" Help · ? or Esc closes ");
        Clear.render(rect, buf);
        Paragraph::new(lines).block(block).render(rect, buf);
    }
}

/// The open prompt: an episode to jump to, or words to search the memory rows for.
#[derive(Clone, Debug, PartialEq)]
pub struct Prompt {
    pub theme: Theme,
    pub kind: PromptKind,
    pub text: String,
}

impl Widget for &Prompt {
    /// Drawn centred in `area` (the whole screen).
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (title, enter) = match self.kind {
            PromptKind::Episode => (" Jump to episode ", "Enter jumps"),
            PromptKind::Search => (" Search memory rows ", "Enter filters"),
            PromptKind::Step => (" Go to step ", "Enter goes"),
        };
        let rect = centered(area, 44, 3);
        let block = Block::new().borders(Borders::ALL).border_style(self.theme.border(true)).title(title);
        Clear.render(rect, buf);
        let text = format!(" {}▏ {enter}, Esc cancels", crate::text::clean(&self.text));
        Paragraph::new(text).block(block).render(rect, buf);
    }
}

/// The walkthrough's narration pane.
#[derive(Clone, Debug, PartialEq)]
pub struct Narration {
    pub theme: Theme,
    pub title: String,
    /// 1-based step on screen (0 before the first).
    pub step: usize,
    pub steps: usize,
    /// The step's question (`ask`), shown above its answer.
    pub question: Option<String>,
    /// The question is on screen and its answer not yet.
    pub asking: bool,
    /// The presenter layout: the text in bold, with a margin.
    pub present: bool,
    pub text: String,
    /// What Enter does now.
    pub hint: String,
}

impl Widget for &Narration {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let title = format!(" Narration · {} · step {}/{} ", self.title, self.step, self.steps);
        let block = Block::new().borders(Borders::ALL).border_style(self.theme.border(true)).title(title);
        let inner = block.inner(area);
        block.render(area, buf);
        let [text, hint] = Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
        let (body, margin) = if self.present {
            (Style::new().add_modifier(Modifier::BOLD), Padding::new(2, 2, 1, 0))
        } else {
            (Style::new(), Padding::ZERO)
        };
        let mut lines: Vec<Line<'_>> = Vec::new();
        if let Some(question) = &self.question {
            lines.push(Line::styled(format!("? {question}"), self.theme.title(true)));
            // A presenter's screen has room for a line between the question and its answer.
            if !self.asking && self.present {
                lines.push(Line::raw(""));
            }
        }
        lines.extend(self.text.lines().map(|l| Line::styled(l, body)));
        Paragraph::new(lines).block(Block::new().padding(margin)).wrap(Wrap { trim: true }).render(text, buf);
        Paragraph::new(Line::styled(self.hint.as_str(), self.theme.dim())).render(hint, buf);
    }
}
