//! The status bar: where the run is and how it is being played.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::ui::theme::Theme;
use crate::ui::view::ViewModel;

pub fn draw(frame: &mut Frame<'_>, area: Rect, vm: &ViewModel, theme: Theme) {
    let s = &vm.status;
    let mut spans = vec![Span::styled(format!(" {} ", s.scenario), theme.selected())];
    match &s.notice {
        // A notice takes the place of the run's details until the next action.
        Some(notice) => spans.push(Span::styled(format!(" {notice} "), theme.warning())),
        None => spans.push(Span::raw(format!(
            " {} {} {} seed {} │ layer {} ep {} t {} ",
            s.learner, s.memory, s.profile, s.seed, s.layer, s.episode, s.time_step
        ))),
    }
    spans.push(Span::raw("│ "));
    spans.push(Span::styled(format!("{} ", s.activity), theme.agent()));
    spans.push(Span::raw(format!("{} ", s.speed)));
    spans.push(Span::styled("│ ? help", theme.dim()));
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}
