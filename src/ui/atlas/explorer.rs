//! The atlas screen and the runs it opens, driven together: the atlas is built on a worker
//! thread whose news (progress, the atlas) the screen takes as actions; Enter replays the
//! state's strongest run in slices, its progress on the screen, and opens it at its event with
//! the inspector on the state's pair; Backspace there comes back to the atlas as it was.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use crossterm::event::{Event, KeyEvent, KeyEventKind, KeyModifiers};
use ratatui::Frame;
use ratatui::Terminal;
use ratatui::backend::Backend;
use ratatui::layout::Rect;
use ratatui::widgets::Paragraph;

use super::view::{AtlasView, draw};
use super::{AtlasAction, AtlasScreen, BACK};
use crate::error::{Error, Result};
use crate::experiment::atlas::{self, Atlas, Heading, Prepared};
use crate::experiment::explain::At;
use crate::experiment::record::Pick;
use crate::ui::app::Overlay;
use crate::ui::keymap::Mode;
use crate::ui::{Action, App, Budget, Events, ViewModel};

/// How often the screen looks for the worker's news while it computes.
const POLL: Duration = Duration::from_millis(100);
/// How long the loop waits for a key when nothing is due.
const IDLE: Duration = Duration::from_millis(250);

/// The worker building the atlas: its news, and the flag that tells it to stop.
struct Worker {
    cancel: Arc<AtomicBool>,
    news: mpsc::Receiver<AtlasAction>,
}

impl Drop for Worker {
    /// A worker no longer listened to starts no other run.
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

/// Which run, at which event, a lab was opened for.
type Opened = (String, usize, usize);

/// A run being replayed to its end before it opens at its event.
struct Pending {
    app: App,
    path: PathBuf,
    run: u64,
    event: usize,
    at: At,
    agent: usize,
    state: u16,
    key: Opened,
}

/// The atlas screen, the worker behind it, and the run it opened.
pub struct Explorer {
    screen: AtlasScreen,
    worker: Option<Worker>,
    pending: Option<Pending>,
    run: Option<App>,
    /// What the run shown was opened for.
    shown: Option<Opened>,
    /// The run last opened, kept when Backspace came back, and what it was opened for.
    last: Option<(Opened, App)>,
    budget: Budget,
    /// The limits the records were read under, which a run opened is read under too.
    limits: crate::limits::Limits,
    /// The domains the records' scenarios were opened on, which a run opened is opened on too.
    registry: crate::scenario::Registry,
}

impl Explorer {
    /// The atlas of `prepared` built on a worker thread, its runs opened with `budget`.
    pub fn start(prepared: Prepared, budget: Budget) -> Result<Self> {
        let mut explorer = Self::new(prepared.heading().clone(), budget);
        explorer.limits = prepared.limits;
        explorer.registry = prepared.registry.clone();
        let cancel = Arc::new(AtomicBool::new(false));
        let (tell, news) = mpsc::channel();
        let stop = Arc::clone(&cancel);
        std::thread::Builder::new()
            .name("atlas".into())
            .spawn(move || {
                let told = tell.clone();
                let mut progress = |done, total, _steps, seconds| {
                    let _ = told.send(AtlasAction::Progress { done, total, seconds });
                };
                let built = prepared.build(&mut progress, &stop);
                let _ = tell.send(match built {
                    Ok(atlas) => AtlasAction::Built(Box::new(atlas)),
                    Err(e) => AtlasAction::Failed(e.to_string()),
                });
            })
            .map_err(|e| Error::Workers { context: "starting the atlas' worker".into(), source: Box::new(e) })?;
        explorer.worker = Some(Worker { cancel, news });
        Ok(explorer)
    }

    /// The screen of an atlas already built (no worker).
    pub fn built(heading: Heading, atlas: Atlas, budget: Budget) -> Self {
        let mut explorer = Self::new(heading, budget);
        explorer.screen.update(AtlasAction::Built(Box::new(atlas)));
        explorer
    }

    fn new(heading: Heading, budget: Budget) -> Self {
        Self {
            screen: AtlasScreen::new(heading),
            worker: None,
            pending: None,
            run: None,
            shown: None,
            last: None,
            budget,
            limits: crate::limits::Limits::default(),
            registry: crate::scenario::Registry::builtin(),
        }
    }

    pub(crate) fn with_color(mut self, color: bool) -> Self {
        self.screen = self.screen.with_color(color);
        self
    }

    pub fn screen(&self) -> &AtlasScreen {
        &self.screen
    }

    /// The run opened from the atlas, while it is shown.
    pub fn run(&self) -> Option<&App> {
        self.run.as_ref()
    }

    /// The atlas screen quit, or the run opened from it.
    pub fn quit(&self) -> bool {
        self.screen.quit() || self.run.as_ref().is_some_and(App::quit)
    }

