//! The command line: clap definitions and dispatch to the drivers. No logic beyond that: what
//! a command computes, decides and prints lives with the code it describes.

use std::io::{IsTerminal, Write};

use clap::CommandFactory;
use std::path::Path;

mod args;
mod entry;
mod generated;
mod output;
mod tui;

pub use args::{
    BootstrapKind, CheckCommand, Choices, Cli, Command, Common, DEFAULT_SCENARIO, ExplainFormat, Format, LabChoices,
    ReportFormat,
};
pub use entry::main;
use output::write_out;
pub use output::{ClosedStdout, parse_failure, print_error, warn};

use crate::error::{Error, Result};
use crate::experiment::record::Pick;
use crate::experiment::{Outcome, atlas, batch, check, sweep};
use crate::lab::Lab;
use crate::scenario::{self, Overrides, Registry};

/// A value as indented JSON with a final newline.
fn pretty_json(value: &impl serde::Serialize) -> Result<String> {
    let mut json =
        serde_json::to_string_pretty(value).map_err(|e| Error::Failed(format!("cannot encode the output: {e}")))?;
    json.push('\n');
    Ok(json)
}

/// Runs one command line on the domains of `registry`; output goes to `out`.
pub fn run(cli: Cli, registry: &Registry, out: &mut impl Write) -> Result<()> {
    crate::limits::set(cli.limits.limits());
    match cli.command {
        None => {
            if let Some(message) = cli.scenario.as_deref().and_then(|w| mistyped_command(registry, w)) {
                return Err(Error::Usage(message));
            }
            tui(registry, cli.scenario.as_deref(), Some(&cli.choices))
        }
        Some(Command::Tui { scenario, choices, from, run, line, event, at, subtask, layer, dedupe }) => {
            let lab = tui::TuiChoices { from, run, line, event, at, subtask, layer, dedupe };
            if lab.from.is_empty() && !lab.is_bare() {
                lab.refused_without_from()
            } else if lab.from.is_empty() {
                tui(registry, scenario.as_deref(), Some(&choices))
            } else {
                lab.open()
            }
        }
        Some(Command::Run { scenario, choices, episodes, format }) => {
            let mut lab = Lab::open(registry, &scenario, &choices.overrides(episodes))?;
            lab.run_to_end();
            let outcome = Outcome::of(&lab);
            let text = match format {
                Format::Text => crate::text::printable(&outcome.to_text()),
                Format::Json => pretty_json(&outcome)?,
            };
            write_out(out, &text)
        }
        Some(Command::Batch { scenario, runs, out: file, choices, episodes, jobs, shard, resume }) => {
            let scenario_value = registry.open(&scenario, &choices.overrides(episodes))?;
            let options =
                batch::BatchOptions { runs, running: batch::Running { jobs: jobs.map(|j| j as usize), shard, resume } };
            let mut progress = crate::experiment::progress::Reporter::new(&scenario);
            let summary =
                batch::run_batch(&scenario_value, &options, Path::new(&file), &mut |done, total, steps, secs| {
                    progress.update(done, total, steps, secs)
                })?;
            progress.finish();
            warn(&format!("{file}: {}", summary.describe(&options, scenario_value.seed)));
            Ok(())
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
        }) => {
            let request = sweep::Request {
                target,
                grid,
                beside: point.into_iter().map(|p| p.0).collect(),
                runs,
                out: dir,
                overrides: choices.overrides(episodes),
            };
            let plan = sweep::Sweep::resolve(&request)?;
            if table {
                let table = sweep::sweep_table(&plan)?;
                return write_out(
                    out,
                    &match format {
                        ExplainFormat::Md => table.to_markdown(plan.manifest.runs),
                        ExplainFormat::Json => pretty_json(&table)?,
                    },
                );
            }
            if slurm {
                // The script first: a sweep it cannot be written for leaves nothing behind.
                let script = sweep::slurm_script(&plan, array_size)?;
                plan.write_manifest()?;
                return write_out(out, &script);
            }
            let options = batch::Running { jobs: jobs.map(|j| j as usize), shard, resume };
            let mut progress = crate::experiment::progress::Reporter::new(&format!("sweep {}", plan.dir.display()));
            let summary = sweep::run_sweep(&plan, &options, &mut |done, total, steps, secs| {
                progress.update(done, total, steps, secs)
            })?;
            progress.finish();
            warn(&format!("{}: {}", plan.dir.display(), summary.describe(&options)));
            Ok(())
        }
        Some(Command::Report { files, format, figures, curves, force, dedupe, bootstrap }) => {
            // A sweep's folder stands for its point files and shard files.
            let mut expanded = Vec::new();
            for f in files {
                let dir = Path::new(&f);
                if dir.join(sweep::MANIFEST).is_file() {
                    expanded.extend(sweep::batch_files(dir)?);
                } else {
                    expanded.push(f);
                }
            }
            let files = expanded;
            let (records, warnings) = crate::experiment::report::read_records(&files, dedupe)?;
            for warning in warnings {
                warn(&format!("warning: {warning}"));
            }
            let method = match bootstrap {
                BootstrapKind::Bca => crate::metrics::stats::BootstrapMethod::Bca,
                BootstrapKind::Percentile => crate::metrics::stats::BootstrapMethod::Percentile,
            };
            let report = crate::experiment::report::build_with(&records, method);
            let inputs: Vec<&Path> = files.iter().map(Path::new).collect();
            if let Some(dir) = figures {
                crate::experiment::figures::write_all(&report, Path::new(&dir), replace(force), &inputs)?;
            }
            if let Some(dir) = curves {
                let written = report.write_curves(Path::new(&dir), replace(force), &inputs)?;
                // A condition whose runs ran different lengths (a layer halted early) has no
                // run-averaged curve: say so rather than write nothing in silence.
                for c in report.conditions.iter().filter(|c| c.layer_curves().is_none()) {
                    warn(&format!(
                        "warning: {}: no curves written: its runs ran different numbers of episodes (a layer halted early)",
                        crate::text::clean(&c.condition.label())
                    ));
                }
                if written.is_empty() {
                    warn(&format!("warning: {dir}: no condition has a run-averaged curve; nothing written"));
                }
            }
            // JSON escapes control characters itself; a CSV stays exact unless it goes to a terminal.
            let text = match format {
                ReportFormat::Md => crate::text::printable(&report.to_markdown()),
                ReportFormat::Csv if std::io::stdout().is_terminal() => crate::text::printable(&report.to_csv()),
                ReportFormat::Csv => report.to_csv(),
                ReportFormat::Json => pretty_json(&report)?,
            };
            write_out(out, &text)
        }
        Some(Command::Walkthrough { name, headless, out: dir, force, size, check, present, handout }) => {
            let lesson = crate::lesson::load(name.as_deref().unwrap_or("lotz"))?;
            // The lesson's file and every scenario file it opens are inputs.
            let requests = std::iter::once(&lesson.run).chain(lesson.steps.iter().filter_map(|s| s.open.as_ref()));
            let input_names: Vec<String> = name.iter().cloned().chain(requests.map(|r| r.source.clone())).collect();
            let inputs: Vec<&Path> = input_names.iter().map(Path::new).collect();
            if let Some(file) = handout {
                crate::replay::handout::write_handout(lesson, size, Path::new(&file), replace(force), &inputs)
            } else if check {
                crate::replay::walkthrough::check_lesson(lesson, out)
            } else if headless {
                crate::replay::walkthrough::write_walkthrough(
                    lesson,
                    size,
                    present,
                    dir.as_deref().map(Path::new),
                    replace(force),
                    &inputs,
                    out,
                )
            } else {
                crate::ui::run_lesson(lesson, present)
            }
        }
        Some(Command::Atlas { files, subtask, layer, at, format, figure, force, dedupe, jobs }) => {
            let (records, warnings) = crate::experiment::record::read_records(&files, dedupe)?;
            for warning in warnings {
                warn(&format!("warning: {warning}"));
            }
            if let Some(path) = &figure {
                let inputs: Vec<&Path> = files.iter().map(Path::new).collect();
                crate::fsio::can_write_all(&[path.into()], replace(force))?;
                crate::fsio::not_an_input(&[Path::new(path)], &inputs)?;
            }
            let request = atlas::Request { subtask, layer, at, threads: jobs.map(|j| j as usize) };
            let mut progress = crate::experiment::progress::Reporter::new("atlas");
            let built = atlas::build(&records, &request, &mut |done, total, steps, secs| {
                // The records checked, before the first run: said at once, whatever stderr is.
                if done == 0 {
                    warn(&format!(
                        "atlas: running {} again to explain their events",
                        crate::text::count(total as usize, "run")
                    ));
                }
                progress.update(done, total, steps, secs)
            });
            progress.finish();
            let built = built?;
            if let Some(path) = &figure {
                crate::fsio::write_file(Path::new(path), atlas::figure(&built)?.as_bytes(), replace(force))?;
            }
            let text = match format {
                ExplainFormat::Json => pretty_json(&built)?,
                ExplainFormat::Md => built.to_markdown(),
            };
            write_out(out, &text)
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
        }) => {
            let lab = match (scenario, from, run, line) {
                (_, Some(file), Some(run), None) => {
                    Lab::new(crate::experiment::record::reopen(Path::new(&file), Pick::Run(run))?.0)?
                }
                (_, Some(file), None, Some(line)) => {
                    Lab::new(crate::experiment::record::reopen(Path::new(&file), Pick::Line(line as usize))?.0)?
                }
                (_, Some(_), ..) => {
                    return Err(Error::Usage("--from needs the run to explain: --run I or --line L".into()));
                }
                (_, None, Some(_), _) | (_, None, _, Some(_)) => {
                    return Err(Error::Usage(
                        "--run and --line explain a run of a batch file: give it with --from FILE".into(),
                    ));
                }
                (Some(scenario), None, None, None) => Lab::open(registry, &scenario, &choices.overrides(episodes))?,
                (None, None, None, None) => {
                    return Err(Error::Usage(
                        "explain: name a scenario, or a batch's run with --from FILE --run I".into(),
                    ));
                }
            };
            let request = crate::experiment::explain::Request { subtask, layer, event, pair: None, at };
            let explanation = crate::experiment::explain::run_and_explain(lab, request, pair)?;
            let text = match format {
                ExplainFormat::Json => pretty_json(&explanation)?,
                ExplainFormat::Md => explanation.to_markdown(),
            };
            write_out(out, &text)
        }
        Some(Command::Replay { script, size, out: dir, ansi, cast, force }) => {
            let options = crate::replay::Outputs {
                size,
                dir: dir.map(Into::into),
                ansi,
                cast: cast.map(Into::into),
                replace: replace(force),
            };
            crate::replay::replay_file(registry, Path::new(&script), &options, out)
        }
        Some(Command::Bench { ui: true, .. }) => {
            write_out(out, &crate::ui::bench::bench_ui((160, 48), 200, 100)?.to_text())
        }
        Some(Command::Bench { episodes, full, .. }) => {
            let rows = crate::experiment::bench::bench(episodes, full)?;
            write_out(out, &crate::experiment::bench::to_text(&rows))
        }
        Some(Command::Check { what }) => run_check(what, out),
        Some(Command::Completions { shell }) => write_out(out, &generated::completions(shell, Cli::command())?),
        Some(Command::Man) => write_out(out, &generated::man_page(Cli::command())?),
        Some(Command::Scenarios { name: Some(name), file: Some(file) }) if name == "import" => {
            let imported = scenario::import::import_file(&file)?;
            for note in &imported.notes {
                warn(&format!("note: {note}"));
            }
            write_out(out, &pretty_json(&imported.scenario)?)
        }
        Some(Command::Scenarios { name: Some(name), file: None }) if name == "import" => {
            Err(Error::Usage("scenarios import: name the XML config to convert (cll scenarios import FILE.xml)".into()))
        }
        Some(Command::Scenarios { file: Some(file), .. }) => {
            Err(Error::Usage(format!("unexpected argument {file:?}; only `cll scenarios import FILE.xml` takes two")))
        }
        Some(Command::Scenarios { name: None, .. }) => write_out(out, &registry.listing()),
        Some(Command::Scenarios { name: Some(name), file: None }) => match registry.scenario(&name) {
            Some(b) => write_out(out, b.text),
            None => {
                Err(Error::Usage(format!("no built-in scenario {name:?} (built-ins: {})", registry.names().join(", "))))
            }
        },
    }
}

