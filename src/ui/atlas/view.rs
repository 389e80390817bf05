//! The atlas screen drawn: [`AtlasView`] gathers what a frame shows from the screen's state,
//! [`draw`] draws it. A pure function of the state, so that a frame is a snapshot.

use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Cell, Clear, Paragraph, Row, Table, Wrap};

use super::{AtlasScreen, KEYS, LEGEND, Stage};
use crate::domains::DomainInfo;
use crate::experiment::atlas::{Atlas, AtlasState, Heading, actions_named, counted, open_command, optional};
use crate::experiment::explain::At;
use crate::scenario::MemoryKind;
use crate::text::clean;
use crate::ui::theme::Theme;

/// What the table's body shows.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Body {
    /// The build's progress, in lines.
    Progress(Vec<String>),
    /// A message in place of the table (a failure, no state).
    Message(String),
    Table {
        header: Vec<&'static str>,
        rows: Vec<Vec<String>>,
        /// Each column's width, in characters.
        widths: Vec<usize>,
        selected: Option<usize>,
        caption: String,
    },
}

/// Everything one frame of the atlas screen shows.
#[derive(Clone, Debug, PartialEq)]
pub struct AtlasView {
    pub(crate) theme: Theme,
    pub(crate) title: String,
    pub(crate) body: Body,
    /// The selected state's "mattered most", in lines.
    pub(crate) detail: Vec<String>,
    pub(crate) footer: String,
    pub(crate) help: bool,
    pub(crate) cll: bool,
}

fn moment_words(at: At) -> &'static str {
    match at {
        At::Lowest => "each at its lowest",
        At::Drop => "each at its onset",
    }
}

/// `Forgetting atlas · lotz-20 · ea ll paper · lo, every layer, at the lowest point`.
fn title(h: &Heading, built: Option<&Atlas>) -> String {
    // Once built, the table's caption counts the runs and events.
    let layer = h.layer.map_or_else(|| "every layer".to_string(), |l| format!("layer {l}"));
    let mut t = format!(
        " Forgetting atlas · {} · {} {} {} · {}, {layer}, {}",
        clean(&h.scenario),
        h.learner,
        h.memory,
        h.profile,
        clean(&h.subtask),
        moment_words(h.at)
    );
    if built.is_none() {
        t += &format!(" · {}", crate::text::count(h.runs, "run"));
    }
    t
}

/// `atlas: run 3 of 100, 2 done · 14 s · ETA 690 s`.
pub(crate) fn progress_line(done: u64, total: u64, seconds: f64) -> String {
    let eta = if done > 0 && done <= total {
        format!("ETA {:.0} s", seconds / done as f64 * (total - done) as f64)
    } else {
        "ETA …".into()
    };
    format!("atlas: run {} of {total}, {done} done · {seconds:.0} s · {eta}", (done + 1).min(total))
}

fn state_row(atlas: &Atlas, info: &DomainInfo, s: &AtlasState, cll: bool) -> Vec<String> {
    let mut row = vec![
        s.state.to_string(),
        clean(&s.state_label),
        format!("{}/{}", s.runs, atlas.runs),
        counted(&s.agents, " "),
        s.in_restoring_set.to_string(),
        format!("{:.2}", s.mean_restored_alone),
        format!("{} → {}", counted(&actions_named(&s.before, info), " "), counted(&actions_named(&s.after, info), " ")),
    ];
    if cll {
        row.extend([optional(s.in_ltm), optional(s.reintroduced), optional(s.recovered)]);
    }
    row
}

/// The selected state's "mattered most" and the command that opens it.
fn detail(atlas: &Atlas, s: &AtlasState) -> Vec<String> {
    let m = &s.strongest;
    vec![
        format!(
            "state {} {} · run {}, event {} · agent {} · {:.2} of the drop back alone",
            s.state,
            clean(&s.state_label),
            m.source.run,
            m.event,
            clean(&m.agent),
            m.restored_alone
        ),
        format!("Enter: {}", open_command(&m.source, m.event, atlas.at)),
    ]
}

/// `text` in at most `width` characters, an ellipsis ending what is cut.
fn clip(text: &str, width: usize) -> String {
    if text.chars().count() <= width {
        return text.to_string();
    }
    let mut out: String = text.chars().take(width.saturating_sub(1)).collect();
    out.push('…');
    out
}

