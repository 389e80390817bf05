//! The terminal going away: its window closed, its tmux session killed, its ssh connection
//! dropped. Its input then reads as ended, at once and forever, and crossterm, which reads on
//! until a key comes, would spin on it without end, and with it the loop that looks at signals.
//! So the lab asks the kernel first: it waits for input with `poll` itself and lets crossterm
//! read only a terminal that is still there. Should the terminal go while crossterm reads all
//! the same, a watch ends the process as a hang-up would (exit 129) a moment later.

use std::io::IsTerminal;
use std::os::fd::AsFd;
use std::sync::Once;
use std::time::Duration;

use rustix::event::{PollFd, PollFlags, Timespec, poll};
use rustix::io::Errno;
use signal_hook::consts::SIGHUP;

/// How long the lab has to end itself once its terminal has gone, before the watch ends the
/// process: the lab notices within a slice; only a read already begun is cut short.
const GRACE: Duration = Duration::from_millis(500);

/// What a wait for the terminal's input found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Input {
    /// Bytes to read.
    Ready,
    /// Nothing yet (the time passed, or a signal came).
    Nothing,
    /// The terminal has gone: hung up, or its input closed.
    Gone,
}

/// The readiness `poll` reports for a terminal that has gone (asked for or not).
fn gone(revents: PollFlags) -> bool {
    revents.intersects(PollFlags::HUP | PollFlags::ERR | PollFlags::NVAL)
}

/// Waits at most `timeout` for the terminal's input (standard input, which the lab reads).
pub(crate) fn wait_for_input(timeout: Duration) -> std::io::Result<Input> {
    let stdin = std::io::stdin();
    let mut fds = [PollFd::from_borrowed_fd(stdin.as_fd(), PollFlags::IN)];
    let timeout = Timespec::try_from(timeout).map_err(std::io::Error::other)?;
    match poll(&mut fds, Some(&timeout)) {
        Ok(0) | Err(Errno::INTR) => Ok(Input::Nothing),
        Ok(_) if gone(fds[0].revents()) => Ok(Input::Gone),
        Ok(_) => Ok(Input::Ready),
        Err(e) => Err(e.into()),
    }
}

/// Watches the terminal from now on (once per process, and only when standard input is one):
/// when it goes, the lab is ended as by a hang-up ([`crate::interrupt::end_as`]), and if it
/// has not ended itself after [`GRACE`], the process exits with 129.
pub(crate) fn watch() {
    static STARTED: Once = Once::new();
    if !std::io::stdin().is_terminal() {
        return;
    }
    STARTED.call_once(|| {
        let _ = std::thread::Builder::new().name("terminal watch".into()).spawn(|| {
            if wait_until_gone() {
                crate::interrupt::end_as(SIGHUP);
                std::thread::sleep(GRACE);
                crate::interrupt::exit_now(crate::interrupt::ending().unwrap_or(SIGHUP));
            }
        });
    });
}

/// Blocks until the terminal's input has gone (true), or `poll` cannot watch it (false).
fn wait_until_gone() -> bool {
    let stdin = std::io::stdin();
    loop {
        // No readiness asked for: `poll` returns only when the terminal hangs up or fails.
        let mut fds = [PollFd::from_borrowed_fd(stdin.as_fd(), PollFlags::empty())];
        match poll(&mut fds, None) {
            Ok(_) if gone(fds[0].revents()) => return true,
            Err(Errno::INTR) => {}
            // Nothing asked for was reported: not to be asked again at once.
            Ok(_) => std::thread::sleep(Duration::from_millis(50)),
            Err(_) => return false,
        }
    }
}
