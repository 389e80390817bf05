//! The view model: everything a frame shows, built from the engine's snapshots and the lab's
//! state. Rendering reads only this. Each panel's model, its builder, its line count and its
//! widget live side by side in one file of this folder.

pub(crate) mod agents;
pub(crate) mod explain;
pub mod help;
pub(crate) mod layer_ends;
pub(crate) mod long_term;
pub(crate) mod overlays;
pub(crate) mod panel;
pub(crate) mod scores;
pub(crate) mod status;
pub(crate) mod working;
pub mod world;

use self::agents::AgentsPanel;
use self::help::Help;
use self::layer_ends::LayerEndsPanel;
use self::long_term::LongTermPanel;
use self::overlays::{Narration, Prompt};
use self::panel::{PanelFrame, PanelInput, RowChoice};
use self::scores::ScoresPanel;
use self::status::StatusBar;
use self::working::WorkingPanel;
use self::world::WorldPanel;
use super::app::{App, Content};
use super::layout::{PANELS, Panel, Shape};
use super::theme::Theme;
use crate::memory::ActionMask;
use crate::named::Named;
use crate::scenario::MemoryKind;

/// One frame's worth of data.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewModel {
    pub(crate) shape: Shape,
    pub(crate) theme: Theme,
    pub status: StatusBar,
    pub sides: Vec<SideView>,
    pub focus: Panel,
    /// The help overlay, when open.
    pub help: Option<Help>,
    /// The event list, an event's inspector or a pair's history: the topmost one open.
    pub(crate) overlay: Option<explain::OverlayView>,
    pub prompt: Option<Prompt>,
    /// Following a lesson: the narration on screen.
    pub narration: Option<Narration>,
}

/// One run's panels.
#[derive(Clone, Debug, PartialEq)]
pub struct SideView {
    /// `LL` or `CLL`.
    pub memory: MemoryKind,
    pub world: WorldPanel,
    pub agents: AgentsPanel,
    pub working: WorkingPanel,
    pub long_term: LongTermPanel,
    pub layer_ends: LayerEndsPanel,
    pub scores: ScoresPanel,
}

/// The panel builder's input for side `side` of the app.
fn input(app: &App, side: usize) -> Option<PanelInput<'_>> {
    let s = app.sides().get(side)?;
    let rows = RowChoice {
        filter: app.row_filter(),
        search: app.search().map(str::to_string),
        selected: app.selected(),
        named: app.named().iter().filter(|(sd, a, _)| *sd == side && *a == app.agent()).map(|(_, _, s)| *s).collect(),
        spotlight: shown_step(app).map(|s| s.rows.clone()).unwrap_or_default(),
    };
    Some(PanelInput::new(&s.lab, app.agent(), s.events_now(), rows))
}

/// The lesson's step on screen.
fn shown_step(app: &App) -> Option<&crate::lesson::Step> {
    app.lesson_run().and_then(|run| run.shown.and_then(|i| run.lesson.steps.get(i)))
}

/// The panel the lesson's step on screen names.
fn spotlit_panel(app: &App) -> Option<Panel> {
    shown_step(app).and_then(|s| s.focus.as_deref()).and_then(Panel::by_title)
}

/// How many lines a panel's content has, the longest over the sides (they scroll together).
pub fn content_lines(app: &App, panel: Panel) -> usize {
    (0..app.sides().len())
        .filter_map(|side| input(app, side))
        .map(|input| {
            let frame = PanelFrame::default();
            match panel {
                Panel::World => WorldPanel::build(&input, frame).lines(),
                Panel::Agents => AgentsPanel::build(&input, frame).lines(),
                Panel::WorkingMemory => WorkingPanel::build(&input, frame).lines(),
                Panel::LongTermMemory => LongTermPanel::build(&input, frame).lines(),
                Panel::LayerEnds => LayerEndsPanel::build(&input, frame).lines(),
                Panel::Scores => 0,
            }
        })
        .max()
        .unwrap_or(0)
}

impl ViewModel {
    pub fn build(app: &App) -> Self {
        Self::measured(app).0
    }

    /// The frame's view model and what it measures of the panels' content (for the app's
    /// scrolling): the panels are built once, and their scrolls are those the app settles to
    /// on this content.
    pub(crate) fn measured(app: &App) -> (Self, Content) {
        let mut vm = Self::unsettled(app);
        let content = vm.content(app);
        let scrolls = app.settled_scrolls(&content);
        for side in &mut vm.sides {
            for panel in PANELS {
                side.frame_mut(panel).scroll = scrolls[panel.index()];
            }
        }
        (vm, content)
    }

