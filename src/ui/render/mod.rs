//! Drawing: a pure function of the view model and the frame's size.

mod agents;
mod help;
mod layers;
mod memory;
mod scores;
mod status;
mod world;

use crate::named::Named;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders, Paragraph, Wrap};

use super::app::Panel;
use super::theme::Theme;
use super::view::{RunView, ViewModel};

/// The smallest terminal the layout is drawn in.
pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 18;

/// Draws the whole screen.
pub fn draw(frame: &mut Frame<'_>, vm: &ViewModel) {
    let area = frame.area();
    let theme = Theme { color: vm.color };
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let text = format!(
            "The terminal is {}×{}; the lab needs at least {MIN_WIDTH}×{MIN_HEIGHT}. Enlarge it, or press q to quit.",
            area.width, area.height
        );
        frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }), area);
        return;
    }
    let [body, bar] = Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(area);
    let body = match &vm.narration {
        Some(narration) => {
            let height = if area.height >= 40 { 8 } else { 6 };
            let [main, pane] = Layout::vertical([Constraint::Min(0), Constraint::Length(height)]).areas(body);
            help::narration(frame, pane, narration, theme);
            main
        }
        None => body,
    };
    match vm.runs.as_slice() {
        [run] => single(frame, body, vm, run, theme),
        runs => {
            let columns = Layout::horizontal(vec![Constraint::Ratio(1, runs.len() as u32); runs.len()]).split(body);
            for (run, column) in runs.iter().zip(columns.iter()) {
                compare_column(frame, *column, vm, run, theme);
            }
        }
    }
    status::draw(frame, bar, vm, theme);
    if let Some(lines) = &vm.help {
        help::draw(frame, area, lines, theme);
    }
    if let Some(prompt) = &vm.prompt {
        help::prompt(frame, area, prompt, theme);
    }
}

fn single(frame: &mut Frame<'_>, area: Rect, vm: &ViewModel, run: &RunView, theme: Theme) {
    let [top, bottom] = Layout::vertical([Constraint::Percentage(54), Constraint::Percentage(46)]).areas(area);
    let world_width = world::preferred_width(&run.world, top);
    let [world_area, right] = Layout::horizontal([Constraint::Length(world_width), Constraint::Min(0)]).areas(top);
    // The agents first, as long as the scores keep room for a chart.
    let agents_height = (run.agents.len() as u16 + 2).min(right.height.saturating_sub(5)).max(3);
    let [agents_area, scores_area] =
        Layout::vertical([Constraint::Length(agents_height), Constraint::Min(0)]).areas(right);
    let [wm, ltm, ends] =
        Layout::horizontal([Constraint::Percentage(42), Constraint::Percentage(24), Constraint::Percentage(34)])
            .areas(bottom);
    world::draw(frame, world_area, run, panel(vm, Panel::World, ""), vm.scroll_of(Panel::World), theme);
    agents::draw(frame, agents_area, run, panel(vm, Panel::Agents, ""), vm.scroll_of(Panel::Agents), theme);
    scores::draw(frame, scores_area, run, panel(vm, Panel::Scores, ""), theme);
    memory::working(frame, wm, run, panel(vm, Panel::WorkingMemory, ""), vm.scroll_of(Panel::WorkingMemory), theme);
    memory::long_term(
        frame,
        ltm,
        run,
        panel(vm, Panel::LongTermMemory, ""),
        vm.scroll_of(Panel::LongTermMemory),
        theme,
    );
    layers::draw(frame, ends, run, panel(vm, Panel::LayerEnds, ""), vm.scroll_of(Panel::LayerEnds), theme);
}

/// Rows from which the side-by-side columns also show Layer ends.
pub const COMPARE_TALL: u16 = 40;

/// One run's column in the side-by-side comparison.
fn compare_column(frame: &mut Frame<'_>, area: Rect, vm: &ViewModel, run: &RunView, theme: Theme) {
    let tag = run.memory.name().to_uppercase();
    let tall = area.height >= COMPARE_TALL;
    let constraints = if tall {
        vec![
            Constraint::Percentage(30),
            Constraint::Percentage(18),
            Constraint::Percentage(30),
            Constraint::Percentage(22),
        ]
    } else {
        vec![Constraint::Percentage(38), Constraint::Percentage(24), Constraint::Percentage(38)]
    };
    let rows = Layout::vertical(constraints).split(area);
    world::draw(frame, rows[0], run, panel(vm, Panel::World, &tag), vm.scroll_of(Panel::World), theme);
    scores::draw(frame, rows[1], run, panel(vm, Panel::Scores, &tag), theme);
    let [wm, ltm] = Layout::horizontal([Constraint::Percentage(58), Constraint::Percentage(42)]).areas(rows[2]);
    memory::working(frame, wm, run, panel(vm, Panel::WorkingMemory, &tag), vm.scroll_of(Panel::WorkingMemory), theme);
    memory::long_term(
        frame,
        ltm,
        run,
        panel(vm, Panel::LongTermMemory, &tag),
        vm.scroll_of(Panel::LongTermMemory),
        theme,
    );
    if tall {
        layers::draw(frame, rows[3], run, panel(vm, Panel::LayerEnds, &tag), vm.scroll_of(Panel::LayerEnds), theme);
    }
}

/// Draws one panel of run `run` alone into `area` (for tests and documentation).
pub fn draw_panel(frame: &mut Frame<'_>, area: Rect, vm: &ViewModel, which: Panel, run: usize) {
    let theme = Theme { color: vm.color };
    let Some(view) = vm.runs.get(run) else {
        return;
    };
    let pf = panel(vm, which, "");
    let scroll = vm.scroll_of(which);
    match which {
        Panel::World => world::draw(frame, area, view, pf, scroll, theme),
        Panel::Agents => agents::draw(frame, area, view, pf, scroll, theme),
        Panel::WorkingMemory => memory::working(frame, area, view, pf, scroll, theme),
        Panel::LongTermMemory => memory::long_term(frame, area, view, pf, scroll, theme),
        Panel::LayerEnds => layers::draw(frame, area, view, pf, scroll, theme),
        Panel::Scores => scores::draw(frame, area, view, pf, theme),
    }
}

/// How a panel is framed: its title and whether it has the focus.
#[derive(Clone, Debug)]
pub struct PanelFrame {
    pub title: String,
    pub focused: bool,
}

fn panel(vm: &ViewModel, which: Panel, tag: &str) -> PanelFrame {
    let title = if tag.is_empty() { which.title().to_string() } else { format!("{} · {tag}", which.title()) };
    PanelFrame { title, focused: vm.focus == which }
}

/// The bordered block of a panel, with an extra note in its title.
fn block<'a>(pf: &PanelFrame, note: &str, theme: Theme) -> Block<'a> {
    let mut title = vec![ratatui::text::Span::styled(format!(" {} ", pf.title), theme.title(pf.focused))];
    if !note.is_empty() {
        title.push(ratatui::text::Span::styled(format!("{note} "), theme.dim()));
    }
    Block::new().borders(Borders::ALL).border_style(theme.border(pf.focused)).title(Line::from(title))
}

/// Lines `scroll..` that fit in `height`, with a `↓ n more` last line when some are cut.
fn visible<'a>(mut lines: Vec<Line<'a>>, scroll: usize, height: u16, theme: Theme) -> Vec<Line<'a>> {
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
fn fit(text: &str, width: usize) -> String {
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
