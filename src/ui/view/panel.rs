//! What every panel shares: the engine state a panel is built from, its frame (title, focus,
//! scroll, theme) and the small text helpers of drawing.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, BorderType, Borders, Widget};

use crate::engine::Snapshot;
use crate::lab::Lab;
use crate::memory::{PairOrigin, WorkingMemory};
use crate::metrics::ForgettingEvent;
use crate::ui::app::RowFilter;
use crate::ui::layout::Panel;
use crate::ui::theme::Theme;

/// The state one side's panels are built from.
#[derive(Clone)]
pub(crate) struct PanelInput<'a> {
    pub(crate) lab: &'a Lab,
    pub(crate) snap: Snapshot<'a>,
    /// The selected agent, within the run's agents.
    pub(crate) agent: usize,
    pub(crate) events: &'a [ForgettingEvent],
    /// Which memory rows to show, and which is selected.
    pub(crate) rows: RowChoice,
}

/// Which rows the memory panels show: the filter, the search words, the selected state and the
/// states the inspected event names (of the selected agent).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RowChoice {
    pub filter: RowFilter,
    pub search: Option<String>,
    pub selected: Option<u16>,
    pub named: Vec<u16>,
    /// The states a lesson's step names (`rows`), marked `»`.
    pub spotlight: Vec<u16>,
}

impl RowChoice {
    /// Whether a row passes the search (case apart) and the filter, given what it is.
    pub(crate) fn keeps(&self, state: u16, label: &str, changed: bool, reverted: bool, from_ltm: bool) -> bool {
        let found = self.search.as_ref().is_none_or(|w| label.to_lowercase().contains(&w.to_lowercase()));
        found
            && match self.filter {
                RowFilter::All => true,
                RowFilter::Changed => changed,
                RowFilter::Reverted => reverted,
                RowFilter::FromLtm => from_ltm,
                RowFilter::Named => self.named.contains(&state),
            }
    }
}

impl<'a> PanelInput<'a> {
    pub(crate) fn new(lab: &'a Lab, agent: usize, events: &'a [ForgettingEvent], rows: RowChoice) -> Self {
        let snap = lab.snapshot();
        let agent = agent.min(snap.info.agents().saturating_sub(1));
        Self { lab, snap, agent, events, rows }
    }

    /// The policy the selected agent is playing: the offspring during an EA episode, else the
    /// parent.
    pub(crate) fn shown_policy(&self) -> Option<&'a WorkingMemory> {
        self.snap.candidate.and_then(|c| c.get(self.agent)).or_else(|| self.snap.policies.get(self.agent))
    }
}

/// How a panel is framed: its title, whether it has the focus, where it is scrolled to, and the
/// theme it is drawn in.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PanelFrame {
    pub title: String,
    pub scroll: usize,
    pub theme: Theme,
    /// Has the focus: `●` before its title.
    pub focused: bool,
    /// The panel a lesson's step names (`focus`): a thick border and `◆` in its title.
    pub spotlight: bool,
    /// Keys are named where they help (not in a printed handout).
    pub(crate) hints: bool,
}

impl PanelFrame {
    /// The frame of `panel`; `tag` names the side when two are shown.
    pub(crate) fn new(panel: Panel, tag: &str, focused: bool, scroll: usize, theme: Theme) -> Self {
        let title = if tag.is_empty() { panel.title().to_string() } else { format!("{} · {tag}", panel.title()) };
        Self { title, focused, scroll, theme, spotlight: false, hints: true }
    }

    /// The same frame without key hints (`off`), for print.
    pub(crate) fn without_hints(mut self, off: bool) -> Self {
        self.hints = !off;
        self
    }

    /// The same frame, marked as the one a lesson's step names.
    pub fn spotlit(mut self, on: bool) -> Self {
        self.spotlight = on;
        self
    }

    /// Draws the panel's bordered block, with an extra note in its title, and returns the area
    /// inside it.
    pub(crate) fn draw(&self, note: &str, area: Rect, buf: &mut Buffer) -> Rect {
        let block = self.block(note, usize::from(area.width.saturating_sub(2)));
        let inner = block.inner(area);
        block.render(area, buf);
        inner
    }

