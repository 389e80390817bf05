//! `cll tui --from FILE --run I --event K`: the lab on a batch's run, on screen at once while it
//! replays the run to find its events, then at the event.

use std::time::Duration;

use crossterm::event::Event;
use ratatui::Terminal;
use ratatui::backend::Backend;

use super::action::Action;
use super::app::App;
use super::events::Events;
use super::{action_of, color_wanted, draw_frame, event_loop, hangup, in_terminal, open_event, reopened, resized};
use crate::error::{Error, Result};
use crate::experiment::record::Pick;

/// [`open_from`] in the terminal. The lab opens at once on the run's start and replays it to
/// its end in its own slices (the status line tells the episode; `q`, `?` and a resize are
/// answered meanwhile, other keys wait), then opens the event as [`open_from`] does.
pub fn run_from(
    registry: &crate::scenario::Registry,
    path: &std::path::Path,
    pick: Pick,
    event: Option<usize>,
    at: crate::experiment::explain::At,
    limits: &crate::limits::Limits,
) -> Result<()> {
    hangup::watch();
    let (mut app, run) = reopened(registry, path, pick, limits)?;
    let opening = event.map(|k| Opening { path: path.to_path_buf(), run, k, at });
    if opening.is_some() {
        app.update(Action::Jump(app.lead().setup().total_episodes()));
    }
    in_terminal(move |terminal, events, area| {
        let mut app = app.with_color(color_wanted());
        app.update(Action::Resize(area.width, area.height));
        opening_loop(terminal, &mut app, events, opening)
    })
}

/// The event a lab opened on a batch's run goes to once its replay is done.
struct Opening {
    path: std::path::PathBuf,
    run: u64,
    k: usize,
    at: crate::experiment::explain::At,
}

/// [`event_loop`] while the lab replays its run to open `opening`'s event: only quitting, the
/// help and a resize are taken until then; an event the run does not have ends the lab with
/// the message `cll explain --from` gives.
fn opening_loop<B: Backend>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    events: &mut impl Events,
    opening: Option<Opening>,
) -> Result<()>
where
    B::Error: std::error::Error + Send + Sync + 'static,
{
    while let Some(o) = &opening {
        if app.goal().is_none() {
            open_event(app, &o.path, o.run, o.k, o.at)?;
            break;
        }
        if draw_frame(terminal, app, events)? {
            return Ok(());
        }
        while let Some(mut event) = events.next(Duration::ZERO).map_err(Error::io("reading the terminal"))? {
            if let Event::Resize(w, h) = event {
                let (w, h) = resized(terminal, w, h)?;
                event = Event::Resize(w, h);
            }
            if let Some(action @ (Action::Quit | Action::Help | Action::Close | Action::Resize(..))) =
                action_of(&event, app)
            {
                app.update(action);
            }
        }
        if !app.quit() {
            app.update(Action::Tick);
        }
    }
    event_loop(terminal, app, events)
}
