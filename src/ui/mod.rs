//! The interactive lab: keys become [`Action`]s ([`keymap`]), [`App::update`] applies them,
//! [`ViewModel`] gathers what a frame shows, [`layout`] places the panels and [`render`] draws
//! them. Only this module (and the replay frame writer) touches the terminal.

pub(crate) mod action;
pub mod app;
pub mod atlas;
pub mod bench;
pub(crate) mod events;
mod from;
pub(crate) mod hangup;
pub mod keymap;
pub mod layout;
mod open;
pub mod render;
pub(crate) mod terminal;
pub(crate) mod theme;
pub mod view;

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use crossterm::event::Event;
use ratatui::Terminal;
use ratatui::backend::Backend;

pub use action::Action;
pub use app::{App, Budget};
pub use events::{Events, Request};
pub use from::run_from;
pub use layout::Panel;
pub use open::{DEFAULT_SCENARIO, TuiOptions, open_tui};
pub use view::ViewModel;

use crate::error::{Error, Result};
use crate::experiment::record::Pick;
use crate::lab::Lab;
use crate::scenario::{MemoryKind, Overrides, Registry};

/// The largest area the lab draws: a terminal reporting more (`stty rows 20000`) gets this
/// corner, so that no frame's buffers grow with what a terminal claims.
pub const MAX_AREA: (u16, u16) = (1000, 1000);

impl App {
    /// Applies one action: the only place the lab's state changes. Scrolling needs the panels'
    /// content, which the view measures on a frame's view model ([`view_model`]); only when the
    /// app has no measure of its current state and the action needs one (or an earlier action
    /// left a scroll to settle) is a view model built here for it. It lives here, where the app
    /// and the view meet, so that the app never reads the view.
    pub fn update(&mut self, action: Action) {
        if self.needs_content(action) {
            let (_, content) = ViewModel::measured(self);
            self.settle(content);
        }
        // Enter first shows the rest of a narration longer than its pane.
        if matches!(action, Action::NextStep) {
            let rest = view::overlays::narration_rest(self);
            self.note_narration_rest(rest);
        }
        self.act(action);
    }
}

/// The frame's view model, built once: the app settles its scrolls on the content it measures
/// and keeps that measure for the keys until its state changes.
pub fn view_model(app: &mut App) -> ViewModel {
    let (vm, content) = ViewModel::measured(app);
    app.settle(content);
    vm
}

fn drawn_area(width: u16, height: u16) -> ratatui::layout::Rect {
    ratatui::layout::Rect::new(0, 0, width.min(MAX_AREA.0), height.min(MAX_AREA.1))
}

/// How long the event loop waits for input when nothing is due.
const IDLE: Duration = Duration::from_millis(250);

/// Which memories the lab shows: one, or both side by side from the same seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemoryChoice {
    Ll,
    Cll,
    /// LL and CLL side by side, from the same seed.
    Both,
}

crate::named!(MemoryChoice, "memory", MemoryChoice::Ll => "ll", MemoryChoice::Cll => "cll", MemoryChoice::Both => "both");

/// The runs of a lab: the scenario with the command line's choices, once or as LL and CLL.
pub fn open_labs(
    registry: &Registry,
    scenario: &str,
    overrides: &Overrides,
    memory: Option<MemoryChoice>,
) -> Result<Vec<Lab>> {
    let with = |memory| Lab::open(registry, scenario, &overrides.clone().memory(memory));
    match memory {
        Some(MemoryChoice::Both) => Ok(vec![with(Some(MemoryKind::Ll))?, with(Some(MemoryKind::Cll))?]),
        Some(MemoryChoice::Ll) => Ok(vec![with(Some(MemoryKind::Ll))?]),
        Some(MemoryChoice::Cll) => Ok(vec![with(Some(MemoryKind::Cll))?]),
        None => Ok(vec![with(overrides.memory)?]),
    }
}

