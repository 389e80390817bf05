//! The status bar: where the run is and how it is being played.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::ui::theme::Theme;
use crate::ui::view::ViewModel;

pub fn draw(frame: &mut Frame<'_>, area: Rect, vm: &ViewModel, theme: Theme) {
    let s = &vm.status;
    let details = match &s.notice {
        // A notice takes the place of the run's details until the next action.
        Some(notice) => notice.clone(),
        None => format!(
            "{} {} {} seed {} │ L{} ep {} t {}",
            s.learner, s.memory, s.profile, s.seed, s.layer, s.episode, s.time_step
        ),
    };
    let scenario = format!(" {} ", s.scenario);
    let activity = format!(" {} ", s.activity);
    let speed = format!("{} ", s.speed);
    let help = "│ ? help";
    let width = |parts: &[&str]| parts.iter().map(|p| p.chars().count()).sum::<usize>();
    // The help hint goes first when space runs short, then the speed.
    let room = area.width as usize;
    let parts = [scenario.as_str(), " ", details.as_str(), " │", activity.as_str(), speed.as_str(), help];
    let keep = if width(&parts) <= room {
        parts.len()
    } else if width(&parts[..6]) <= room {
        6
    } else {
        5
    };
    let mut spans = vec![Span::styled(scenario.clone(), theme.selected())];
    let style = if s.notice.is_some() { theme.warning() } else { ratatui::style::Style::new() };
    spans.push(Span::raw(" "));
    spans.push(Span::styled(details, style));
    spans.push(Span::raw(" │"));
    spans.push(Span::styled(activity, theme.agent()));
    if keep >= 6 {
        spans.push(Span::raw(speed));
    }
    if keep >= 7 {
        spans.push(Span::styled(help, theme.dim()));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}
