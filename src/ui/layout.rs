//! Where every panel goes: one function of the screen's size and the lab's shape, read both by
//! the renderer (to draw) and by the app (to know which panels are on screen), so the two can
//! never disagree.

use ratatui::layout::{Constraint, Layout as Split, Rect};

use crate::lab::Lab;

/// The panels (Tab moves among those on screen in screen order, [`Areas::panels`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Panel {
    World,
    Agents,
    WorkingMemory,
    LongTermMemory,
    LayerEnds,
    Scores,
}

pub const PANELS: [Panel; 6] =
    [Panel::World, Panel::Agents, Panel::WorkingMemory, Panel::LongTermMemory, Panel::LayerEnds, Panel::Scores];

impl Panel {
    pub fn title(self) -> &'static str {
        match self {
            Panel::World => "World",
            Panel::Agents => "Agents",
            Panel::WorkingMemory => "Working memory",
            Panel::LongTermMemory => "Long-term memory",
            Panel::LayerEnds => "Layer ends",
            Panel::Scores => "Scores",
        }
    }

    pub(crate) fn index(self) -> usize {
        PANELS.iter().position(|p| *p == self).unwrap_or(0)
    }

    /// The panel of a title, as a lesson step's `focus` names it.
    pub(crate) fn by_title(title: &str) -> Option<Self> {
        PANELS.into_iter().find(|p| p.title() == title)
    }
}

/// The smallest terminal the layout is drawn in.
pub(crate) const MIN_WIDTH: u16 = 60;
pub(crate) const MIN_HEIGHT: u16 = 18;
/// Rows from which the side-by-side columns also show Layer ends.
pub(crate) const COMPARE_TALL: u16 = 40;

/// What the layout depends on besides the screen's size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shape {
    /// Runs shown side by side (1 or 2).
    pub sides: usize,
    /// A lesson's narration pane takes the bottom rows.
    pub narration: bool,
    /// The presenter layout (`--present`): the narration pane takes two fifths of the screen.
    pub(crate) present: bool,
    pub(crate) world: WorldSize,
    pub(crate) agents: usize,
    /// In the presenter layout, the panels the step is about, drawn large; the rest hidden.
    pub(crate) presented: [Option<Panel>; 2],
}

/// The world's own size, which decides the World panel's width.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum WorldSize {
    /// A grid this many cells wide.
    Grid(usize),
    /// A bitstring of this many bits (or no world drawn: 0).
    Bits(usize),
}

impl Shape {
    /// The shape of a lab over `labs` (the first run decides the world).
    pub(crate) fn of(labs: &[&Lab], narration: bool, present: bool) -> Self {
        let snap = labs.first().map(|l| l.snapshot());
        let world = match snap.as_ref().map(|s| s.world.shape(None)) {
            Some(shape) if shape.grid.is_some() => WorldSize::Grid(shape.grid.map_or(0, |g| g.width)),
            Some(shape) => WorldSize::Bits(shape.bits.map_or(0, |b| b.episode.len())),
            None => WorldSize::Bits(0),
        };
        Self {
            sides: labs.len().max(1),
            narration,
            present: narration && present,
            world,
            agents: snap.map_or(0, |s| s.info.agents()),
            presented: [None, None],
        }
    }

    /// The same shape with the panels a presenter shows.
    pub(crate) fn presenting(mut self, panels: [Option<Panel>; 2]) -> Self {
        self.presented = panels;
        self
    }
}

/// The areas of one frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Areas {
    /// Below the minimum size nothing but a message is drawn.
    pub(crate) too_small: bool,
    pub(crate) status: Rect,
    pub(crate) narration: Option<Rect>,
    /// Per side, the panels it shows and where, in focus order.
    pub(crate) sides: Vec<Vec<(Panel, Rect)>>,
}

impl Areas {
    /// The panels on screen, in focus order: screen order, left to right and top to bottom by
    /// each panel's top-left corner (its first side's, when two runs show it).
    pub(crate) fn panels(&self) -> Vec<Panel> {
        let mut on: Vec<(u16, u16, Panel)> = Vec::new();
        for (panel, rect) in self.sides.iter().flatten() {
            match on.iter_mut().find(|(_, _, p)| p == panel) {
                Some(seen) => (seen.0, seen.1) = (seen.0.min(rect.y), seen.1.min(rect.x)),
                None => on.push((rect.y, rect.x, *panel)),
            }
        }
        on.sort();
        on.into_iter().map(|(_, _, p)| p).collect()
    }

    /// Where side `side` shows `panel`, if it does.
    pub(crate) fn area(&self, side: usize, panel: Panel) -> Option<Rect> {
        self.sides.get(side)?.iter().find(|(p, _)| *p == panel).map(|(_, r)| *r)
    }
}

/// The narration pane's height: taller on tall screens, two fifths of the screen (at least 10
/// rows) for a presenter.
fn narration_height(area: Rect, present: bool) -> u16 {
    match (present, area.height >= 40) {
        (true, _) => (area.height * 2 / 5).max(10),
        (false, true) => 8,
        (false, false) => 6,
    }
}

