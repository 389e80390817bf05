//! The help overlay: every binding (generated from the keymap), the legend of the marks, and
//! the legend of the inspector's columns and causes. What does not fit the screen goes on a
//! further page; `?` turns the pages and closes the help after the last, the scroll keys
//! (j/k, arrows, PgUp/PgDn) turn them both ways.

use std::ops::Range;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use crate::ui::keymap::BINDINGS;
use crate::ui::theme::Theme;

/// What every mark and short word on screen means.
pub(crate) const LEGEND: [&str; 12] = [
    " Marks: ▶ current state  Δ changed this layer  ↺ reverted  * mutated",
    " ▸ selected ! event's ≠ other run · Origin: r random m mutation L LTM g given",
    " ● focused panel (Tab)  ◆ the step's panel  » the step's rows  ↓ 3 more: j/k",
    " unvisit/depot: closest unvisited cell/depot; +6: 6 more tie; …#17: state 17",
    " low, >90%: fuel; depot: at one; buf≥5: 5+ cells buffered; air/gnd/out",
    " Agents: now, fuel: after its last action; state before: where it chose it",
    " World: A airborne a grounded ✗ out + target ▣ depot ▓░· seen all/some/none",
    " World: 11/2500 seen: cells seen of all; 1:1×5: a mark is 1 column×5 rows",
    " LO*TZ: L/T prefix/suffix ^ mutated ? tie offspr. offspring ▀ event",
    " Scores: 0.81~ scored by Q-learning's exploring episode (World: episode)",
    " Speed (+ -): 1 step/f one time step a frame, 10 ep/f 10 episodes; full speed",
    " Episodes from 0 everywhere; an event is found 4 episodes after its onset",
];

/// What the inspector's columns, its history's and the causes of a change mean.
pub(crate) const INSPECTOR_LEGEND: [&str; 12] = [
    " Inspector (i): a row a pair changed from the reference to the moment shown",
    "  alone   the drop's score replayed with only this pair restored; ! in the",
    "          smallest set whose restoring ends the drop",
    "  agent   whose pair it is · state  the state's #id and its words",
    "  change  its action at the reference → at the moment (· none, +2 ties)",
    "  at ep   the episode after which it last changed (→L3: at L3's start)",
    "  cause   why it changed, below (– unknown)",
    "  visits  decisions in the state in the subtask's evaluation: ref/drop",
    " History (Enter): after ep, change, cause, then every subtask's score",
    " Causes: mutation the EA redrew it at random · ltm drawn from long-term mem.",
    "  q_update Q-updates moved its greedy action · first_visit state first met",
    "  averaging CLL's Q-averaging moved it · given the scenario's start policy",
];

/// Rows a help page has on a screen `screen_height` high (less the status bar and a border).
fn room(screen_height: u16) -> usize {
    usize::from(screen_height.saturating_sub(3)).max(1)
}

/// The bindings in one column when everything then fits one page, else in two.
fn columns(bindings: usize, room: usize) -> usize {
    if bindings + LEGEND.len() + INSPECTOR_LEGEND.len() <= room { 1 } else { 2 }
}

/// The help's sections (bindings, marks, inspector), in lines, for `columns` columns.
fn section_lengths(bindings: usize, columns: usize) -> [usize; 3] {
    [bindings.div_ceil(columns.max(1)), LEGEND.len(), INSPECTOR_LEGEND.len()]
}

/// The pages, as ranges of the sections' lines one after another: a section starts a new page
/// when it fits a page but not the rest of this one; a section longer than a page is split.
fn paginate(lengths: &[usize], room: usize) -> Vec<Range<usize>> {
    let room = room.max(1);
    let mut pages = Vec::new();
    let (mut start, mut used, mut at) = (0, 0, 0);
    for &n in lengths {
        if used > 0 && used + n > room && n <= room {
            pages.push(start..at);
            (start, used) = (at, 0);
        }
        let mut left = n;
        while left > 0 {
            if used == room {
                pages.push(start..at);
                (start, used) = (at, 0);
            }
            let take = left.min(room - used);
            (used, left, at) = (used + take, left - take, at + take);
        }
    }
    if at > start || pages.is_empty() {
        pages.push(start..at);
    }
    pages
}

/// How many pages the help has on a screen `screen_height` high.
pub(crate) fn pages(screen_height: u16) -> usize {
    let room = room(screen_height);
    paginate(&section_lengths(BINDINGS.len(), columns(BINDINGS.len(), room)), room).len()
}

/// The help overlay at one of its pages.
#[derive(Clone, Debug, PartialEq)]
pub struct Help {
    pub theme: Theme,
    /// (keys, what they do), in the keymap's order.
    pub bindings: Vec<(String, String)>,
    /// 0-based; past the last page, the last.
    pub page: usize,
}

impl Help {
    pub(crate) fn new(theme: Theme, page: usize) -> Self {
        Self { theme, bindings: BINDINGS.iter().map(|b| (b.label.to_string(), b.help.to_string())).collect(), page }
    }