    /// The first of `notes` (longest first) that fits the title of a panel `width` wide, else
    /// the last: a title keeps its words whole where a shorter form says the same.
    pub(crate) fn fitting_note<'n>(&self, notes: &'n [String], width: u16) -> &'n str {
        let name =
            self.title.chars().count() + 2 + if self.focused { 2 } else { 0 } + if self.spotlight { 2 } else { 0 };
        let room = usize::from(width).saturating_sub(name + 3);
        notes.iter().find(|n| n.chars().count() < room).or(notes.last()).map_or("", String::as_str)
    }

    /// The block, its title within `room` characters: a cut title ends in `…`, the note cut
    /// before the name.
    fn block<'a>(&self, note: &str, room: usize) -> Block<'a> {
        let theme = self.theme;
        let lit = self.focused || self.spotlight;
        // The focus is marked by a symbol too, so that it shows without colour.
        let focus = if self.focused { "● " } else { "" };
        let spot = if self.spotlight { "◆ " } else { "" };
        let mut name = format!(" {focus}{spot}{} ", self.title);
        let mut note = if note.is_empty() { String::new() } else { format!("{note} ") };
        let named = name.chars().count();
        // Cut, a word's end kept next to the `…` rather than a space.
        let cut = |text: &str, room: usize| {
            let kept: String = text.chars().take(room.saturating_sub(1)).collect();
            format!("{}…", kept.trim_end())
        };
        let noted = note.chars().count();
        if named + noted == room + 1 {
            // Only the closing space is too many.
            if note.is_empty() {
                name.pop()
            } else {
                note.pop()
            };
        } else if named > room + 1 {
            name = cut(&name, room);
            note.clear();
        } else if named + noted > room {
            name = name.trim_end().to_string();
            let left = room.saturating_sub(name.chars().count() + 1);
            if left >= 2 {
                note = format!(" {}", cut(&note, left));
            } else {
                // No room for a word of the note: the name, whole, says that the title goes
                // on where one more character fits (the name matters more than the mark).
                if name.chars().count() < room {
                    name.push('…');
                }
                note.clear();
            }
        }
        let mut title = vec![Span::styled(name, theme.title(lit))];
        if !note.is_empty() {
            title.push(Span::styled(note, theme.dim()));
        }
        let kind = if self.spotlight { BorderType::Thick } else { BorderType::Plain };
        Block::new().borders(Borders::ALL).border_type(kind).border_style(theme.border(lit)).title(Line::from(title))
    }
}

/// Lines `scroll..` that fit in `height`, with a `↓ n more` last line when some are cut.
pub(crate) fn visible<'a>(mut lines: Vec<Line<'a>>, scroll: usize, height: u16, theme: Theme) -> Vec<Line<'a>> {
    let height = height as usize;
    let start = scroll.min(lines.len().saturating_sub(1));
    lines.drain(..start);
    if lines.len() > height && height > 0 {
        let more = lines.len() - (height - 1);
        lines.truncate(height - 1);
        lines.push(Line::styled(format!("↓ {more} more"), theme.dim()));
    }
    lines
}

/// `text` padded or cut to `width` characters; a cut ends in `…`, so a shortened label never
/// reads as another one.
pub(crate) fn fit(text: &str, width: usize) -> String {
    let len = text.chars().count();
    if len <= width {
        let mut out = text.to_string();
        out.extend(std::iter::repeat_n(' ', width - len));
        return out;
    }
    match width {
        0 => String::new(),
        _ => text.chars().take(width - 1).chain(['…']).collect(),
    }
}

/// A state's label fitted to `width`; a cut one ends in `…#id`, so two cut rows never read
/// alike.
pub(crate) fn fit_state(label: &str, state: u16, width: usize) -> String {
    if label.chars().count() <= width {
        return fit(label, width);
    }
    let id = format!("…#{state}");
    let keep = width.saturating_sub(id.chars().count());
    // Too narrow for words and the id: the id alone tells the rows apart.
    if keep < 3 {
        return fit(&format!("#{state}"), width);
    }
    label.chars().take(keep).chain(id.chars()).collect()
}

/// The origin letter of a pair.
pub(crate) fn origin_char(origin: Option<PairOrigin>) -> char {
    match origin {
        Some(PairOrigin::Random) => 'r',
        Some(PairOrigin::Mutation) => 'm',
        Some(PairOrigin::LongTerm) => 'L',
        Some(PairOrigin::Given) => 'g',
        None => ' ',
    }
}
