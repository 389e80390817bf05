//! The help overlay: every binding (generated from the keymap), the legend of the marks, and
//! the legend of the inspector's columns and causes. What does not fit the screen scrolls: j/k
//! and the arrows move a line, PgUp/PgDn a page, Home/End to either end, and `?` turns a page
//! and closes the help after the last; the title says which lines are shown and how to scroll.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use crate::ui::app::HelpExtent as Extent;
use crate::ui::keymap::BINDINGS;
use crate::ui::theme::Theme;

/// A mark or a short word the panels draw, and its one meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mark {
    /// As the panels draw it; digits stand for any number (`+6`, `1:1×5`).
    pub mark: &'static str,
    pub meaning: &'static str,
}

const fn mark(mark: &'static str, meaning: &'static str) -> Mark {
    Mark { mark, meaning }
}

/// What every mark and short word on screen means, in groups under a heading: one meaning a
/// mark, and every mark the panels draw has its entry (a test renders the panels and checks).
pub const LEGEND: &[(&str, &[Mark])] = &[
    (
        "Pairs",
        &[
            mark("▶", "current state"),
            mark("Δ", "changed this layer"),
            mark("↺", "reverted"),
            mark("*", "mutated"),
            mark("▸", "selected"),
            mark("!", "named by the event"),
            mark("≠", "differs in the other run"),
        ],
    ),
    ("Origin", &[mark("r", "random"), mark("m", "mutation"), mark("L", "long-term memory"), mark("g", "given")]),
    (
        "Panels",
        &[
            mark("●", "focused (Tab)"),
            mark("◆", "the step's panel"),
            mark("»", "the step's rows"),
            mark("↓", "more below (j/k)"),
            mark("…", "cut to fit"),
            mark("#", "…#17: state 17"),
            mark("L1", "layer 1"),
            mark("1@L1", "action 1 kept at L1's end"),
            mark("→", "action, or before → after"),
            mark("|", "ll | cll: both runs"),
        ],
    ),
    (
        "UAV",
        &[
            mark("unvisit", "to the closest unvisited cell"),
            mark("depot", "to, or at, the closest depot"),
            mark("+6", "6 more actions tie"),
            mark("low", "fuel low"),
            mark(">90%", "fuel above 90%"),
            mark("buf≥5", "5 or more cells buffered"),
            mark("air", "airborne"),
            mark("gnd", "grounded"),
            mark("out", "out of fuel"),
        ],
    ),
    ("Agents", &[mark("now", "fuel: after its last action"), mark("state before", "where it chose the action")]),
    (
        "World",
        &[
            mark("A", "agent A airborne, a grounded"),
            mark("✗", "out of fuel"),
            mark("+", "target"),
            mark("▣", "depot"),
            mark("▓", "seen by all"),
            mark("░", "by some"),
            mark("·", "by none; a bit not yet decided"),
            mark("11/2500 seen", "cells seen of all"),
            mark("1:1×5", "a mark is 1 column×5 rows"),
        ],
    ),
    (
        "LO*TZ",
        &[
            mark("└──┘", "the bits LO counts"),
            mark("┴", "the one bit LO counts"),
            mark("╘══╛", "those TZ counts"),
            mark("╧", "the one bit TZ counts"),
            mark("^", "mutated"),
            mark("?", "tie"),
            mark("offspr.", "offspring"),
        ],
    ),
    (
        "Scores",
        &[
            mark("•", "subtask 1"),
            mark("▄", "subtask 2"),
            mark("⣿", "subtask 3"),
            mark("⡇", "its curve, in dots"),
            mark("½", "half the score's range"),
            mark("▀", "forgetting event"),
            mark("0.81~", "scored by Q-learning's exploring episode (World: episode)"),
        ],
    ),
    (
        "Speed (+ -)",
        &[
            mark("1 step/f", "one time step a frame"),
            mark("10 ep/f", "10 episodes a frame"),
            mark("full speed", "as fast as it runs"),
        ],
    ),
    ("Status", &[mark("ep", "episode, from 0 everywhere"), mark("t", "time step"), mark("q", "Q-learning, ea the EA")]),
];

/// What the legend says beyond its marks.
const LEGEND_NOTES: [&str; 1] = [" A forgetting event is found 4 episodes after its onset"];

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

/// The narrowest the legend wraps to: the help fits an 80-column screen.
const LINE_WIDTH: usize = 77;

/// The widest the legend wraps to on a wide screen (then it takes fewer lines).
const WIDE_LINE_WIDTH: usize = 150;

/// How wide the legend's lines get on a screen `screen_width` wide.
fn line_width(screen_width: u16) -> usize {
    usize::from(screen_width).saturating_sub(4).clamp(LINE_WIDTH, WIDE_LINE_WIDTH)
}

