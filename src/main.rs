//! The `cll` binary: the built-in domains handed to the command line ([`cll_lab::cli::main`]).

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

fn main() -> ExitCode {
    cll_lab::cli::main(&cll_lab::scenario::Registry::builtin(), STDOUT_CLOSED_AT_START.load(Ordering::Relaxed))
}

/// Whether stdout was closed when the process began (`cll man >&-`). The Rust runtime opens
/// `/dev/null` in place of a closed standard descriptor before `main` (so that no file the
/// command opens takes its number), and what the command prints would vanish with exit 0:
/// only code that runs before the runtime can tell, and then a write to stdout fails.
static STDOUT_CLOSED_AT_START: AtomicBool = AtomicBool::new(false);

/// Run by the C runtime before the Rust runtime starts.
#[cfg(target_os = "linux")]
extern "C" fn note_a_closed_stdout() {
    use std::os::fd::AsFd;
    /// EBADF, the same number on every Unix.
    const BAD_DESCRIPTOR: i32 = 9;
    // Copying a descriptor that is not open fails with EBADF; the copy is closed at once.
    let copied = std::io::stdout().as_fd().try_clone_to_owned();
    let closed = copied.is_err_and(|e| e.raw_os_error() == Some(BAD_DESCRIPTOR));
    STDOUT_CLOSED_AT_START.store(closed, Ordering::Relaxed);
}

// SAFETY: an entry of the ELF constructors' table, called once by the C runtime before `main`
// while the process has one thread; the function only copies and closes a descriptor and sets
// an atomic flag.
#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".init_array")]
static NOTE_A_CLOSED_STDOUT: extern "C" fn() = note_a_closed_stdout;
