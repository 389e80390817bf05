//! The status bar: where the run is and how it is being played.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::lab::Lab;
use crate::named::Named;
use crate::text::clean;
use crate::ui::theme::Theme;

#[derive(Clone, Debug, PartialEq)]
pub struct StatusBar {
    pub theme: Theme,
    pub(crate) scenario: String,
    pub(crate) profile: String,
    pub(crate) learner: String,
    pub memory: String,
    pub(crate) seed: u64,
    /// `2/3`.
    pub layer: String,
    /// The lab's moment in the events' numbering (episodes from 0): `after ep 10006 of 30000`
    /// between episodes, `ep 10007/30000` inside one (the episode being played, with
    /// [`Self::time_step`]).
    pub episode: String,
    /// `37/100`; shown only inside an episode.
    pub time_step: String,
    /// The lab stands between two episodes (or at the run's end): no time step is shown.
    pub between: bool,
    pub speed: String,
    /// playing, paused, finished, or what the lab is running to.
    pub activity: String,
    pub(crate) notice: Option<String>,
    /// The play speed and the help key are shown (not in a printed handout).
    pub(crate) hints: bool,
}

impl StatusBar {
    /// The bar of a lab led by `lead` over `sides` runs.
    pub(crate) fn build(
        lead: &Lab,
        sides: usize,
        activity: String,
        speed: String,
        notice: Option<&str>,
        theme: Theme,
    ) -> Self {
        let snap = lead.snapshot();
        let setup = snap.setup;
        let p = snap.position;
        let memory = if sides > 1 { "ll | cll".to_string() } else { setup.memory().name().to_string() };
        Self {
            theme,
            scenario: clean(&setup.scenario.name),
            profile: setup.profile().name().to_string(),
            learner: setup.learner().name().to_string(),
            memory,
            seed: setup.seed(),
            layer: format!("{}/{}", p.layer + 1, setup.layers.len()),
            // Between episodes the lab stands after the last one played, the row an event
            // names; a run that halted early has no more episodes than it played.
            episode: match (p.finished, p.episode.checked_sub(1)) {
                (true, Some(last)) => format!("after ep {last} (end)"),
                (true, None) => "ep 0 (end)".to_string(),
                (false, Some(last)) if snap.time_step == 0 => {
                    format!("after ep {last} of {}", setup.total_episodes())
                }
                (false, _) => format!("ep {}/{}", p.episode, setup.total_episodes()),
            },
            time_step: format!("{}/{}", snap.time_step, snap.episode_length),
            between: p.finished || (snap.time_step == 0 && p.episode > 0),
            speed,
            activity,
            notice: notice.map(clean),
            hints: true,
        }
    }

    /// The same bar without the play speed and the help key (`on`), for print.
    pub(crate) fn without_hints(mut self, on: bool) -> Self {
        self.hints = !on;
        self
    }
}

impl Widget for &StatusBar {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let details = match &self.notice {
            // A notice takes the place of the run's details until the next action.
            Some(notice) => notice.clone(),
            None => {
                let t = if self.between { String::new() } else { format!(" t {}", self.time_step) };
                format!(
                    "{} {} {} seed {} │ L{} {}{t}",
                    self.learner, self.memory, self.profile, self.seed, self.layer, self.episode
                )
            }
        };
        let scenario = format!(" {} ", self.scenario);
        let activity = format!(" {} ", self.activity);
        let speed = format!("{} ", self.speed);
        let help = "│ ? help";
        let width = |parts: &[&str]| parts.iter().map(|p| p.chars().count()).sum::<usize>();
        // The help hint goes first when space runs short, then the speed.
        let room = area.width as usize;
        let parts = [scenario.as_str(), " ", details.as_str(), " │", activity.as_str(), speed.as_str(), help];
        let keep = if !self.hints {
            4
        } else if width(&parts) <= room {
            parts.len()
        } else if width(&parts[..6]) <= room {
            6
        } else {
            5
        };
        let mut spans = vec![Span::styled(scenario.clone(), theme.selected())];
        let style = if self.notice.is_some() { theme.warning() } else { Style::new() };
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
        Paragraph::new(Line::from(spans)).render(area, buf);
    }
}