    /// Takes one terminal event; true when it was a key or a resize that changed something.
    pub fn handle(&mut self, event: &Event) -> bool {
        match event {
            Event::Resize(w, h) => {
                self.screen.update(AtlasAction::Resize(*w, *h));
                for app in self.apps() {
                    app.update(Action::Resize(*w, *h));
                }
                true
            }
            Event::Key(key) => self.key(*key),
            _ => false,
        }
    }

    fn apps(&mut self) -> impl Iterator<Item = &mut App> {
        self.run
            .iter_mut()
            .chain(self.pending.iter_mut().map(|p| &mut p.app))
            .chain(self.last.iter_mut().map(|l| &mut l.1))
    }

    fn key(&mut self, key: KeyEvent) -> bool {
        if let Some(app) = &mut self.run {
            let plain = key.kind != KeyEventKind::Release && !key.modifiers.contains(KeyModifiers::CONTROL);
            // Backspace is the prompt's own key; elsewhere in the run it comes back to the atlas.
            if plain && key.code == BACK && matches!(app.mode(), Mode::Lab | Mode::List) {
                if let Some(app) = self.run.take() {
                    self.last = self.shown.take().map(|k| (k, app));
                }
                return true;
            }
            return match crate::ui::action_of(&Event::Key(key), app) {
                Some(action) => {
                    app.update(action);
                    true
                }
                None => false,
            };
        }
        let Some(action) = super::action_for(key) else { return false };
        self.screen.update(action);
        if self.screen.quit() {
            // Quits at once: the worker starts no other run, and is not waited for.
            self.worker = None;
        } else {
            self.take_open_request();
        }
        true
    }

    /// News of the worker, and an open request taken: work that never waits.
    pub fn take_news(&mut self) {
        let mut ended = false;
        if let Some(worker) = &self.worker {
            while let Ok(news) = worker.news.try_recv() {
                ended |= matches!(news, AtlasAction::Built(_) | AtlasAction::Failed(_));
                self.screen.update(news);
            }
        }
        if ended {
            self.worker = None;
        }
        self.take_open_request();
    }

    /// The engine's work due now: a slice of the replay that opens a run, or of the run's play.
    pub fn tick(&mut self, now: Instant) {
        if self.pending.is_some() {
            self.replay_slice();
        } else if let Some(app) = &mut self.run
            && app.wait(now) == Some(Duration::ZERO)
        {
            app.update(Action::Tick);
        }
    }

    /// How long the loop may wait for a key.
    pub(crate) fn wait(&self, now: Instant) -> Duration {
        if self.pending.is_some() {
            Duration::ZERO
        } else if let Some(app) = &self.run {
            app.wait(now).unwrap_or(IDLE)
        } else if self.worker.is_some() {
            POLL
        } else {
            IDLE
        }
    }

    /// Draws the run opened (with the way back) or the atlas screen.
    pub fn draw(&self, frame: &mut Frame<'_>) {
        match &self.run {
            Some(app) => {
                crate::ui::render::draw(frame, &ViewModel::build(app));
                let tag = " Backspace: atlas ";
                let area = frame.area();
                let width = tag.chars().count() as u16;
                if area.width > width + 4 && matches!(app.mode(), Mode::Lab | Mode::List) {
                    let at = Rect::new(area.width - width - 2, 0, width, 1);
                    frame.render_widget(Paragraph::new(tag), at);
                }
            }
            None => draw(frame, &AtlasView::build(&self.screen)),
        }
    }

    /// Enter on a state: its strongest run reopened (at once from the lab kept, if it is the
    /// one), or its replay begun.
    fn take_open_request(&mut self) {
        let Some(i) = self.screen.open_request() else { return };
        if self.pending.is_some() || self.run.is_some() {
            return;
        }
        let Some((atlas_at, state)) = self.screen.atlas().and_then(|a| a.states.get(i).map(|s| (a.at, s.clone())))
        else {
            return;
        };
        let m = &state.strongest;
        let key: Opened = (m.source.file.clone(), m.source.line, m.event);
        // The run kept from the last Backspace, still on its event's inspector: shown again.
        if let Some((kept, mut app)) = self.last.take()
            && kept == key
            && matches!(app.overlays().last(), Some(Overlay::Inspect { .. }))
        {
            let agent = agent_index(&app, &m.agent);
            select_pair(&mut app, agent, state.state);
            self.screen.update(AtlasAction::Opened);
            self.shown = Some(key);
            self.run = Some(app);
            return;
        }
        let path = PathBuf::from(&m.source.file);
        match crate::ui::reopened(&self.registry, &path, Pick::Line(m.source.line), &self.limits) {
            Err(e) => self.screen.update(AtlasAction::OpenFailed(format!("cannot open the run: {e}"))),
            Ok((app, run)) => {
                let mut app = app.with_budget(self.budget).with_color(self.screen.color());
                let (w, h) = self.screen.size();
                app.update(Action::Resize(w, h));
                let total = app.lead().setup().total_episodes();
                app.update(Action::Jump(total));
                let agent = agent_index(&app, &m.agent);
                self.screen.update(AtlasAction::Opening { done: 0, total });
                self.pending =
                    Some(Pending { app, path, run, event: m.event, at: atlas_at, agent, state: state.state, key });
            }
        }
    }

