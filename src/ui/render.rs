//! Drawing: a pure function of the view model and the frame's size. Where each panel goes is
//! [`super::layout`]'s; how it looks is its model's `Widget` implementation.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Paragraph, Widget, Wrap};

use super::layout::{MIN_HEIGHT, MIN_WIDTH, Panel, areas};
use super::view::{SideView, ViewModel};

/// Draws the whole screen.
pub fn draw(frame: &mut Frame<'_>, vm: &ViewModel) {
    let area = frame.area();
    let layout = areas(area, &vm.shape);
    if layout.too_small {
        let text = format!(
            "The terminal is {}×{}; the lab needs at least {MIN_WIDTH}×{MIN_HEIGHT}. Enlarge it, or press q to quit.",
            area.width, area.height
        );
        frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }), area);
        return;
    }
    let buf = frame.buffer_mut();
    if let (Some(narration), Some(pane)) = (&vm.narration, layout.narration) {
        narration.render(pane, buf);
    }
    for (side, panels) in vm.sides.iter().zip(&layout.sides) {
        for &(panel, rect) in panels {
            draw_side_panel(side, panel, rect, buf);
        }
    }
    vm.status.render(layout.status, buf);
    // Overlays keep the status bar in sight, and the event list and inspector a lesson's
    // narration too.
    let above = Rect { height: area.height.saturating_sub(layout.status.height), ..area };
    let narrated = layout.narration.map_or(0, |pane| pane.height);
    if let Some(overlay) = &vm.overlay {
        overlay.render(Rect { height: above.height.saturating_sub(narrated), ..above }, buf);
    }
    if let Some(help) = &vm.help {
        help.render(above, buf);
    }
    if let Some(prompt) = &vm.prompt {
        prompt.render(above, buf);
    }
}

fn draw_side_panel(side: &SideView, panel: Panel, area: Rect, buf: &mut ratatui::buffer::Buffer) {
    match panel {
        Panel::World => side.world.render(area, buf),
        Panel::Agents => side.agents.render(area, buf),
        Panel::WorkingMemory => side.working.render(area, buf),
        Panel::LongTermMemory => side.long_term.render(area, buf),
        Panel::LayerEnds => side.layer_ends.render(area, buf),
        Panel::Scores => side.scores.render(area, buf),
    }
}

/// Draws one panel of side `side` alone into `area` (for tests and documentation).
pub fn draw_panel(frame: &mut Frame<'_>, area: Rect, vm: &ViewModel, which: Panel, side: usize) {
    if let Some(view) = vm.sides.get(side) {
        draw_side_panel(view, which, area, frame.buffer_mut());
    }
}