/// The columns' widths for `rows` in a table `width` wide: each as wide as its widest cell up
/// to a cap, the label and agents narrowed first when the screen is short of room, and the
/// actions (the last column but CLL's) cut to what is left.
fn column_widths(header: &[&str], rows: &[Vec<String>], width: usize) -> Vec<usize> {
    const ACTIONS: usize = 6;
    let caps = [6, 28, 7, 24, 6, 5, 60, 6, 5, 4];
    let mut widths: Vec<usize> = header
        .iter()
        .enumerate()
        .map(|(i, h)| {
            let widest = rows.iter().filter_map(|r| r.get(i)).map(|c| c.chars().count()).max().unwrap_or(0);
            widest.max(h.chars().count()).min(caps.get(i).copied().unwrap_or(6))
        })
        .collect();
    let room = width.saturating_sub(widths.len().saturating_sub(1));
    let fixed = |w: &[usize]| w.iter().enumerate().filter(|(i, _)| *i != ACTIONS).map(|(_, w)| w).sum::<usize>();
    for (i, least) in [(1, 6), (3, 6)] {
        let over = (fixed(&widths) + 12).saturating_sub(room);
        if let Some(w) = widths.get_mut(i) {
            *w = (*w).saturating_sub(over).max(least);
        }
    }
    let rest = room.saturating_sub(fixed(&widths)).max(4);
    if let Some(w) = widths.get_mut(ACTIONS) {
        *w = (*w).min(rest);
    }
    widths
}

impl AtlasView {
    pub fn build(screen: &AtlasScreen) -> Self {
        let h = screen.heading();
        let theme = Theme { color: screen.color() };
        let cll = h.memory == MemoryKind::Cll;
        let (body, detail_lines) = match screen.stage() {
            Stage::Computing { done, total, seconds } => (
                Body::Progress(vec![
                    progress_line(*done, *total, *seconds),
                    "each run is run again exactly and its events explained as `cll explain` explains them".to_string(),
                    "keys work meanwhile: q quits at once, ? shows the columns' legend".to_string(),
                ]),
                vec!["the states table follows once every run is explained".to_string()],
            ),
            Stage::Failed(why) => (Body::Message(format!("the atlas could not be built: {}", clean(why))), Vec::new()),
            Stage::Built(atlas) if atlas.states.is_empty() => (
                Body::Message(format!(
                    "no event of {} names a pair in these runs ({} states visited and never changed)",
                    clean(&atlas.subtask),
                    atlas.never_changed.len()
                )),
                Vec::new(),
            ),
            Stage::Built(atlas) => {
                let page = screen.page();
                let shown: Vec<Vec<String>> = atlas
                    .states
                    .iter()
                    .skip(screen.top())
                    .take(page)
                    .map(|s| state_row(atlas, &h.domain, s, cll))
                    .collect();
                let mut header = vec!["state", "label", "runs", "agents", "in set", "alone", "before → after"];
                if cll {
                    header.extend(["in LTM", "drawn", "back"]);
                }
                let selected = screen.selected().checked_sub(screen.top());
                let mut rows = shown;
                for (i, row) in rows.iter_mut().enumerate() {
                    if let Some(state) = row.first_mut() {
                        *state = format!("{}{state}", if Some(i) == selected { "▸" } else { " " });
                    }
                }
                let widths = column_widths(&header, &rows, usize::from(screen.size().0).saturating_sub(2));
                for row in &mut rows {
                    for (cell, w) in row.iter_mut().zip(&widths) {
                        *cell = clip(cell, *w);
                    }
                }
                let caption = format!(
                    " States {}–{} of {} · {}, {} · never changed: {} ",
                    (screen.top() + 1).min(atlas.states.len()),
                    (screen.top() + page).min(atlas.states.len()),
                    atlas.states.len(),
                    crate::text::count(atlas.runs, "run"),
                    crate::text::count(atlas.events, "event"),
                    atlas.never_changed.len()
                );
                let detail = screen.selected_state().map(|s| detail(atlas, s)).unwrap_or_default();
                (Body::Table { header, rows, widths, selected, caption }, detail)
            }
        };
        let footer = match (screen.notice(), screen.opening()) {
            (_, Some(o)) => format!(
                " opening run {} at event {}: replaying the run to find its forgetting events: episode {} of {} · q quits",
                o.run, o.event, o.done, o.total
            ),
            (Some(notice), None) => format!(" {}", clean(notice)),
            (None, None) => {
                " ↑↓ PgUp PgDn Home End · Enter: open its run, Backspace: back · ? help · q quit".to_string()
            }
        };
        Self {
            theme,
            title: title(h, screen.atlas()),
            body,
            detail: detail_lines,
            footer,
            help: screen.help_open(),
            cll,
        }
    }
}

