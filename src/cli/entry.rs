//! The command line's entry: parse, run on a registry's domains, map errors to exit codes.
//! The `cll` binary calls it with the built-in domains; a program with domains of its own
//! calls it with its registry.

use std::process::ExitCode;

use clap::Parser;

use super::{Cli, ClosedStdout, mistyped_command, options_before_command, parse_failure, print_error, run, warn};
use crate::scenario::Registry;

/// Runs the process's command line on `registry`'s domains. `stdout_closed`: whether stdout was
/// closed when the process began (what the command prints would vanish: a failed write).
pub fn main(registry: &Registry, stdout_closed: bool) -> ExitCode {
    // Usage errors exit with 2, --help and --version with 0 (or 1 if they cannot be written).
    // Bounded: the checks read the words up to the first command's name.
    let words: Vec<String> = std::env::args_os().skip(1).map_while(|w| w.into_string().ok()).take(64).collect();
    if let Some(message) = mistyped_command(registry, &words).or_else(|| options_before_command(&words)) {
        warn(&format!("error: {message}"));
        return ExitCode::from(2);
    }
    let closed = stdout_closed;
    if closed {
        crate::fsio::note_stdout_closed();
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if closed => return ExitCode::from(parse_failure(e, &mut ClosedStdout)),
        Err(e) => return ExitCode::from(parse_failure(e, &mut std::io::stdout().lock())),
    };
    if let Err(e) = crate::interrupt::install() {
        warn(&format!("warning: signals: {e}"));
    }
    let result =
        if closed { run(cli, registry, &mut ClosedStdout) } else { run(cli, registry, &mut std::io::stdout().lock()) };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of the output stopped reading (`cll man | head -1`).
        Err(e) if e.is_output_reader_gone() => ExitCode::SUCCESS,
        Err(e) => {
            print_error(&e);
            ExitCode::from(e.exit_code())
        }
    }
}