    /// The bindings' lines, in `columns` columns side by side.
    fn binding_lines(&self, columns: usize) -> Vec<Line<'static>> {
        let (theme, bindings) = (self.theme, &self.bindings);
        let key_width = bindings.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0);
        let entry = |(keys, what): &(String, String)| {
            vec![Span::styled(format!(" {keys:<key_width$}  "), theme.agent()), Span::raw(what.clone())]
        };
        let rows = bindings.len().div_ceil(columns.max(1));
        let entry_width = bindings.iter().map(|b| entry(b).iter().map(|s| s.width()).sum::<usize>()).max().unwrap_or(0);
        (0..rows)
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
            .collect()
    }
}

fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let [row] = Layout::vertical([Constraint::Length(height.min(area.height))]).flex(Flex::Center).areas(area);
    let [cell] = Layout::horizontal([Constraint::Length(width.min(area.width))]).flex(Flex::Center).areas(row);
    cell
}

impl Widget for &Help {
    /// Drawn centred in `area` (the screen above the status bar).
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        // `area` is the screen less its status bar: `room` counts from the screen's height.
        let room = room(area.height.saturating_add(1));
        let columns = columns(self.bindings.len(), room);
        let mut all = self.binding_lines(columns);
        all.extend(LEGEND.iter().chain(&INSPECTOR_LEGEND).map(|l| Line::styled(*l, theme.dim())));
        let pages = paginate(&section_lengths(self.bindings.len(), columns), room);
        let width = all.iter().map(|l| l.width() as u16).max().unwrap_or(20) + 2;
        let page = self.page.min(pages.len().saturating_sub(1));
        let lines: Vec<Line<'_>> = pages.get(page).map_or_else(Vec::new, |r| all[r.clone()].to_vec());
        let more = page + 1 < pages.len();
        let title = if pages.len() > 1 {
            format!(" Help {}/{} · j/k PgUp/PgDn scroll · ? next · Esc closes ", page + 1, pages.len())
        } else {
            " Help · ? or Esc closes ".to_string()
        };
        let rect = centered(area, width, lines.len() as u16 + 2);
        let mut block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(title);
        if more {
            block = block.title_bottom(Line::styled(" ↓ more below: j, ↓ or PgDn ", theme.dim()));
        }
        Clear.render(rect, buf);
        Paragraph::new(lines).block(block).render(rect, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_start_a_page_when_they_fit_one_and_long_ones_are_split() {
        assert_eq!(paginate(&[17, 8, 12], 21), vec![0..17, 17..37]);
        assert_eq!(paginate(&[17, 8, 12], 45), vec![0..37]);
        assert_eq!(paginate(&[30, 8], 21), vec![0..21, 21..38]);
        assert_eq!(paginate(&[3], 1), vec![0..1, 1..2, 2..3]);
        assert_eq!(paginate(&[21, 30], 21), vec![0..21, 21..42, 42..51]);
    }

    #[test]
    fn the_legends_fit_80_columns() {
        for line in LEGEND.iter().chain(&INSPECTOR_LEGEND) {
            assert!(line.chars().count() <= 77, "{line:?} is {} long", line.chars().count());
        }
    }

    /// Every mark and short word the panels print has its entry: the marks of the pairs and
    /// frames, the origins, the speeds' units.
    #[test]
    fn every_mark_the_panels_print_is_in_the_legend() {
        use crate::memory::PairOrigin;
        use crate::ui::app::SPEEDS;
        let text = LEGEND.join("\n");
        let origins = [PairOrigin::Random, PairOrigin::Mutation, PairOrigin::LongTerm, PairOrigin::Given];
        for origin in origins {
            let mark = crate::ui::view::panel::origin_char(Some(origin));
            assert!(text.contains(&format!(" {mark} ")), "origin {mark}");
        }
        for speed in SPEEDS {
            let label = speed.label();
            let unit = label.trim_start_matches(|c: char| c.is_ascii_digit() || c == ' ').replace("steps/", "step/");
            assert!(text.contains(&unit), "speed {label}");
        }
        for mark in ["▶", "Δ", "↺", "*", "≠", "!", "▸", "●", "◆", "»", "↓", "…#", "+6", "~", "^", "?", "▀", "▣", "✗"]
        {
            assert!(text.contains(mark), "mark {mark}");
        }
        for word in ["step/f", "ep/f", "seen", "1:1×5", "unvisit", "buf≥5", "air", "gnd", "out", "state before", "now"]
        {
            assert!(text.contains(word), "word {word}");
        }
    }

    #[test]
    fn every_cause_and_inspector_column_is_in_the_legend() {
        use crate::named::Named;
        let text = INSPECTOR_LEGEND.join("\n");
        for cause in <crate::experiment::explain::Cause as Named>::ALL {
            assert!(text.contains(cause.name()), "{}", cause.name());
        }
        for column in ["alone", "agent", "state", "change", "at ep", "cause", "visits", "after ep"] {
            assert!(text.contains(column), "{column}");
        }
    }
}