/// Draws one frame of the atlas screen.
pub fn draw(frame: &mut Frame<'_>, view: &AtlasView) {
    let theme = view.theme;
    let [top, middle, bottom, foot] =
        Layout::vertical([Constraint::Length(1), Constraint::Fill(1), Constraint::Length(4), Constraint::Length(1)])
            .areas(frame.area());
    frame.render_widget(Paragraph::new(Line::styled(view.title.as_str(), theme.title(false))), top);
    let block = |title: String| Block::new().borders(Borders::ALL).border_style(theme.border(false)).title(title);
    match &view.body {
        Body::Progress(lines) => {
            let text: Vec<Line<'_>> = lines
                .iter()
                .enumerate()
                .map(|(i, l)| if i == 0 { Line::styled(l.as_str(), theme.agent()) } else { Line::raw(l.as_str()) })
                .collect();
            frame.render_widget(
                Paragraph::new(text).wrap(Wrap { trim: false }).block(block(" States · computing ".into())),
                middle,
            );
        }
        Body::Message(text) => {
            frame.render_widget(
                Paragraph::new(text.as_str()).wrap(Wrap { trim: false }).block(block(" States ".into())),
                middle,
            );
        }
        Body::Table { header, rows, widths, selected, caption } => {
            let rows = rows.iter().enumerate().map(|(i, r)| {
                let style = if Some(i) == *selected { theme.selected() } else { Style::new() };
                Row::new(r.iter().map(|c| Cell::from(c.as_str()))).style(style)
            });
            let header = Row::new(header.iter().map(|h| Cell::from(*h))).style(theme.title(false));
            let widths = widths.iter().map(|w| Constraint::Length(u16::try_from(*w).unwrap_or(u16::MAX)));
            let table = Table::new(rows, widths).header(header).column_spacing(1).block(block(caption.clone()));
            frame.render_widget(table, middle);
        }
    }
    frame.render_widget(
        Paragraph::new(view.detail.iter().map(|l| Line::raw(l.as_str())).collect::<Vec<_>>())
            .block(block(" Mattered most ".into())),
        bottom,
    );
    frame.render_widget(Paragraph::new(Line::styled(view.footer.as_str(), theme.dim())), foot);
    if view.help {
        draw_help(frame, theme);
    }
}

/// The screen's keys and its columns' legend, centred over the screen.
fn draw_help(frame: &mut Frame<'_>, theme: Theme) {
    let key_width = KEYS.iter().map(|k| k.label.chars().count()).max().unwrap_or(0);
    let mut lines: Vec<Line<'_>> = KEYS
        .iter()
        .map(|k| {
            Line::from(vec![Span::styled(format!(" {:<key_width$}  ", k.label), theme.agent()), Span::raw(k.help)])
        })
        .collect();
    lines.push(Line::styled(" In a run opened from here: Backspace back to the atlas, q quits", theme.agent()));
    lines.extend(LEGEND.iter().map(|l| Line::styled(*l, theme.dim())));
    let area = frame.area();
    let width = (lines.iter().map(|l| l.width() as u16).max().unwrap_or(20) + 2).min(area.width);
    let height = (lines.len() as u16 + 2).min(area.height);
    let [row] = Layout::vertical([Constraint::Length(height)]).flex(Flex::Center).areas(area);
    let [rect] = Layout::horizontal([Constraint::Length(width)]).flex(Flex::Center).areas::<1>(row);
    let rect: Rect = rect;
    frame.render_widget(Clear, rect);
    let block =
        Block::new().borders(Borders::ALL).border_style(theme.border(true)).title(" Atlas help · ? or Esc closes ");
    frame.render_widget(Paragraph::new(lines).block(block), rect);
}