/// The action of a terminal event, if any.
pub(crate) fn action_of(event: &Event, app: &App) -> Option<Action> {
    match event {
        Event::Key(key) => keymap::action_for(*key, app.mode()),
        Event::Resize(w, h) => Some(Action::Resize(*w, *h)),
        _ => None,
    }
}

/// Draws, waits for input, applies it and lets the engine work, until the app quits. Generic
/// over the backend, so tests run it on a `TestBackend`. When the engine works is the app's to
/// say ([`App::wait`]); the loop only waits that long for a key.
pub fn event_loop<B: Backend>(terminal: &mut Terminal<B>, app: &mut App, events: &mut impl Events) -> Result<()>
where
    B::Error: std::error::Error + Send + Sync + 'static,
{
    loop {
        if draw_frame(terminal, app, events)? {
            return Ok(());
        }
        let mut waited = app.wait(Instant::now()).unwrap_or(IDLE);
        let mut answered = false;
        while let Some(mut event) = events.next(waited).map_err(Error::io("reading the terminal"))? {
            if let Event::Resize(w, h) = event {
                let (w, h) = resized(terminal, w, h)?;
                event = Event::Resize(w, h);
            }
            if let Some(action) = action_of(&event, app) {
                app.update(action);
                answered = true;
            }
            waited = Duration::ZERO;
            if app.quit() {
                break;
            }
        }
        // A key is answered with a frame before any more engine work.
        if !app.quit() && !answered && app.wait(Instant::now()) == Some(Duration::ZERO) {
            app.update(Action::Tick);
        }
    }
}

/// One turn's frame: a request from outside answered ([`take_request`]), the app drawn; true
/// when the app has quit.
fn draw_frame<B: Backend>(terminal: &mut Terminal<B>, app: &mut App, events: &mut impl Events) -> Result<bool>
where
    B::Error: std::error::Error + Send + Sync + 'static,
{
    if let Some(area) = take_request(terminal, events)? {
        app.update(Action::Resize(area.width, area.height));
    }
    let vm = view_model(app);
    terminal
        .draw(|frame| render::draw(frame, &vm))
        .map_err(|e| Error::io("drawing the lab")(std::io::Error::other(e)))?;
    Ok(app.quit())
}

/// Answers a request from outside: an ending signal is an error carrying it; after a stop and
/// continue, the area the terminal has now (the next frame is drawn whole).
pub(crate) fn take_request<B: Backend>(
    terminal: &mut Terminal<B>,
    events: &mut impl Events,
) -> Result<Option<ratatui::layout::Rect>>
where
    B::Error: std::error::Error + Send + Sync + 'static,
{
    match events.request() {
        Some(Request::End(signal)) => Err(Error::Signal(signal)),
        Some(Request::Suspend) => {
            events.suspend().map_err(Error::io("suspending the lab"))?;
            // The screen was cleared: with both buffers blank, the next frame is drawn whole.
            terminal.swap_buffers();
            terminal.swap_buffers();
            let Ok((w, h)) = crossterm::terminal::size() else { return Ok(None) };
            let area = drawn_area(w, h);
            terminal.resize(area).map_err(|e| Error::io("resizing the lab")(std::io::Error::other(e)))?;
            Ok(Some(area))
        }
        None => Ok(None),
    }
}

/// A terminal's resize, to at most [`MAX_AREA`]: the terminal drawn to resized, and the size taken.
pub(crate) fn resized<B: Backend>(terminal: &mut Terminal<B>, w: u16, h: u16) -> Result<(u16, u16)>
where
    B::Error: std::error::Error + Send + Sync + 'static,
{
    let area = drawn_area(w, h);
    terminal.resize(area).map_err(|e| Error::io("resizing the lab")(std::io::Error::other(e)))?;
    Ok((area.width, area.height))
}

