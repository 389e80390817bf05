//! The command line: clap definitions and dispatch to the drivers. No logic beyond that: what
//! a command computes, decides and prints lives with the code it describes.

use std::io::{IsTerminal, Write};

use clap::CommandFactory;
use std::path::Path;

mod args;
mod entry;
mod generated;
mod output;

pub use args::{CheckCommand, Choices, Cli, Command, Common, LabChoices, LimitOptions};
pub use entry::main;
use output::write_out;
pub(crate) use output::{ClosedStdout, parse_failure, print_error, warn};

use crate::error::{Error, Result};
use crate::experiment::{atlas, batch, check, explain, outcome, report_command, sweep};
use crate::limits::Limits;
use crate::replay::command::{WalkthroughOptions, walkthrough_command};
use crate::scenario::Registry;
use crate::ui::TuiOptions;

/// Runs one command line on the domains of `registry`; output goes to `out`. Each command's
/// options become the options value of the code that carries it out, which decides everything
/// else.
pub fn run(cli: Cli, registry: &Registry, out: &mut impl Write) -> Result<()> {
    match cli.command {
        None => match cli.scenario.clone().and_then(|w| mistyped_command(registry, &[w])) {
            Some(message) => Err(Error::Usage(message)),
            None => crate::ui::open_tui(
                registry,
                TuiOptions { scenario: cli.scenario, ..lab_options(&cli.choices, cli.limits.limits()) },
            ),
        },
        Some(Command::Tui { scenario, choices, from, run, line, event, at, subtask, layer, dedupe, limits }) => {
            crate::ui::open_tui(
                registry,
                TuiOptions {
                    scenario,
                    from,
                    run,
                    line,
                    event,
                    at,
                    subtask,
                    layer,
                    dedupe,
                    ..lab_options(&choices, limits.limits())
                },
            )
        }
        Some(Command::Run { scenario, choices, episodes, format, limits }) => outcome::run_command(
            registry,
            &outcome::RunOptions { scenario, overrides: choices.overrides(episodes, limits.limits()), format },
            out,
        ),
        Some(Command::Batch { scenario, runs, out: file, choices, episodes, jobs, shard, resume, limits }) => {
            batch::batch_command(
                registry,
                &batch::BatchCommand {
                    scenario,
                    overrides: choices.overrides(episodes, limits.limits()),
                    options: batch::BatchOptions { runs, running: running(jobs, shard, resume) },
                    out: file,
                },
            )
        }
        Some(Command::Sweep {
            target,
            grid,
            point,
            runs,
            out: dir,
            choices,
            episodes,
            jobs,
            shard,
            resume,
            slurm,
            table,
            format,
            array_size,
            limits,
        }) => sweep::sweep_command(
            registry,
            &sweep::SweepCommand {
                request: sweep::Request {
                    target,
                    grid,
                    beside: point.into_iter().map(|p| p.0).collect(),
                    runs,
                    out: dir,
                    overrides: choices.overrides(episodes, limits.limits()),
                },
                running: running(jobs, shard, resume),
                table,
                format,
                slurm,
                array_size,
            },
            out,
        ),
        Some(Command::Report { files, format, figures, curves, force, dedupe, bootstrap }) => {
            report_command::report_command(
                registry,
                &report_command::ReportOptions {
                    files,
                    format,
                    figures,
                    curves,
                    replace: replace(force),
                    dedupe,
                    bootstrap,
                    to_terminal: std::io::stdout().is_terminal(),
                },
                out,
            )
        }
        Some(Command::Walkthrough {
            name,
            headless,
            out: dir,
            force,
            size,
            check,
            present,
            handout,
            student,
            list,
            limits,
        }) => walkthrough_command(
            &WalkthroughOptions {
                name,
                headless,
                dir,
                replace: replace(force),
                size,
                check,
                present,
                handout,
                student,
                list,
                limits: limits.limits(),
            },
            out,
        ),
        Some(Command::Atlas { files, subtask, layer, at, format, figure, force, dedupe, jobs, limits }) => {
            atlas::atlas_command(
                registry,
                &atlas::AtlasOptions {
                    files,
                    request: atlas::Request {
                        subtask,
                        layer,
                        at,
                        threads: jobs.map(|j| j as usize),
                        limits: limits.limits(),
                    },
                    format,
                    figure,
                    replace: replace(force),
                    dedupe,
                },
                out,
            )
        }
        Some(Command::Explain {
            scenario,
            choices,
            episodes,
            from,
            run,
            line,
            subtask,
            layer,
            event,
            pair,
            at,
            format,
            limits,
        }) => explain::explain_command(
            registry,
            &explain::ExplainOptions {
                scenario,
                overrides: choices.overrides(episodes, limits.limits()),
                from,
                run,
                line,
                request: explain::Request { subtask, layer, event, pair: None, at },
                pair,
                format,
            },
            out,
        ),
        Some(Command::Replay { script, size, out: dir, ansi, cast, force, limits }) => {
            let options = crate::replay::Outputs {
                size,
                dir: dir.map(Into::into),
                ansi,
                cast: cast.map(Into::into),
                replace: replace(force),
                limits: limits.limits(),
            };
            crate::replay::replay_file(registry, Path::new(&script), &options, out)
        }
        Some(Command::Bench { ui: true, .. }) => crate::ui::bench::bench_command(out),
        Some(Command::Bench { episodes, full, scenarios, runs, profile, .. }) => {
            let workload = crate::experiment::bench::ScenarioWorkload { sources: scenarios, runs, profile };
            crate::experiment::bench::bench_command(episodes, full, &workload, out)
        }
        Some(Command::Check { what }) => run_check(what, out),
        Some(Command::Completions { shell }) => {
            let names = generated::Names {
                scenarios: registry.names(),
                lessons: crate::lesson::BUILTIN_LESSONS.iter().map(|(name, _)| *name).collect(),
            };
            write_out(out, &generated::completions(shell, Cli::command(), &names)?)
        }
        Some(Command::Man { command }) => write_out(out, &generated::man_page(Cli::command(), &command)?),
        Some(Command::Scenarios { name, file }) => registry.scenarios_command(name.as_deref(), file.as_deref(), out),
    }
}

