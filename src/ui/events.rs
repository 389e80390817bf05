//! Where the lab's event loop gets its input: the terminal's keys and the signals sent to the
//! process, or a test's list of events.

use std::time::Duration;

use crossterm::event::Event;

/// What the process was asked to do from outside the lab.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Request {
    /// End, restoring the terminal; the exit status is 128 + the signal's number.
    End(i32),
    /// Stop until continued.
    Suspend,
}

/// Where the loop's events come from: the terminal, or a test's list.
pub trait Events {
    /// The next event, waiting at most `timeout`.
    fn next(&mut self, timeout: Duration) -> std::io::Result<Option<Event>>;

    /// A request from outside the lab (a signal), if one came.
    fn request(&mut self) -> Option<Request> {
        None
    }

    /// Gives the terminal back until the process is continued.
    fn suspend(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}
