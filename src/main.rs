//! The `cll` binary: parse the command line, run it, map errors to exit codes.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Parser;

fn main() -> ExitCode {
    // Usage errors exit with 2, --help and --version with 0 (or 1 if they cannot be written).
    if let Some(message) =
        std::env::args_os().nth(1).and_then(|w| w.into_string().ok()).and_then(|w| cll_lab::cli::mistyped_command(&w))
    {
        cll_lab::cli::warn(&format!("error: {message}"));
        return ExitCode::from(2);
    }
    let closed = STDOUT_CLOSED_AT_START.load(Ordering::Relaxed);
    if closed {
        cll_lab::fsio::note_stdout_closed();
    }
    let cli = match cll_lab::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if closed => return ExitCode::from(cll_lab::cli::parse_failure(e, &mut cll_lab::cli::ClosedStdout)),
        Err(e) => return ExitCode::from(cll_lab::cli::parse_failure(e, &mut std::io::stdout().lock())),
    };
    if let Err(e) = cll_lab::interrupt::install() {
        cll_lab::cli::warn(&format!("warning: signals: {e}"));
    }
    let result = if closed {
        cll_lab::cli::run(cli, &mut cll_lab::cli::ClosedStdout)
    } else {
        cll_lab::cli::run(cli, &mut std::io::stdout().lock())
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of the output stopped reading (`cll man | head -1`).
        Err(e) if e.is_output_reader_gone() => ExitCode::SUCCESS,
        Err(e) => {
            cll_lab::cli::print_error(&e);
            ExitCode::from(e.exit_code())
        }
    }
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