/// The areas of every panel in `area` for a lab of this shape.
pub(crate) fn areas(area: Rect, shape: &Shape) -> Areas {
    let too_small = area.width < MIN_WIDTH || area.height < MIN_HEIGHT;
    let [body, status] = Split::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(area);
    let (body, narration) = if shape.narration {
        let [main, pane] =
            Split::vertical([Constraint::Min(0), Constraint::Length(narration_height(area, shape.present))])
                .areas(body);
        (main, Some(pane))
    } else {
        (body, None)
    };
    let presented: Vec<Panel> = shape.presented.iter().flatten().copied().collect();
    let sides = if shape.present && shape.sides <= 1 && !presented.is_empty() {
        // A presenter's screen: the step's panels side by side, large.
        let columns =
            Split::horizontal(vec![Constraint::Ratio(1, presented.len() as u32); presented.len()]).split(body);
        vec![presented.into_iter().zip(columns.iter().copied()).collect()]
    } else if shape.sides <= 1 {
        vec![single(body, shape)]
    } else {
        let columns = Split::horizontal(vec![Constraint::Ratio(1, shape.sides as u32); shape.sides]).split(body);
        columns.iter().map(|c| compare_column(*c)).collect()
    };
    Areas { too_small, status, narration, sides }
}

/// The width the World panel asks for within `area`.
fn world_width(world: WorldSize, area: Rect) -> u16 {
    let want = match world {
        // The grid at one character a cell, or as much of it as two fifths of the screen allow.
        WorldSize::Grid(w) => (w as u16 + 2).min(area.width * 2 / 5).max(24),
        WorldSize::Bits(n) => (n as u16 + 12).min(area.width / 2).max(30),
    };
    want.min(area.width)
}

fn single(area: Rect, shape: &Shape) -> Vec<(Panel, Rect)> {
    let [top, bottom] = Split::vertical([Constraint::Percentage(54), Constraint::Percentage(46)]).areas(area);
    let [world, right] =
        Split::horizontal([Constraint::Length(world_width(shape.world, top)), Constraint::Min(0)]).areas(top);
    // The agents and their header line first, as long as the scores keep room for a chart.
    let agents_height = (shape.agents as u16 + 3).min(right.height.saturating_sub(5)).max(3);
    let [agents, scores] = Split::vertical([Constraint::Length(agents_height), Constraint::Min(0)]).areas(right);
    let [wm, ltm, ends] =
        Split::horizontal([Constraint::Percentage(42), Constraint::Percentage(24), Constraint::Percentage(34)])
            .areas(bottom);
    vec![
        (Panel::World, world),
        (Panel::Agents, agents),
        (Panel::WorkingMemory, wm),
        (Panel::LongTermMemory, ltm),
        (Panel::LayerEnds, ends),
        (Panel::Scores, scores),
    ]
}

/// One run's column in the side-by-side comparison: no Agents, and Layer ends only when tall.
fn compare_column(area: Rect) -> Vec<(Panel, Rect)> {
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
    let rows = Split::vertical(constraints).split(area);
    let [wm, ltm] = Split::horizontal([Constraint::Percentage(58), Constraint::Percentage(42)]).areas(rows[2]);
    let mut out = vec![
        (Panel::World, rows[0]),
        (Panel::WorkingMemory, wm),
        (Panel::LongTermMemory, ltm),
        (Panel::Scores, rows[1]),
    ];
    if tall {
        out.insert(3, (Panel::LayerEnds, rows[3]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(sides: usize, narration: bool) -> Shape {
        Shape { sides, narration, present: false, world: WorldSize::Grid(50), agents: 4, presented: [None, None] }
    }

    #[test]
    fn lessons_name_the_panels_by_their_titles() {
        let titles: Vec<&str> = PANELS.iter().map(|p| p.title()).collect();
        assert_eq!(titles, crate::lesson::PANEL_NAMES);
        assert_eq!(Panel::by_title("Layer ends"), Some(Panel::LayerEnds));
        assert_eq!(Panel::by_title("layer ends"), None);
    }

    #[test]
    fn one_run_shows_every_panel_and_two_runs_drop_agents_and_short_of_rows_layer_ends() {
        let all = areas(Rect::new(0, 0, 80, 24), &shape(1, false)).panels();
        assert_eq!(all.len(), PANELS.len());
        let short = areas(Rect::new(0, 0, 160, 40), &shape(2, false)).panels();
        assert!(!short.contains(&Panel::Agents) && !short.contains(&Panel::LayerEnds), "{short:?}");
        let tall = areas(Rect::new(0, 0, 160, 41), &shape(2, false)).panels();
        assert!(tall.contains(&Panel::LayerEnds), "{tall:?}");
        // The narration pane takes rows from the columns, so the same screen can lose Layer ends.
        let narrated = areas(Rect::new(0, 0, 160, 41), &shape(2, true)).panels();
        assert!(!narrated.contains(&Panel::LayerEnds), "{narrated:?}");
        // The presenter's pane is two fifths of the screen.
        let present = Shape { present: true, ..shape(1, true) };
        assert_eq!(areas(Rect::new(0, 0, 100, 40), &present).narration.map(|r| r.height), Some(16));
        assert_eq!(areas(Rect::new(0, 0, 100, 40), &shape(1, true)).narration.map(|r| r.height), Some(8));
    }

    /// Tab follows the screen: left to right along a row of panels, then the row below.
    #[test]
    fn focus_order_is_screen_order_at_both_layouts() {
        use Panel::*;
        for (w, h) in [(80, 24), (160, 48)] {
            let single = areas(Rect::new(0, 0, w, h), &shape(1, false)).panels();
            assert_eq!(single, vec![World, Agents, Scores, WorkingMemory, LongTermMemory, LayerEnds], "{w}x{h}");
        }
        let short = areas(Rect::new(0, 0, 160, 24), &shape(2, false)).panels();
        assert_eq!(short, vec![World, Scores, WorkingMemory, LongTermMemory]);
        let tall = areas(Rect::new(0, 0, 160, 48), &shape(2, false)).panels();
        assert_eq!(tall, vec![World, Scores, WorkingMemory, LongTermMemory, LayerEnds]);
    }
}