/// The app's current frame at `size`, drawn off screen (replays, tests, handouts).
pub fn frame(app: &App, size: (u16, u16)) -> ratatui::buffer::Buffer {
    let Ok(mut terminal) = Terminal::new(ratatui::backend::TestBackend::new(size.0, size.1));
    let vm = ViewModel::build(app);
    let Ok(_) = terminal.draw(|f| render::draw(f, &vm));
    terminal.backend().buffer().clone()
}

/// Opens the lab on a scenario in the terminal and runs it until the user quits. The terminal
/// is restored on every way out, a panic included.
pub(crate) fn run_lab(
    registry: &Registry,
    scenario: &str,
    overrides: &Overrides,
    memory: Option<MemoryChoice>,
) -> Result<()> {
    run_app(App::new(open_labs(registry, scenario, overrides, memory)?, Budget::Clock(app::SLICE)))
}

/// The lab on run `run` of a batch file, exactly as the batch ran it, at its `event`-th
/// forgetting event (1-based) with that event explained at its lowest point.
pub fn open_from(path: &std::path::Path, pick: Pick, event: Option<usize>) -> Result<App> {
    open_from_at(path, pick, event, crate::experiment::explain::At::Lowest)
}

/// [`open_from`] with the event explained at `at`: its lowest point or its onset (`--at`).
pub fn open_from_at(
    path: &std::path::Path,
    pick: Pick,
    event: Option<usize>,
    at: crate::experiment::explain::At,
) -> Result<App> {
    open_from_telling(path, pick, event, at, |_, _| {})
}

/// [`open_from_at`], telling `progress` (episodes replayed, of the run's) before the replay that
/// finds the run's events and after every slice of it. These three open a run of the built-in
/// domains; `cll tui --from` opens one of the command line's.
pub fn open_from_telling(
    path: &std::path::Path,
    pick: Pick,
    event: Option<usize>,
    at: crate::experiment::explain::At,
    mut progress: impl FnMut(u64, u64),
) -> Result<App> {
    let (mut app, run) = reopened(&Registry::builtin(), path, pick, &crate::limits::Limits::default())?;
    if let Some(k) = event {
        let total = app.lead().setup().total_episodes();
        progress(0, total);
        app.update(Action::Jump(total));
        // Told after every slice, the last one too: a replay done in its first slice still
        // says it reached the end.
        loop {
            progress(app.lead().moment().episode, total);
            if app.goal().is_none() || crate::interrupt::ending().is_some() {
                break;
            }
            app.update(Action::Tick);
        }
        // The replay stopped early: the process is ending, and the run's events are not all found.
        if let Some(signal) = crate::interrupt::ending() {
            return Err(Error::Signal(signal));
        }
        app = at_event(app, path, run, k, at)?;
    }
    Ok(app.with_budget(Budget::Unlimited { episodes_per_tick: 1 }))
}

/// The lab on a batch's run at its start (its scenario opened on `registry`'s domains), paced
/// by the clock, and the run's number.
pub(crate) fn reopened(
    registry: &Registry,
    path: &std::path::Path,
    pick: Pick,
    limits: &crate::limits::Limits,
) -> Result<(App, u64)> {
    let (scenario, record) = crate::experiment::record::reopen_within(registry, path, pick, limits)?;
    Ok((App::new(vec![Lab::new(scenario)?], Budget::Clock(app::SLICE)), record.run))
}

/// A lab replayed to its end opened at its `k`-th event (1-based), the inspector explaining it
/// at `at`: the event list, `k - 1` rows down, Enter, and for the onset `m`.
pub(crate) fn at_event(
    mut app: App,
    path: &std::path::Path,
    run: u64,
    k: usize,
    at: crate::experiment::explain::At,
) -> Result<App> {
    open_event(&mut app, path, run, k, at)?;
    Ok(app)
}

