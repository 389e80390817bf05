//! What is drawn over or below the panels: the episode prompt and a lesson's narration
//! pane (the help is in [`super::help`]).

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders, Clear, Padding, Paragraph, Widget, Wrap};

use crate::text::clean;
use crate::ui::app::{App, PromptKind};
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
    /// Lines scrolled past (Enter shows the rest of a narration longer than its pane).
    pub(crate) scroll: usize,
}

/// The narration of the lesson `app` follows, as its pane shows it (none outside a lesson and
/// in a printed handout, which prints the narration itself).
pub(crate) fn narration(app: &App, theme: Theme) -> Option<Narration> {
    let run = app.lesson_run().filter(|_| !app.handout())?;
    let step = run.shown.and_then(|i| run.lesson.steps.get(i));
    let question = step.and_then(|s| s.question()).map(clean);
    let mut text = if run.asking { String::new() } else { step.map_or(String::new(), |s| clean(&s.say)) };
    // A claim that does not hold is said plainly, never hidden (once the answer is shown).
    for failed in run.verdicts.iter().filter(|v| !v.holds && !run.asking) {
        let measured = failed.values();
        text.push_str(&format!("\n✗ Claim fails here: {} (measured {measured})", clean(&failed.claim)));
    }
    // An answer the screen shows before its question is asked is said plainly too.
    for seen in run.unseen.iter().filter(|v| v.holds && v.on_screen && run.asking) {
        text.push_str(&format!("\n✗ The screen shows the answer already: {} holds", clean(&seen.claim)));
    }
    let hint = if app.goal().is_some() {
        "running to the next step…".to_string()
    } else if app.has_overlay() {
        "Esc closes the inspector, then Enter: next step".to_string()
    } else if run.asking {
        "Enter: run on to the answer · predict it first".to_string()
    } else if app.lesson_done() {
        "the lesson is over · q quits".to_string()
    } else {
        "Enter: next step · the usual keys still work".to_string()
    };
    Some(Narration {
        theme,
        title: clean(&run.lesson.title),
        step: run.shown.map_or(0, |i| i + 1),
        steps: run.lesson.steps.len(),
        question,
        asking: run.asking,
        present: app.present(),
        text,
        hint,
        scroll: run.narration_scroll,
    })
}

/// How far Enter scrolls the narration on `app`'s screen now (a pane's worth less a line);
/// none when the rest fits or no pane is drawn.
pub(crate) fn narration_rest(app: &App) -> Option<usize> {
    let (w, h) = app.size();
    let pane = crate::ui::layout::areas(Rect::new(0, 0, w, h), &app.shape()).narration?;
    let narration = narration(app, Theme { color: false })?;
    let (text, _) = narration.parts(pane);
    let hidden = narration.rows(text.width).saturating_sub(narration.scroll + usize::from(text.height));
    // A pane's worth less a line, so that the line last seen stays in sight.
    (hidden > 0).then_some(usize::from(text.height).saturating_sub(1).max(1))
}

impl Narration {
    /// The pane's title: the step counter first, so that a narrow screen cuts the lesson's
    /// title (marked …), never the counter.
    fn title_within(&self, width: u16) -> String {
        let counter = format!(" Narration · step {}/{} · ", self.step, self.steps);
        let room = usize::from(width).saturating_sub(counter.chars().count() + 3);
        let title = if self.title.chars().count() <= room {
            self.title.clone()
        } else {
            let cut: String = self.title.chars().take(room.saturating_sub(1)).collect();
            format!("{}…", cut.trim_end())
        };
        format!("{counter}{title} ")
    }

    /// The text's area and the hint's line inside `area`.
    fn parts(&self, area: Rect) -> (Rect, Rect) {
        let inner = Block::new().borders(Borders::ALL).inner(area);
        let [text, hint] = Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
        (text, hint)
    }

    fn margin(&self) -> Padding {
        if self.present { Padding::new(2, 2, 1, 0) } else { Padding::ZERO }
    }

    fn paragraph(&self) -> Paragraph<'_> {
        let body = if self.present { Style::new().add_modifier(Modifier::BOLD) } else { Style::new() };
        let mut lines: Vec<Line<'_>> = Vec::new();
        if let Some(question) = &self.question {
            lines.push(Line::styled(format!("? {question}"), self.theme.title(true)));
            // A presenter's screen has room for a line between the question and its answer.
            if !self.asking && self.present {
                lines.push(Line::raw(""));
            }
        }
        lines.extend(self.text.lines().map(|l| Line::styled(l, body)));
        Paragraph::new(lines).block(Block::new().padding(self.margin())).wrap(Wrap { trim: true })
    }

    /// Rows the whole narration takes at `width`, its margin included.
    fn rows(&self, width: u16) -> usize {
        let tall = Rect::new(0, 0, width, 400);
        let mut buf = Buffer::empty(tall);
        self.paragraph().render(tall, &mut buf);
        (0..tall.height)
            .rev()
            .find(|&y| (0..width).any(|x| buf.cell((x, y)).is_some_and(|c| c.symbol() != " ")))
            .map_or(0, |y| usize::from(y) + 1)
    }
}

impl Widget for &Narration {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::new()
            .borders(Borders::ALL)
            .border_style(self.theme.border(true))
            .title(self.title_within(area.width));
        let (text, hint) = self.parts(area);
        block.render(area, buf);
        let scroll = u16::try_from(self.scroll).unwrap_or(u16::MAX);
        self.paragraph().scroll((scroll, 0)).render(text, buf);
        // What is below the pane is marked, and Enter shows it before moving on.
        let more = self.rows(text.width).saturating_sub(self.scroll + usize::from(text.height));
        let lines = if more == 1 { "line" } else { "lines" };
        let hint_text = if more > 0 && self.hint.starts_with("Esc") {
            // Enter acts on the inspector while it is open.
            format!("▼ {more} more {lines} · Esc closes the inspector, then Enter: the rest")
        } else if more > 0 && !self.hint.starts_with("running") {
            format!("▼ {more} more {lines} · Enter: the rest")
        } else {
            self.hint.clone()
        };
        Paragraph::new(Line::styled(hint_text, self.theme.dim())).render(hint, buf);
    }
}
