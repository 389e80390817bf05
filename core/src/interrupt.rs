//! What an interrupted command leaves behind: nothing half written. Files being written whole
//! are temporary files until they are put in place; when a signal ends a command (INT, TERM,
//! HUP), the temporary files still open are removed before the process exits with 128 + the
//! signal. The lab, which owns the terminal, handles those signals itself and is left alone.
//!
//! The lab ends through [`ending`]: its signal handlers (and a terminal that went away) set it,
//! and every long computation it can start (a seek, a replay, a pair's history, a run to its
//! end) looks at it between episodes and stops early, so that the lab ends within a moment of
//! the signal, whatever it was doing. Nothing else sets it: a batch is ended by its signal's
//! default handling here, never cut short into a record.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock, Mutex};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

static OPEN: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static TERMINAL_OWNED: AtomicBool = AtomicBool::new(false);
/// The signal ending the lab (0: none yet); an `Arc` so that signal handlers can set it.
static ENDING: LazyLock<Arc<AtomicUsize>> = LazyLock::new(|| Arc::new(AtomicUsize::new(0)));

/// A temporary file on the list of those removed if a signal ends the command; dropping it
/// takes the file off the list (it was put in place, or removed).
pub(crate) struct Registered(PathBuf);

impl Registered {
    pub(crate) fn new(path: PathBuf) -> Self {
        if let Ok(mut open) = OPEN.lock() {
            open.push(path.clone());
        }
        Self(path)
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        if let Ok(mut open) = OPEN.lock() {
            open.retain(|p| *p != self.0);
        }
    }
}

/// The lab takes over these signals while it owns the terminal (it restores it first).
pub fn set_terminal_owned(owned: bool) {
    TERMINAL_OWNED.store(owned, Ordering::SeqCst);
}

/// The flag a signal handler sets to the signal's number to end the lab ([`ending`]).
pub fn ending_flag() -> Arc<AtomicUsize> {
    Arc::clone(&ENDING)
}

/// Ends the lab as `signal` would (the terminal went away: as a hang-up), unless a signal is
/// ending it already.
pub fn end_as(signal: i32) {
    let number = usize::try_from(signal).unwrap_or(0);
    let _ = ENDING.compare_exchange(0, number, Ordering::SeqCst, Ordering::SeqCst);
}

/// The signal ending the lab, once one came: long computations stop when this is some.
pub fn ending() -> Option<i32> {
    match ENDING.load(Ordering::SeqCst) {
        0 => None,
        signal => i32::try_from(signal).ok(),
    }
}

/// A signal is ending the lab: what is being computed is to stop at the next episode.
pub fn is_ending() -> bool {
    ENDING.load(Ordering::Relaxed) != 0
}

/// Removes the temporary files still open and exits with 128 + `signal`, from any thread.
pub fn exit_now(signal: i32) -> ! {
    if let Ok(open) = OPEN.lock() {
        for path in open.iter() {
            let _ = std::fs::remove_file(path);
        }
    }
    std::process::exit(128 + signal);
}

/// From now on, a signal that ends the command removes its temporary files first. A signal
/// ignored when the command began stays ignored (`nohup cll batch …` outlives its terminal).
pub fn install() -> std::io::Result<()> {
    let handled: Vec<i32> = [SIGINT, SIGTERM, SIGHUP].into_iter().filter(|&s| !ignored_at_start(s)).collect();
    let mut signals = signal_hook::iterator::Signals::new(handled)?;
    std::thread::spawn(move || {
        for signal in signals.forever() {
            if TERMINAL_OWNED.load(Ordering::SeqCst) {
                continue;
            }
            exit_now(signal);
        }
    });
    Ok(())
}

/// Whether `signal` is ignored by this process, as `nohup` (SIGHUP) or a shell's background job
/// (SIGINT) leave it: what the command found is kept, never handled. Read before any handler is
/// installed, from the kernel's `SigIgn` mask (Linux); elsewhere every signal counts as handled.
pub fn ignored_at_start(signal: i32) -> bool {
    use std::io::Read;
    let mut status = String::new();
    let read = std::fs::File::open("/proc/self/status").and_then(|f| f.take(64 * 1024).read_to_string(&mut status));
    if read.is_err() {
        return false;
    }
    let mask = status
        .lines()
        .find_map(|line| line.strip_prefix("SigIgn:"))
        .and_then(|hex| u64::from_str_radix(hex.trim(), 16).ok())
        .unwrap_or(0);
    (1..=64).contains(&signal) && mask & (1 << (signal - 1)) != 0
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_that_are_no_signal_are_never_ignored() {
        assert!(!super::ignored_at_start(0));
        assert!(!super::ignored_at_start(65));
        assert!(!super::ignored_at_start(-1));
    }
}