    /// What scrolling needs of the panels built.
    fn content(&self, app: &App) -> Content {
        let mut lines = [0; PANELS.len()];
        for side in &self.sides {
            for panel in PANELS {
                let n = match panel {
                    Panel::World => side.world.lines(),
                    Panel::Agents => side.agents.lines(),
                    Panel::WorkingMemory => side.working.lines(),
                    Panel::LongTermMemory => side.long_term.lines(),
                    Panel::LayerEnds => side.layer_ends.lines(),
                    Panel::Scores => 0,
                };
                lines[panel.index()] = lines[panel.index()].max(n);
            }
        }
        let lead = self.sides.first();
        Content {
            lines,
            working_rows: lead.map(|s| s.working.pairs.iter().map(|p| p.state).collect()).unwrap_or_default(),
            layer_end_rows: lead.map(|s| s.layer_ends.rows.iter().map(|r| r.state).collect()).unwrap_or_default(),
            help: help::extent(app.size()),
        }
    }

    /// The panels as the app has them, scrolled where it last left them.
    fn unsettled(app: &App) -> Self {
        let theme = Theme { color: app.color() };
        let multi = app.sides().len() > 1;
        let sides = (0..app.sides().len())
            .filter_map(|i| {
                let input = input(app, i)?;
                let memory = input.snap.setup.memory();
                let tag = if multi { memory.name().to_uppercase() } else { String::new() };
                let lit = spotlit_panel(app);
                let frame = |panel: Panel| {
                    PanelFrame::new(panel, &tag, app.focus() == panel, app.scroll_of(panel), theme)
                        .spotlit(lit == Some(panel))
                        .without_hints(app.handout())
                };
                Some(SideView {
                    memory,
                    world: WorldPanel::build(&input, frame(Panel::World)),
                    agents: AgentsPanel::build(&input, frame(Panel::Agents)),
                    working: WorkingPanel::build(&input, frame(Panel::WorkingMemory)),
                    long_term: LongTermPanel::build(&input, frame(Panel::LongTermMemory)),
                    layer_ends: LayerEndsPanel::build(&input, frame(Panel::LayerEnds)),
                    scores: ScoresPanel::build(&input, frame(Panel::Scores)),
                })
            })
            .collect();
        Self {
            shape: app.shape(),
            theme,
            status: StatusBar::build(
                app.lead(),
                app.sides().len(),
                app.activity(),
                app.speed().label(),
                // A pair history's progress stays on screen while a key's notice is not.
                app.notice().map(str::to_string).or_else(|| app.history_progress()).as_deref(),
                theme,
            )
            .without_hints(app.handout()),
            sides: mark_differences(sides),
            focus: app.focus(),
            help: app.help_open().then(|| Help::new(theme, app.help_top())),
            overlay: explain::OverlayView::build(app, theme).map(|mut overlay| {
                // A printed handout has no keys to press: only the hint's legend (`! …`) stays.
                if app.handout() {
                    overlay.hint =
                        overlay.hint.split(" · ").filter(|part| part.starts_with('!')).collect::<Vec<_>>().join(" · ");
                }
                overlay
            }),
            prompt: app.prompt().zip(app.prompt_kind()).map(|(text, kind)| Prompt {
                theme,
                kind,
                text: text.to_string(),
            }),
            narration: overlays::narration(app, theme),
        }
    }

    /// Where a panel is scrolled to.
    pub fn scroll_of(&self, panel: Panel) -> usize {
        self.sides.first().map_or(0, |s| s.frame(panel).scroll)
    }
}

impl SideView {
    fn frame(&self, panel: Panel) -> &PanelFrame {
        match panel {
            Panel::World => &self.world.frame,
            Panel::Agents => &self.agents.frame,
            Panel::WorkingMemory => &self.working.frame,
            Panel::LongTermMemory => &self.long_term.frame,
            Panel::LayerEnds => &self.layer_ends.frame,
            Panel::Scores => &self.scores.frame,
        }
    }

    fn frame_mut(&mut self, panel: Panel) -> &mut PanelFrame {
        match panel {
            Panel::World => &mut self.world.frame,
            Panel::Agents => &mut self.agents.frame,
            Panel::WorkingMemory => &mut self.working.frame,
            Panel::LongTermMemory => &mut self.long_term.frame,
            Panel::LayerEnds => &mut self.layer_ends.frame,
            Panel::Scores => &mut self.scores.frame,
        }
    }
}

/// With two runs, marks the pairs on which they differ.
fn mark_differences(mut sides: Vec<SideView>) -> Vec<SideView> {
    if sides.len() != 2 {
        return sides;
    }
    let pairs =
        |s: &SideView| -> Vec<(u16, ActionMask)> { s.working.pairs.iter().map(|p| (p.state, p.greedy)).collect() };
    let (first, other) = (pairs(&sides[0]), pairs(&sides[1]));
    let differs = |set: &[(u16, ActionMask)], state: u16, mask: ActionMask| {
        set.iter().find(|(s, _)| *s == state).is_none_or(|(_, m)| *m != mask)
    };
    for p in &mut sides[0].working.pairs {
        p.differs = differs(&other, p.state, p.greedy);
    }
    for p in &mut sides[1].working.pairs {
        p.differs = differs(&first, p.state, p.greedy);
    }
    sides
}
