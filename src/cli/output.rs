//! What the command line prints besides a command's own output: warnings and errors on stderr,
//! clap's answers, and the stand-in for a stdout that was closed when the process began.

use std::io::{IsTerminal, Write};

use super::args::Cli;
use crate::error::Error;

pub(crate) use crate::fsio::warn;
pub(super) use crate::fsio::write_out;

/// An error on stderr: one `error: ` line per problem.
pub(crate) fn print_error(error: &Error) {
    for line in error.lines() {
        warn(&format!("error: {line}"));
    }
}

/// clap's answer to a command line it does not run; returns the exit code. Help and version go
/// to `out` as any output does (a failed write is exit 1). A usage error goes to stderr, and if
/// an argument holds a control character (a newline could forge a line of its own, an escape
/// would reach the terminal raw) it is the error of the same command line with those
/// characters replaced.
pub(crate) fn parse_failure(error: clap::Error, out: &mut impl Write) -> u8 {
    if !error.use_stderr() {
        let help = error.render();
        // Styled as clap styles it: on a terminal, unless NO_COLOR asks for none.
        let styled = std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
        let text = if styled { help.ansi().to_string() } else { help.to_string() };
        return match write_out(out, &text) {
            Err(e) if !e.is_output_reader_gone() => {
                print_error(&e);
                e.exit_code()
            }
            _ => 0,
        };
    }
    let code = u8::try_from(error.exit_code()).unwrap_or(2);
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let cleaned: Vec<String> = args.iter().map(|a| crate::text::clean(&a.to_string_lossy())).collect();
    if args.iter().zip(&cleaned).all(|(a, c)| a.to_str() == Some(c.as_str())) {
        let _ = error.print();
        return code;
    }
    match <Cli as clap::Parser>::try_parse_from(&cleaned) {
        Err(shown) => {
            let _ = shown.print();
        }
        // Only the replaced characters made it wrong (bytes that are not UTF-8): its own
        // message, every line cleaned.
        Ok(_) => error.render().to_string().lines().for_each(warn),
    }
    code
}

/// The output stream of a process whose stdout was closed when it began (`cll man >&-`):
/// every write fails, as one to a full disk does, and the command exits 1.
pub(crate) struct ClosedStdout;

impl Write for ClosedStdout {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(crate::fsio::closed_stdout_error())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}