fn run_check(what: CheckCommand, out: &mut impl Write) -> Result<()> {
    match what {
        CheckCommand::Policies { episodes, seed } => check::policies_command(episodes, seed, out),
        CheckCommand::Reference { runs, episodes, profile, configs, seed } => {
            check::reference_command(&check::ReferenceOptions { runs, episodes, profile, configs, seed }, out)
        }
        CheckCommand::Forgetting { file, series, force, format } => {
            check::forgetting_command(&check::ForgettingOptions { file, series, replace: replace(force), format }, out)
        }
    }
}

/// A first word that is neither a command, a scenario nor a file but close to a command's name
/// is taken for a mistyped command: the message saying so. `main` asks before parsing, so that
/// `cll bach lotz-8 --runs 3` gets it rather than clap's complaint about the words after; and a
/// word close to nothing that other words follow (`cll frobnicate lotz-8`) is named with the
/// commands, as no scenario of the lab takes further words.
pub(crate) fn mistyped_command(registry: &Registry, words: &[String]) -> Option<String> {
    let word = words.first()?;
    if word.starts_with('-') || registry.scenario(word).is_some() || Path::new(word).exists() {
        return None;
    }
    let command = Cli::command();
    let names: Vec<&str> = command.get_subcommands().map(|c| c.get_name()).collect();
    // `help` is clap's own command (`cll help run`), never among the ones defined; clap names a
    // mistyped command after it without a guess.
    if word == "help" {
        let next = words.get(1).filter(|w| !w.starts_with('-') && !names.contains(&w.as_str()))?;
        let closest = crate::named::closest(next, names.iter().copied())?;
        let shown = crate::text::one_line(next);
        return Some(format!("help: no command {shown:?}; did you mean `cll help {closest}`?"));
    }
    if names.contains(&word.as_str()) {
        return None;
    }
    let shown = crate::text::one_line(word);
    if let Some(closest) = crate::named::closest(word, names.iter().copied()) {
        return Some(format!("{shown}: no such command, scenario or file; did you mean `cll {closest}`?"));
    }
    if words.get(1).is_none_or(|next| next.starts_with('-')) {
        return None;
    }
    let scenario = crate::named::did_you_mean(word, registry.names()).map(|d| format!("; {d}")).unwrap_or_default();
    Some(format!("{shown}: no such command, scenario or file{scenario} (commands: {})", names.join(", ")))
}

