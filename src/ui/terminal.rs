//! The lab's terminal: raw mode and the alternate screen while it runs, the user's terminal
//! back on every way out. A signal that would end the process (TERM, HUP, INT, QUIT, USR1, ...) ends the lab
//! first; a stop (TSTP, or Ctrl-Z, which raw mode delivers as a key) gives the terminal back
//! until the shell continues the process, then the lab redraws whole.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use signal_hook::consts::{
    SIGALRM, SIGHUP, SIGINT, SIGPROF, SIGQUIT, SIGSYS, SIGTERM, SIGTSTP, SIGUSR1, SIGUSR2, SIGVTALRM, SIGXCPU, SIGXFSZ,
};

use super::events::{Events, Request};

/// Signals whose default action ends the process and that a handler may catch (SIGKILL cannot
/// be, and faults such as SIGSEGV must not be).
const ENDING: [i32; 12] =
    [SIGTERM, SIGHUP, SIGINT, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF, SIGSYS];

/// The terminal's events, with the signals that arrived since the last look.
pub struct TerminalEvents {
    ended_by: Arc<AtomicUsize>,
    suspend: Arc<AtomicBool>,
}

impl TerminalEvents {
    /// Handles the signals from now on (the handlers only set flags the loop reads).
    pub fn install() -> std::io::Result<Self> {
        let ended_by = Arc::new(AtomicUsize::new(0));
        let suspend = Arc::new(AtomicBool::new(false));
        for signal in ENDING {
            signal_hook::flag::register_usize(signal, Arc::clone(&ended_by), signal as usize)?;
        }
        signal_hook::flag::register(SIGTSTP, Arc::clone(&suspend))?;
        Ok(Self { ended_by, suspend })
    }
}

impl Events for TerminalEvents {
    fn next(&mut self, timeout: Duration) -> std::io::Result<Option<Event>> {
        if self.request().is_some() || !crossterm::event::poll(timeout)? {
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

    fn request(&mut self) -> Option<Request> {
        match self.ended_by.load(Ordering::SeqCst) {
            0 if self.suspend.swap(false, Ordering::SeqCst) => Some(Request::Suspend),
            0 => None,
            signal => Some(Request::End(signal as i32)),
        }
    }

    fn suspend(&mut self) -> std::io::Result<()> {
        ratatui::try_restore()?;
        crossterm::execute!(std::io::stdout(), crossterm::cursor::Show)?;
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
