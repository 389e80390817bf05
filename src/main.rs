//! The `cll` binary: parse the command line, run it, map errors to exit codes.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // clap prints usage errors itself and exits with 2 (0 for --help and --version).
    if let Some(message) =
        std::env::args_os().nth(1).and_then(|w| w.into_string().ok()).and_then(|w| cll_lab::cli::mistyped_command(&w))
    {
        cll_lab::cli::warn(&format!("error: {message}"));
        return ExitCode::from(2);
    }
    let cli = cll_lab::cli::Cli::parse();
    if let Err(e) = cll_lab::interrupt::install() {
        cll_lab::cli::warn(&format!("warning: signals: {e}"));
    }
    let mut stdout = std::io::stdout().lock();
    match cll_lab::cli::run(cli, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        Err(cll_lab::Error::Io { source, .. }) if source.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            cll_lab::cli::warn(&format!("error: {e}"));
            ExitCode::from(e.exit_code())
        }
    }
}