/// The option a word names, long (`--seed`, `--seed=5`) or short (`-s`), and whether its value
/// is in the word itself.
fn option_named(word: &str) -> Option<(Result<&str, char>, bool)> {
    if let Some(long) = word.strip_prefix("--").filter(|l| !l.is_empty()) {
        return Some(match long.split_once('=') {
            Some((name, _)) => (Ok(name), true),
            None => (Ok(long), false),
        });
    }
    let mut short = word.strip_prefix('-')?.chars();
    short.next().map(|c| (Err(c), short.next().is_some()))
}

/// Whether `arg` is the option `name`.
fn is_option(arg: &clap::Arg, name: Result<&str, char>) -> bool {
    match name {
        Ok(long) => arg.get_long() == Some(long),
        Err(short) => arg.get_short() == Some(short),
    }
}

/// Options written before a command's name (`cll --seed 5 run lotz-8`) are the lab's, which
/// takes no command after them, and clap's complaint names the wrong word: the message saying
/// where they go instead, with the line as it would run. `--help` and `--version` keep clap's
/// answer.
pub(crate) fn options_before_command(words: &[String]) -> Option<String> {
    let command = Cli::command();
    let names: Vec<&str> = command.get_subcommands().map(|c| c.get_name()).collect();
    // A value follows its option's word unless the word holds it.
    let takes_value = |word: &str| {
        option_named(word).is_some_and(|(name, inline)| {
            !inline && command.get_arguments().any(|a| is_option(a, name) && a.get_action().takes_values())
        })
    };
    // The first word that is neither an option nor an option's value.
    let mut at = 0;
    while let Some(word) = words.get(at) {
        if word == "--" || !word.starts_with('-') {
            break;
        }
        at += if takes_value(word) { 2 } else { 1 };
    }
    // clap's own `help` (`cll --seed 3 help run`) takes no options either.
    let is_command = |w: &String| names.contains(&w.as_str()) || w == "help";
    if at == 0 || !words.get(at).is_some_and(is_command) {
        return None;
    }
    let (before, after) = words.split_at(at);
    let (name, rest) = after.split_first()?;
    let asks_for_help = |w: &String| matches!(w.as_str(), "-h" | "--help" | "-V" | "--version");
    if before.iter().any(asks_for_help) {
        return None;
    }
    if Path::new(name).exists() {
        return None;
    }
    let shown = |ws: &[String]| ws.iter().map(|w| crate::text::one_line(w)).collect::<Vec<_>>().join(" ");
    let options = shown(before);
    if name == "help" {
        return Some(format!("{options}: `cll help` takes no options: `cll {}`", shown(after)));
    }
    let sub = command.find_subcommand(name)?;
    let option_of = |word: &str| option_named(word).is_some_and(|(n, _)| sub.get_arguments().any(|a| is_option(a, n)));
    if let Some(foreign) = before.iter().find(|w| w.starts_with('-') && !option_of(w)) {
        let shown = crate::text::one_line(foreign);
        return Some(format!("{shown} is an option of the lab (`cll [OPTIONS] [SCENARIO]`), not of `cll {name}`"));
    }
    let line = [name.clone()].iter().chain(before).chain(rest).cloned().collect::<Vec<_>>();
    Some(format!("{options}: options of `cll {name}` come after its name: `cll {}`", shown(&line)))
}

/// The lab's choices as the options of `cll tui`.
fn lab_options(choices: &LabChoices, limits: Limits) -> TuiOptions {
    TuiOptions {
        overrides: choices.common.overrides(None, choices.episodes, limits),
        memory: choices.memory,
        ..TuiOptions::default()
    }
}

fn running(jobs: Option<u64>, shard: Option<batch::Shard>, resume: bool) -> batch::Running {
    batch::Running { jobs: jobs.map(|j| j as usize), shard, resume }
}

fn replace(force: bool) -> crate::fsio::Replace {
    if force { crate::fsio::Replace::Yes } else { crate::fsio::Replace::No }
}
