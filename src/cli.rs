//! The command line: clap definitions and dispatch to the drivers. No logic beyond that.

use std::io::Write;

use clap::{Parser, Subcommand, ValueEnum};

use crate::error::{Error, Result};
use crate::experiment::run_report;
use crate::lab::Lab;
use crate::scenario::{self, LearnerKind, MemoryKind, Overrides, Profile};

/// The default scenario of the lab.
pub const DEFAULT_SCENARIO: &str = "lotz-8";

#[derive(Debug, Parser)]
#[command(name = "cll", version, about = "Watch catastrophic forgetting in layered and complementary layered learning")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Scenario to open in the lab (built-in name or JSON file), when no command is given.
    pub scenario: Option<String>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the interactive lab.
    Tui {
        /// Built-in scenario name or path to a scenario JSON file.
        scenario: Option<String>,
        #[command(flatten)]
        choices: Choices,
    },
    /// Run a scenario to its end and print the scores at every layer end.
    Run {
        /// Built-in scenario name or path to a scenario JSON file.
        scenario: String,
        #[command(flatten)]
        choices: Choices,
        /// Replace every layer's episode budget.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        episodes: Option<u64>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// List the built-in scenarios, or print one as JSON.
    Scenarios {
        /// A built-in scenario to print.
        name: Option<String>,
    },
}

/// Choices that replace the scenario's own.
#[derive(Debug, Clone, clap::Args)]
pub struct Choices {
    /// Seed of the run (a u64); the scenario's seed when absent.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Learner: the (1+1) EA or Q-learning.
    #[arg(long, value_enum)]
    pub learner: Option<LearnerKind>,
    /// Memory: standard layered learning or complementary layered learning.
    #[arg(long, value_enum)]
    pub memory: Option<MemoryKind>,
    /// Learner semantics: the paper's description or the reference simulator's (compat-2014).
    #[arg(long, value_enum)]
    pub profile: Option<Profile>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
}

impl Choices {
    fn overrides(&self, episodes: Option<u64>) -> Overrides {
        Overrides { seed: self.seed, learner: self.learner, memory: self.memory, episodes, profile: self.profile }
    }
}

/// Runs one command line; output goes to `out`.
pub fn run(cli: Cli, out: &mut impl Write) -> Result<()> {
    match cli.command {
        None => tui(cli.scenario.as_deref()),
        Some(Command::Tui { scenario, .. }) => tui(scenario.as_deref()),
        Some(Command::Run { scenario, choices, episodes, format }) => {
            let mut lab = Lab::open(&scenario, &choices.overrides(episodes))?;
            lab.run_to_end();
            let report = run_report(&lab);
            let text = match format {
                Format::Text => report.to_text(),
                Format::Json => {
                    let mut json = serde_json::to_string_pretty(&report)
                        .map_err(|e| Error::Usage(format!("cannot encode the report: {e}")))?;
                    json.push('\n');
                    json
                }
            };
            write_out(out, &text)
        }
        Some(Command::Scenarios { name: None }) => {
            let mut text = String::new();
            for b in scenario::BUILTINS {
                let description = scenario::parse(b.text, b.name).map(|s| s.description).unwrap_or_default();
                text.push_str(&format!("{:<12} {}\n", b.name, description));
            }
            write_out(out, &text)
        }
        Some(Command::Scenarios { name: Some(name) }) => match scenario::builtin(&name) {
            Some(b) => write_out(out, b.text),
            None => {
                let names: Vec<&str> = scenario::BUILTINS.iter().map(|b| b.name).collect();
                Err(Error::Usage(format!("no built-in scenario {name:?} (built-ins: {})", names.join(", "))))
            }
        },
    }
}

fn tui(scenario: Option<&str>) -> Result<()> {
    let name = scenario.unwrap_or(DEFAULT_SCENARIO);
    Err(Error::Usage(format!(
        "the interactive lab is not part of this build yet; `cll run {name}` runs the scenario and prints its layer ends"
    )))
}

fn write_out(out: &mut impl Write, text: &str) -> Result<()> {
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|source| Error::Io { context: "writing the output".into(), source })
}
