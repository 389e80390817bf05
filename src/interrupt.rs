//! What an interrupted command leaves behind: nothing half written. Files being written whole
//! are temporary files until they are put in place; when a signal ends a command (INT, TERM,
//! HUP), the temporary files still open are removed before the process exits with 128 + the
//! signal. The lab, which owns the terminal, handles those signals itself and is left alone.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

static OPEN: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static TERMINAL_OWNED: AtomicBool = AtomicBool::new(false);

/// A temporary file on the list of those removed if a signal ends the command; dropping it
/// takes the file off the list (it was put in place, or removed).
pub struct Registered(PathBuf);

impl Registered {
    pub fn new(path: PathBuf) -> Self {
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

/// From now on, a signal that ends the command removes its temporary files first.
pub fn install() -> std::io::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::spawn(move || {
        for signal in signals.forever() {
            if TERMINAL_OWNED.load(Ordering::SeqCst) {
                continue;
            }
            if let Ok(open) = OPEN.lock() {
                for path in open.iter() {
                    let _ = std::fs::remove_file(path);
                }
            }
            std::process::exit(128 + signal);
        }
    });
    Ok(())
}