/// [`at_event`] in place.
fn open_event(
    app: &mut App,
    path: &std::path::Path,
    run: u64,
    k: usize,
    at: crate::experiment::explain::At,
) -> Result<()> {
    let n = app.listed_events().len();
    if k == 0 || k > n {
        return Err(Error::Usage(match n {
            0 => format!("{}: run {run} has no forgetting event", path.display()),
            _ => format!(
                "{}: run {run} has {n} forgetting event{}; --event takes 1 to {n}",
                path.display(),
                if n == 1 { "" } else { "s" }
            ),
        }));
    }
    app.update(Action::Events);
    for _ in 1..k {
        app.update(Action::ScrollDown);
    }
    app.update(Action::Select);
    if at == crate::experiment::explain::At::Drop {
        app.update(Action::EventMoment);
    }
    Ok(())
}

/// Opens the lab following a lesson in the terminal.
pub fn run_lesson(lesson: crate::lesson::Lesson, present: bool) -> Result<()> {
    hangup::watch();
    run_app(App::following_lesson(lesson, Budget::Clock(app::SLICE))?.with_present(present))
}

/// Runs a prepared app in the terminal (the lab, or a lesson).
pub fn run_app(app: App) -> Result<()> {
    let mut app = app.with_color(color_wanted());
    in_terminal(|terminal, events, area| {
        app.update(Action::Resize(area.width, area.height));
        event_loop(terminal, &mut app, events)
    })
}

/// Colours unless `NO_COLOR` is set (and not empty).
pub(crate) fn color_wanted() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

/// Takes the terminal (raw mode, the alternate screen, the signals handled), runs `run` on it
/// with the area drawn, and gives the terminal back on every way out.
pub(crate) fn in_terminal(
    run: impl FnOnce(&mut terminal::LabTerminal, &mut terminal::TerminalEvents, ratatui::layout::Rect) -> Result<()>,
) -> Result<()> {
    // The terminal went while the lab was being prepared (a replay, a lesson's first step).
    if let Some(signal) = crate::interrupt::ending() {
        return Err(Error::Signal(signal));
    }
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        return Err(Error::Usage(
            "the lab needs a terminal; `cll run SCENARIO` prints a run's results, `cll replay SCRIPT` renders frames"
                .into(),
        ));
    }
    hangup::watch();
    let mut events = terminal::TerminalEvents::install().map_err(Error::io("handling signals"))?;
    crate::interrupt::set_terminal_owned(true);
    let opened = crossterm::terminal::size().map_err(Error::io("reading the terminal's size")).and_then(|(w, h)| {
        let area = drawn_area(w, h);
        let options = ratatui::TerminalOptions { viewport: ratatui::Viewport::Fixed(area) };
        Ok((terminal::open(options).map_err(Error::io("opening the terminal"))?, area))
    });
    let (mut terminal, area) = match opened {
        Ok(opened) => opened,
        Err(e) => return ended(Err(e), terminal::restore()),
    };
    let result = crossterm::execute!(std::io::stdout(), crossterm::terminal::EnterAlternateScreen)
        .map_err(Error::io("opening the terminal"))
        .and_then(|()| run(&mut terminal, &mut events, area));
    let restored = terminal::restore();
    drop(terminal);
    crate::interrupt::set_terminal_owned(false);
    ended(result, restored)
}

/// How the lab ended: a signal, or the terminal gone (exit 129, as a hang-up) before anything
/// else; a failure to restore a terminal still there is reported after a clean quit.
fn ended(result: Result<()>, restored: std::io::Result<()>) -> Result<()> {
    if let Some(signal) = crate::interrupt::ending() {
        return Err(Error::Signal(signal));
    }
    match result {
        // Reading or writing the terminal failed: it is as good as gone.
        Err(e @ Error::Io { .. }) => {
            let _ = writeln!(std::io::stderr(), "error: {e}");
            Err(Error::Signal(signal_hook::consts::SIGHUP))
        }
        Err(e) => Err(e),
        Ok(()) => restored.map_err(Error::io("restoring the terminal")),
    }
}
