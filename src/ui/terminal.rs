//! The lab's terminal: raw mode and the alternate screen while it runs, the user's terminal
//! back on every way out. A signal that would end the process (TERM, HUP, INT, QUIT, USR1, ...) ends the lab
//! first; so does the terminal going away ([`super::hangup`]), or failing to take a frame: as
//! a hang-up, exit 129. A stop (TSTP, or Ctrl-Z, which raw mode delivers as a key) gives the
//! terminal back until the shell continues the process, then the lab redraws whole.

use std::io::Write;
use std::sync::Arc;
use std::sync::Once;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use signal_hook::consts::{
    SIGALRM, SIGHUP, SIGINT, SIGPROF, SIGQUIT, SIGSYS, SIGTERM, SIGTSTP, SIGUSR1, SIGUSR2, SIGVTALRM, SIGXCPU, SIGXFSZ,
};

use super::events::{Events, Request};
use super::hangup::{Input, wait_for_input};

/// Signals whose default action ends the process and that a handler may catch (SIGKILL cannot
/// be, and faults such as SIGSEGV must not be).
const ENDING: [i32; 12] =
    [SIGTERM, SIGHUP, SIGINT, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF, SIGSYS];

/// The terminal's events, with the signals that arrived since the last look.
pub(crate) struct TerminalEvents {
    suspend: Arc<AtomicBool>,
}

impl TerminalEvents {
    /// Handles the signals from now on (the handlers only set flags the loop, and every long
    /// computation, reads: [`crate::interrupt::ending`]).
    pub(crate) fn install() -> std::io::Result<Self> {
        let suspend = Arc::new(AtomicBool::new(false));
        // A signal ignored when the lab began (`nohup`) stays ignored, as everywhere in `cll`.
        for signal in ENDING.into_iter().filter(|&s| !crate::interrupt::ignored_at_start(s)) {
            signal_hook::flag::register_usize(signal, crate::interrupt::ending_flag(), signal as usize)?;
        }
        signal_hook::flag::register(SIGTSTP, Arc::clone(&suspend))?;
        Ok(Self { suspend })
    }

    /// A request is waiting for the loop (looked at, not taken: the loop takes it).
    fn requested(&self) -> bool {
        crate::interrupt::is_ending() || self.suspend.load(Ordering::SeqCst)
    }

    /// An event crossterm has, without waiting; only asked while the terminal is there.
    fn read_ready(&mut self) -> std::io::Result<Option<Event>> {
        if !crossterm::event::poll(Duration::ZERO)? {
            return Ok(None);
        }
        let event = crossterm::event::read()?;
        if let Event::Key(KeyEvent { code: KeyCode::Char('z'), modifiers, .. }) = event
            && modifiers.contains(KeyModifiers::CONTROL)
        {
            self.suspend.store(true, Ordering::SeqCst);
            return Ok(None);
        }
        Ok(Some(event))
    }
}

/// The terminal has gone: the lab ends as on a hang-up.
fn gone() -> Option<Event> {
    crate::interrupt::end_as(SIGHUP);
    None
}

impl Events for TerminalEvents {
    fn next(&mut self, timeout: Duration) -> std::io::Result<Option<Event>> {
        if self.requested() {
            return Ok(None);
        }
        // Keys crossterm has read already come first (a paste is read at once, given one by one).
        if wait_for_input(Duration::ZERO)? == Input::Gone {
            return Ok(gone());
        }
        if let Some(event) = self.read_ready()? {
            return Ok(Some(event));
        }
        // A signal cuts the wait short; after it, crossterm is asked for a resize it may hold.
        if wait_for_input(timeout)? == Input::Gone {
            return Ok(gone());
        }
        if self.requested() {
            return Ok(None);
        }
        self.read_ready()
    }

    fn request(&mut self) -> Option<Request> {
        match crate::interrupt::ending() {
            None if self.suspend.swap(false, Ordering::SeqCst) => Some(Request::Suspend),
            None => None,
            Some(signal) => Some(Request::End(signal)),
        }
    }

    fn suspend(&mut self) -> std::io::Result<()> {
        restore()?;
        // The default action of SIGTSTP: stop here until SIGCONT.
        signal_hook::low_level::emulate_default_handler(SIGTSTP)?;
        crossterm::terminal::enable_raw_mode()?;
        crossterm::execute!(
            std::io::stdout(),
            crossterm::terminal::EnterAlternateScreen,
            crossterm::terminal::Clear(crossterm::terminal::ClearType::All),
            crossterm::cursor::Hide
        )
    }
}

/// Where the lab's frames go: standard output while the terminal takes them. The first write
/// it refuses (it went away) ends the lab as a hang-up, and from then on output is dropped:
/// no one is there to read it, and a failing write would only fail the frame, and the cursor
/// shown at the end, once more.
pub(crate) struct TerminalOutput {
    failed: bool,
}

impl TerminalOutput {
    fn refused(&mut self, error: &std::io::Error) -> bool {
        if error.kind() == std::io::ErrorKind::Interrupted {
            return false;
        }
        self.failed = true;
        crate::interrupt::end_as(SIGHUP);
        true
    }
}

impl Write for TerminalOutput {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.failed {
            return Ok(buf.len());
        }
        match std::io::stdout().write(buf) {
            Err(e) if self.refused(&e) => Ok(buf.len()),
            other => other,
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if self.failed {
            return Ok(());
        }
        match std::io::stdout().flush() {
            Err(e) if self.refused(&e) => Ok(()),
            other => other,
        }
    }
}

/// The lab's terminal, drawn on [`TerminalOutput`].
pub(crate) type LabTerminal = Terminal<CrosstermBackend<TerminalOutput>>;

/// Raw mode on, and a terminal over `options`, restored by a panic too (as `ratatui::try_init`,
/// whose restoring would report a failure on the terminal that just failed, and panic there).
pub(crate) fn open(options: ratatui::TerminalOptions) -> std::io::Result<LabTerminal> {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let _ = restore();
            hook(info);
        }));
    });
    crossterm::terminal::enable_raw_mode()?;
    Terminal::with_options(CrosstermBackend::new(TerminalOutput { failed: false }), options)
}

/// The user's terminal back: cooked mode, the main screen, the cursor shown. Each is tried
/// whether or not the one before failed.
pub(crate) fn restore() -> std::io::Result<()> {
    let raw = crossterm::terminal::disable_raw_mode();
    let screen =
        crossterm::execute!(std::io::stdout(), crossterm::terminal::LeaveAlternateScreen, crossterm::cursor::Show);
    raw.and(screen)
}