    /// One slice of the replay; at its end the run opens at its event.
    fn replay_slice(&mut self) {
        let Some(mut p) = self.pending.take() else { return };
        p.app.update(Action::Tick);
        let total = p.app.lead().setup().total_episodes();
        self.screen.update(AtlasAction::Opening { done: p.app.lead().moment().episode, total });
        if p.app.goal().is_some() {
            // Stopped by an ending signal: the loop ends the lab.
            if !crate::interrupt::is_ending() {
                self.pending = Some(p);
            }
            return;
        }
        match crate::ui::at_event(p.app, &p.path, p.run, p.event, p.at) {
            Err(e) => self.screen.update(AtlasAction::OpenFailed(format!("cannot open the run: {e}"))),
            Ok(mut app) => {
                select_pair(&mut app, p.agent, p.state);
                self.screen.update(AtlasAction::Opened);
                self.shown = Some(p.key);
                self.run = Some(app.with_budget(self.budget));
            }
        }
    }
}

/// An agent's index from the name the atlas gives it.
fn agent_index(app: &App, name: &str) -> usize {
    let names = &app.lead().snapshot().info.agent_names;
    names.iter().position(|n| n == name).or_else(|| name.parse().ok()).unwrap_or(0)
}

/// Moves the inspector's selection to the pair (agent, state), with the keys a user would press.
fn select_pair(app: &mut App, agent: usize, state: u16) {
    let Some(Overlay::Inspect { explained, selected, .. }) = app.overlays().last() else { return };
    let Some(target) = explained.pairs.iter().position(|p| (p.agent, p.state) == (agent, state)) else { return };
    let from = *selected;
    let (action, steps) =
        if target >= from { (Action::ScrollDown, target - from) } else { (Action::ScrollUp, from - target) };
    for _ in 0..steps {
        app.update(action);
    }
}

/// Draws, waits for input and does the work due, until the screen or the run opened quits.
pub(crate) fn explorer_loop<B: Backend>(
    terminal: &mut Terminal<B>,
    explorer: &mut Explorer,
    events: &mut impl Events,
) -> Result<()>
where
    B::Error: std::error::Error + Send + Sync + 'static,
{
    loop {
        if let Some(area) = crate::ui::take_request(terminal, events)? {
            explorer.handle(&Event::Resize(area.width, area.height));
        }
        explorer.take_news();
        terminal
            .draw(|frame| explorer.draw(frame))
            .map_err(|e| Error::io("drawing the lab")(std::io::Error::other(e)))?;
        if explorer.quit() {
            return Ok(());
        }
        let mut waited = explorer.wait(Instant::now());
        let mut answered = false;
        while let Some(mut event) = events.next(waited).map_err(Error::io("reading the terminal"))? {
            if let Event::Resize(w, h) = event {
                let (w, h) = crate::ui::resized(terminal, w, h)?;
                event = Event::Resize(w, h);
            }
            answered |= explorer.handle(&event);
            waited = Duration::ZERO;
            if explorer.quit() {
                break;
            }
        }
        // A key is answered with a frame before any more engine work.
        if !explorer.quit() && !answered {
            explorer.tick(Instant::now());
        }
    }
}

/// `cll tui --from FILE…` without `--run`: the atlas of the files' runs in the terminal. Every
/// check (the files, their records, the subtask and layer) is made before the terminal is taken.
pub fn run_atlas(
    registry: &crate::scenario::Registry,
    files: &[String],
    request: &atlas::Request,
    dedupe: bool,
) -> Result<()> {
    use std::io::Write;
    crate::ui::hangup::watch();
    let (records, warnings) = crate::experiment::record::read_records_within(files, dedupe, &request.limits)?;
    for warning in warnings {
        let _ = writeln!(std::io::stderr(), "warning: {warning}");
    }
    let prepared = atlas::prepare(registry, &records, request)?;
    crate::ui::in_terminal(move |terminal, events, area| {
        let mut explorer =
            Explorer::start(prepared, Budget::Clock(crate::ui::app::SLICE))?.with_color(crate::ui::color_wanted());
        explorer.handle(&Event::Resize(area.width, area.height));
        explorer_loop(terminal, &mut explorer, events)
    })
}
