//! What is drawn over or below the panels: the episode prompt and a lesson's narration
//! pane (the help is in [`super::help`]).

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders, Clear, Padding, Paragraph, Widget, Wrap};

use crate::ui::app::PromptKind;
use crate::ui::theme::Theme;

fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let [row] = Layout::vertical([Constraint::Length(height.min(area.height))]).flex(Flex::Center).areas(area);
    let [cell] = Layout::horizontal([Constraint::Length(width.min(area.width))]).flex(Flex::Center).areas(row);
    cell
}

/// The open prompt: an episode to jump to, or words to search the memory rows for.
#[derive(Clone, Debug, PartialEq)]
pub struct Prompt {
    pub theme: Theme,
    pub(crate) kind: PromptKind,
    pub text: String,
}

impl Widget for &Prompt {
    /// Drawn centred in `area` (the whole screen).
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (title, enter) = match self.kind {
            PromptKind::Episode => (" Jump to the start of episode ", "Enter jumps"),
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

/// The lesson's narration pane.
#[derive(Clone, Debug, PartialEq)]
pub struct Narration {
    pub theme: Theme,
    pub(crate) title: String,
    /// 1-based step on screen (0 before the first).
    pub(crate) step: usize,
    pub(crate) steps: usize,
    /// The step's question (`ask`), shown above its answer.
    pub(crate) question: Option<String>,
    /// The question is on screen and its answer not yet.
    pub(crate) asking: bool,
    /// The presenter layout: the text in bold, with a margin.
    pub(crate) present: bool,
    pub(crate) text: String,
    /// What Enter does now.
    pub(crate) hint: String,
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