/// The legend's lines at `width`: each group's heading and its marks one after another, a new
/// line where the next would not fit (a group's first mark stays with its heading).
pub(crate) fn legend_lines(width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    // A line starts one space in, and a group's marks continued on it three.
    let mut push = |line: &mut String, entry: &str, first: bool| {
        if !line.is_empty() && line.chars().count() + 2 + entry.chars().count() > width {
            lines.push(std::mem::take(line));
        }
        line.push_str(match (line.is_empty(), first) {
            (false, _) => "  ",
            (true, true) => " ",
            (true, false) => "   ",
        });
        line.push_str(entry);
    };
    for (heading, marks) in LEGEND {
        for (i, m) in marks.iter().enumerate() {
            let entry = if i == 0 {
                format!("{heading}: {} {}", m.mark, m.meaning)
            } else {
                format!("{} {}", m.mark, m.meaning)
            };
            push(&mut line, &entry, i == 0);
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines.extend(LEGEND_NOTES.iter().map(|l| l.to_string()));
    lines
}

/// Lines a help page has on a screen `screen_height` high (less the status bar and a border).
fn room(screen_height: u16) -> usize {
    usize::from(screen_height.saturating_sub(3)).max(1)
}

/// The bindings in one column when everything then fits one page, else in two.
fn columns(bindings: usize, legend: usize, room: usize) -> usize {
    if bindings + legend + INSPECTOR_LEGEND.len() <= room { 1 } else { 2 }
}

/// The help's extent on a screen `size` (width, height) large.
pub(crate) fn extent(size: (u16, u16)) -> Extent {
    let page = room(size.1);
    let legend = legend_lines(line_width(size.0)).len();
    let bindings = BINDINGS.len().div_ceil(columns(BINDINGS.len(), legend, page));
    Extent { lines: bindings + legend + INSPECTOR_LEGEND.len(), page }
}

/// The help overlay, scrolled to a line.
#[derive(Clone, Debug, PartialEq)]
pub struct Help {
    pub theme: Theme,
    /// (keys, what they do), in the keymap's order.
    pub bindings: Vec<(String, String)>,
    /// The first line shown (0-based); past the last page, the last page.
    pub top: usize,
}

impl Help {
    pub(crate) fn new(theme: Theme, top: usize) -> Self {
        Self { theme, bindings: BINDINGS.iter().map(|b| (b.label.to_string(), b.help.to_string())).collect(), top }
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
        let legend = legend_lines(line_width(area.width));
        let mut all = self.binding_lines(columns(self.bindings.len(), legend.len(), room));
        all.extend(legend.into_iter().map(|l| Line::styled(l, theme.dim())));
        all.extend(INSPECTOR_LEGEND.iter().map(|l| Line::styled(*l, theme.dim())));
        let width = all.iter().map(|l| l.width() as u16).max().unwrap_or(20) + 2;
        let top = self.top.min(all.len().saturating_sub(room));
        let shown = all.len().min(top + room) - top;
        let below = all.len() - top - shown;
        let lines: Vec<Line<'_>> = all[top..top + shown].to_vec();
        let title = if all.len() > room {
            format!(" Help {}–{} of {} · j/k PgUp/PgDn Home/End scroll · Esc closes ", top + 1, top + shown, all.len())
        } else {
            " Help · ? or Esc closes ".to_string()
        };
        let rect = centered(area, width, lines.len() as u16 + 2);
        let mut block = Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(title);
        if below > 0 {
            block = block.title_bottom(Line::styled(format!(" ↓ {below} more below: j, PgDn, End or ? "), theme.dim()));
        }
        Clear.render(rect, buf);
        Paragraph::new(lines).block(block).render(rect, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legends_fit_80_columns() {
        for line in legend_lines(line_width(80)).iter().map(String::as_str).chain(INSPECTOR_LEGEND) {
            assert!(line.chars().count() <= LINE_WIDTH, "{line:?} is {} long", line.chars().count());
        }
    }

    #[test]
    fn every_mark_has_one_meaning() {
        let mut seen = std::collections::BTreeSet::new();
        for m in LEGEND.iter().flat_map(|(_, marks)| *marks) {
            assert!(seen.insert(m.mark), "{} has two entries", m.mark);
        }
        let text = legend_lines(LINE_WIDTH).join("\n");
        for m in LEGEND.iter().flat_map(|(_, marks)| *marks) {
            assert!(text.contains(&format!("{} {}", m.mark, m.meaning)), "{} is not on the help", m.mark);
        }
    }

    /// The origins and the speeds come from the code that draws them.
    #[test]
    fn every_origin_and_speed_is_in_the_legend() {
        use crate::memory::PairOrigin;
        use crate::ui::app::SPEEDS;
        let marks: Vec<&str> = LEGEND.iter().flat_map(|(_, marks)| marks.iter().map(|m| m.mark)).collect();
        let origins = [PairOrigin::Random, PairOrigin::Mutation, PairOrigin::LongTerm, PairOrigin::Given];
        for origin in origins {
            let mark = crate::ui::view::panel::origin_char(Some(origin)).to_string();
            assert!(marks.contains(&mark.as_str()), "origin {mark}");
        }
        let text = legend_lines(LINE_WIDTH).join("\n");
        for speed in SPEEDS {
            let label = speed.label();
            let unit = label.trim_start_matches(|c: char| c.is_ascii_digit() || c == ' ').replace("steps/", "step/");
            assert!(text.contains(&unit), "speed {label}");
        }
    }

    #[test]
    fn the_extent_counts_every_line_and_a_page_of_the_screen() {
        let small = extent((80, 24));
        assert_eq!(small.page, 21);
        assert_eq!(small.lines, BINDINGS.len().div_ceil(2) + legend_lines(77).len() + INSPECTOR_LEGEND.len());
        assert_eq!(small.last_top(), small.lines - 21);
        assert_eq!(extent((80, 200)).last_top(), 0, "a tall screen shows it all");
        assert_eq!(extent((160, 48)).last_top(), 0, "so does a large one");
        assert!(legend_lines(150).len() < legend_lines(77).len(), "a wide one wraps the legend wider");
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