fn run_check(what: CheckCommand, out: &mut impl Write) -> Result<()> {
    match what {
        CheckCommand::Policies { episodes, seed } => {
            let rows = check::check_policies(episodes, seed)?;
            write_out(out, &check::comparisons_to_text(&rows, check::POLICY_BOUND))?;
            check::policies_verdict(&rows)
        }
        CheckCommand::Reference { runs, episodes, profile, configs, seed } => {
            let result = check::check_reference(runs, episodes, profile, seed, configs.as_deref())?;
            write_out(out, &crate::text::printable(&result.to_text(profile)))?;
            result.verdict(profile)
        }
        CheckCommand::Forgetting { file, series, force, format } => {
            if let Some(path) = &series {
                crate::fsio::not_an_input(&[Path::new(path)], &[Path::new(&file)])?;
            }
            let averages = crate::experiment::averages::read(&file)?;
            let result = check::forgetting_of(&averages);
            if let Some(path) = series {
                result.write_series(&averages, Path::new(&path), replace(force))?;
            }
            let text = match format {
                Format::Text => crate::text::printable(&result.to_text(&file)),
                Format::Json => pretty_json(&result)?,
            };
            write_out(out, &text)
        }
    }
}

/// A first word that is neither a command, a scenario nor a file but close to a command's name
/// is taken for a mistyped command: the message saying so. `main` asks before parsing, so that
/// `cll bach lotz-8 --runs 3` gets it rather than clap's complaint about the words after.
pub fn mistyped_command(registry: &Registry, word: &str) -> Option<String> {
    if word.starts_with('-') || registry.scenario(word).is_some() || Path::new(word).exists() {
        return None;
    }
    let command = Cli::command();
    if command.get_subcommands().any(|c| c.get_name() == word) {
        return None;
    }
    let closest = command
        .get_subcommands()
        .map(|c| c.get_name())
        .map(|name| (strsim::jaro_winkler(word, name), name))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))?;
    Some(format!(
        "{}: no such command, scenario or file; did you mean `cll {}`?",
        crate::text::clip(&crate::text::clean(word)),
        closest.1
    ))
}

fn tui(registry: &Registry, scenario: Option<&str>, choices: Option<&LabChoices>) -> Result<()> {
    let name = scenario.unwrap_or(DEFAULT_SCENARIO);
    let overrides = choices.map_or_else(Overrides::default, |c| c.common.overrides(None, c.episodes));
    crate::ui::run_lab(registry, name, &overrides, choices.and_then(|c| c.memory))
}

fn replace(force: bool) -> crate::fsio::Replace {
    if force { crate::fsio::Replace::Yes } else { crate::fsio::Replace::No }
}
