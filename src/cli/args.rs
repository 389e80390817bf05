//! The command line's words: clap definitions of every command and option. The core types
//! know nothing of clap; their parsers here are built from their names ([`Named`]).
//! Longer than 400 lines: every command's options in one place, which is what the help and
//! the completions are generated from.

use clap::builder::TypedValueParser;
use clap::{Parser, Subcommand};

use crate::error::BadValue;
use crate::experiment::{ExplainFormat, Format, ReportFormat, batch, sweep};
use crate::limits::Limits;
use crate::metrics::stats::BootstrapMethod;
use crate::named::Named;
use crate::scenario::{LearnerKind, MemoryKind, Overrides, Profile, Setting};
use crate::ui::MemoryChoice;

#[derive(Debug, Parser)]
#[command(name = "cll", version, about = "Watch catastrophic forgetting in layered and complementary layered learning")]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
    /// Scenario to open in the lab (built-in name or JSON file), when no command is given.
    #[arg(value_parser = path)]
    pub(crate) scenario: Option<String>,
    /// The lab's choices, as `cll tui` takes them.
    #[command(flatten)]
    pub(crate) choices: LabChoices,
    #[command(flatten)]
    pub(crate) limits: LimitOptions,
}

/// What one run may cost before it is refused (docs/limits.md); the lab and every command that
/// runs something take them, the others (`man`, `completions`, `report`, ...) do not.
#[derive(Debug, Clone, clap::Args)]
pub struct LimitOptions {
    /// Most megabytes of recorded scores a run may hold (8 bytes per subtask and episode).
    #[arg(long, value_name = "MB", default_value_t = crate::limits::DEFAULT.curve_bytes >> 20,
          value_parser = clap::value_parser!(u64).range(1..=1 << 24))]
    pub(crate) max_curve_mb: u64,
    /// Most agent decisions a run may simulate (an upper estimate, evaluations included).
    #[arg(long, value_name = "N", default_value_t = crate::limits::DEFAULT.agent_steps,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) max_agent_steps: u64,
    /// Most grid cells times depots a UAV world may set up.
    #[arg(long, value_name = "N", default_value_t = crate::limits::DEFAULT.setup,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) max_setup: u64,
    /// Most agent decisions a lesson's runs may simulate together, its claims' runs included.
    #[arg(long, value_name = "N", default_value_t = crate::limits::DEFAULT.lesson_steps,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) max_lesson_steps: u64,
}

impl LimitOptions {
    pub(crate) fn limits(&self) -> Limits {
        Limits {
            curve_bytes: self.max_curve_mb << 20,
            agent_steps: self.max_agent_steps,
            setup: self.max_setup,
            lesson_steps: self.max_lesson_steps,
        }
    }
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the interactive lab.
    ///
    /// With --from FILE… and no --run or --line: the forgetting atlas of the files' runs (one
    /// condition), as `cll atlas` computes it, shown while it computes (progress, keys answered,
    /// q quits at once): every state the runs' events of one subtask name, most implicated first
    /// (runs, agents, in the smallest restoring set, share given back alone, actions before →
    /// after; under CLL in long-term memory, drawn back, back by the end). ↑/↓, PgUp/PgDn,
    /// Home/End move; Enter opens the state's strongest run at its event, explained at --at, the
    /// inspector on the state's pair; Backspace there comes back to the atlas; ? lists the keys
    /// and the columns.
    Tui {
        /// Built-in scenario name or path to a scenario JSON file (default: uav-quick).
        #[arg(value_parser = path, conflicts_with = "from")]
        scenario: Option<String>,
        #[command(flatten)]
        choices: LabChoices,
        /// Open a run of a batch file instead (with --run or --line): its scenario, choices and
        /// seed, as the batch ran it. Without --run or --line: the forgetting atlas of the runs
        /// of one or more batch files of one condition.
        #[arg(long, value_parser = path, num_args = 1.., value_name = "FILE", conflicts_with_all = ["seed", "learner", "profile", "memory", "episodes", "set"])]
        from: Vec<String>,
        /// The run of --from to open (its run number in the batch, from 0).
        #[arg(long, conflicts_with = "line")]
        run: Option<u64>,
        /// The record of --from on this line (1-based), for a file that holds several batches.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        line: Option<u64>,
        /// With --from: open at the run's K-th forgetting event (1-based), explained.
        #[arg(long)]
        event: Option<usize>,
        /// With --event, and in the atlas: explain an event at its lowest score (as the
        /// inspector opens; the default) or at the drop's first episode.
        #[arg(long, value_parser = named::<crate::experiment::explain::At>())]
        at: Option<crate::experiment::explain::At>,
        /// The atlas (--from without --run): the subtask whose drops are explained (default:
        /// the first layer's).
        #[arg(long)]
        subtask: Option<String>,
        /// The atlas (--from without --run): only drops during this layer (1-based).
        #[arg(long)]
        layer: Option<usize>,
        /// The atlas (--from without --run): keep the first of records that hold the same run
        /// twice (with a warning) instead of refusing the files.
        #[arg(long)]
        dedupe: bool,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// Run a scenario to its end and print the scores at every layer end.
    Run {
        /// Built-in scenario name or path to a scenario JSON file.
        #[arg(value_parser = path)]
        scenario: String,
        #[command(flatten)]
        choices: Choices,
        /// Replace every layer's episode budget.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        episodes: Option<u64>,
        /// Output format.
        #[arg(long, value_parser = named::<Format>(), default_value = "text")]
        format: Format,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// A guided, narrated run of a lesson (built-in: lotz, lotz-ll-cll, lotz-ea-q, lotz-reintroduction,
    /// uav-refuel; or a lesson file).
    Walkthrough {
        /// The lesson (default: lotz).
        #[arg(value_parser = path)]
        name: Option<String>,
        /// Write the frame of every narration step instead of opening the lab (to --out, or to
        /// the output stream).
        #[arg(long)]
        headless: bool,
        /// With --headless: the folder for the frames (NN-<trigger>.txt).
        #[arg(long, value_parser = path, requires = "headless", group = "written")]
        out: Option<String>,
        /// Write the lesson as a Markdown handout: every step's narration, what it checks with
        /// the measured values, its frame as text (no key hints), the score curves as SVG figures
        /// beside it (FILE-scores-N.svg) and a glossary of the frames' marks.
        #[arg(long, value_parser = path, value_name = "FILE.md", group = "written", conflicts_with_all = ["headless", "check", "present"])]
        handout: Option<String>,
        /// With --handout: a student's handout: the questions with room to answer, without their
        /// answers, keys or checks.
        #[arg(long, requires = "handout")]
        student: bool,
        /// List the built-in lessons with their titles.
        #[arg(long, conflicts_with_all = ["name", "headless", "handout", "check", "present"])]
        list: bool,
        /// Replace frames (or a handout) that exist already.
        #[arg(long, requires = "written")]
        force: bool,
        /// With --headless or --handout: terminal size WxH (100x32 for --headless, 160x48 for a
        /// handout, wide enough that no panel's line is cut).
        #[arg(long, value_parser = parse_size)]
        size: Option<(u16, u16)>,
        /// Run the lesson without a terminal and print every claim its steps make with the value
        /// measured; exit 1 if one does not hold.
        #[arg(long, conflicts_with_all = ["headless", "out"])]
        check: bool,
        /// The presenter layout: the narration large (two fifths of the screen, in bold), the
        /// panel and rows each step names marked.
        #[arg(long, conflicts_with = "check")]
        present: bool,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// Run a scenario many times in parallel, one JSON line per finished run.
    Batch {
        /// Built-in scenario name or path to a scenario JSON file.
        #[arg(value_parser = path)]
        scenario: String,
        /// Runs in the batch.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=crate::experiment::batch::MAX_RUNS))]
        runs: u64,
        /// The JSONL file to write (appended to with --resume).
        #[arg(long, value_parser = path)]
        out: String,
        #[command(flatten)]
        choices: Choices,
        /// Replace every layer's episode budget.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        episodes: Option<u64>,
        /// Worker threads (default: one per core). Results do not depend on it.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=4096))]
        jobs: Option<u64>,
        /// Run only the runs whose index is ≡ I-1 mod N (1-based I/N).
        #[arg(long, value_parser = batch::Shard::parse)]
        shard: Option<batch::Shard>,
        /// Keep the whole records already in --out and run only the missing runs.
        #[arg(long)]
        resume: bool,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// Run a grid of settings: one batch file per grid point in a folder, with a manifest
    /// naming each point's settings; or run (or resume, or shard) the sweep of a folder.
    Sweep {
        /// Built-in scenario name or scenario file; or a sweep folder (holding manifest.json)
        /// to run as its manifest says.
        #[arg(value_parser = path)]
        target: String,
        /// An axis of the grid: a scenario field by its JSON path and its values
        /// (ltm_probability=0,0.25,0.5); repeatable, the first axis varying slowest.
        #[arg(long, value_name = "PATH=V1,V2,...", value_parser = sweep::Axis::parse)]
        grid: Vec<sweep::Axis>,
        /// A point beside the grid (memory=ll,ltm_probability=0.75), crossed with the axes whose
        /// paths it does not set; repeatable.
        #[arg(long, value_name = "PATH=V,...", value_parser = sweep::Beside::parse)]
        point: Vec<sweep::Beside>,
        /// Runs of every grid point.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=sweep::MAX_RUNS))]
        runs: Option<u64>,
        /// The sweep's folder (made if missing): manifest.json and one point-K.jsonl per point.
        #[arg(long, value_parser = path)]
        out: Option<String>,
        #[command(flatten)]
        choices: Choices,
        /// Replace every layer's episode budget.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        episodes: Option<u64>,
        /// Worker threads (default: one per core). Results do not depend on it.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=4096))]
        jobs: Option<u64>,
        /// Run only the point × run jobs whose index (point × runs + run) is ≡ I-1 mod N;
        /// each point's lines go to point-K.shard-I-of-N.jsonl.
        #[arg(long, value_parser = batch::Shard::parse, conflicts_with = "slurm")]
        shard: Option<batch::Shard>,
        /// Keep the whole records already in the folder and run only the missing runs.
        #[arg(long, conflicts_with = "slurm")]
        resume: bool,
        /// Write the manifest (for a new sweep) and print a Slurm job-array script that runs
        /// the sweep, one array task per shard, instead of running it here.
        #[arg(long)]
        slurm: bool,
        /// Print the sweep's table instead of running it: per grid point the final task's mean
        /// with a 95 % bootstrap interval, MFM-Even, every subtask at the end, mutations and
        /// long-term-memory draws, from the point files and shard files in the folder.
        #[arg(long, conflicts_with_all = ["slurm", "shard", "resume", "jobs"])]
        table: bool,
        /// With --table: Markdown or JSON.
        #[arg(long, value_parser = named::<ExplainFormat>(), default_value = "md", requires = "table")]
        format: ExplainFormat,
        /// With --slurm: array tasks (shards); default one per grid point.
        #[arg(long, requires = "slurm", value_parser = clap::value_parser!(u64).range(1..))]
        array_size: Option<u64>,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// The paper's tables from batch files: layer-end scores, the final task with its tests,
    /// forgetting metrics, pair changes, transfer.
    Report {
        /// Batch files (JSONL from `cll batch`), or a sweep's folder (its point and shard files).
        #[arg(value_parser = path, required = true)]
        files: Vec<String>,
        #[arg(long, value_parser = named::<ReportFormat>(), default_value = "md")]
        format: ReportFormat,
        /// Write SVG figures into this folder.
        #[arg(long, value_parser = path)]
        figures: Option<String>,
        /// Write every condition's run-averaged per-episode scores, one column per layer, as
        /// CSV into this folder (the layout `cll check forgetting` reads).
        #[arg(long, value_parser = path)]
        curves: Option<String>,
        /// Replace figures or curve tables that exist already.
        #[arg(long)]
        force: bool,
        /// Keep the first of records that hold the same run twice (with a warning) instead of
        /// refusing the files.
        #[arg(long)]
        dedupe: bool,
        /// How bootstrap intervals are read off: bca (bias-corrected and accelerated, the
        /// default) or percentile.
        #[arg(long, value_parser = named::<BootstrapMethod>(), default_value = "bca")]
        bootstrap: BootstrapMethod,
    },
    /// Which states forget across a batch's runs: every run is run again and its events of one
    /// subtask explained; per state, the runs that name it, per agent, in the smallest
    /// restoring set, the share given back alone, its actions, and (CLL) long-term memory's part.
    Atlas {
        /// Batch files (JSONL from `cll batch`) of one condition.
        #[arg(value_parser = path, required = true)]
        files: Vec<String>,
        /// The subtask whose drops are explained (default: the first layer's).
        #[arg(long)]
        subtask: Option<String>,
        /// Only drops during this layer (1-based).
        #[arg(long)]
        layer: Option<usize>,
        /// Explain each drop at its lowest point or at its onset.
        #[arg(long, value_parser = named::<crate::experiment::explain::At>(), default_value = "lowest")]
        at: crate::experiment::explain::At,
        #[arg(long, value_parser = named::<ExplainFormat>(), default_value = "md")]
        format: ExplainFormat,
        /// Also draw the atlas (states × runs, coloured by the share given back) into this SVG.
        #[arg(long, value_parser = path)]
        figure: Option<String>,
        /// Replace the figure if it exists.
        #[arg(long)]
        force: bool,
        /// Keep the first of records that hold the same run twice (with a warning) instead of
        /// refusing the files.
        #[arg(long)]
        dedupe: bool,
        /// Worker threads (default: one per core). Results do not depend on it.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=4096))]
        jobs: Option<u64>,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// Run a scenario and explain its forgetting events: the pairs whose change caused each
    /// drop, and what restoring them gives back (or one pair's history with --pair).
    Explain {
        /// Built-in scenario name or path to a scenario JSON file.
        #[arg(value_parser = path, required_unless_present = "from", conflicts_with = "from")]
        scenario: Option<String>,
        #[command(flatten)]
        choices: Choices,
        /// Replace every layer's episode budget.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        episodes: Option<u64>,
        /// Explain a run of a batch file instead (with --run or --line): its scenario, choices
        /// and seed, as the batch ran it (the record checked as `tui --from` checks it).
        #[arg(long, conflicts_with_all = ["seed", "learner", "profile", "memory", "episodes", "set"])]
        from: Option<String>,
        /// The run of --from to explain (its run number in the batch, from 0).
        #[arg(long, conflicts_with = "line")]
        run: Option<u64>,
        /// The record of --from on this line (1-based), for a file that holds several batches.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        line: Option<u64>,
        /// Only events of this subtask.
        #[arg(long)]
        subtask: Option<String>,
        /// Only events during this layer (1-based).
        #[arg(long)]
        layer: Option<usize>,
        /// Only the K-th event of the run (1-based).
        #[arg(long)]
        event: Option<usize>,
        /// The history of one pair instead: AGENT:STATE (agent name or index; state id or its
        /// words as the lab shows them, `B:airborne low`).
        #[arg(long, value_parser = parse_pair, conflicts_with_all = ["subtask", "layer", "event", "at"])]
        pair: Option<(String, String)>,
        /// Compare the pairs at the drop's first episode or at its lowest score.
        #[arg(long, value_parser = named::<crate::experiment::explain::At>(), default_value = "drop")]
        at: crate::experiment::explain::At,
        #[arg(long, value_parser = named::<ExplainFormat>(), default_value = "md")]
        format: ExplainFormat,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// Run a replay script headless and write the frames it snapshots.
    ///
    /// Every script command, claim (`expect QUANTITY OP VALUE`) and the `snapshot-json` schema
    /// are listed in docs/lessons.md, "Writing replay scripts".
    Replay {
        /// The script (`*.replay`).
        #[arg(value_parser = path)]
        script: String,
        /// Terminal size WxH, instead of the script's.
        #[arg(long, value_parser = parse_size)]
        size: Option<(u16, u16)>,
        /// Folder to write every snapshot into, as NAME.txt and NAME.json (without it, they go
        /// to stdout).
        #[arg(long, value_parser = path)]
        out: Option<String>,
        /// With --out, also write each snapshot with its styles as NAME.ansi.
        #[arg(long, requires = "out")]
        ansi: bool,
        /// Write an asciicast v2 recording of the whole session.
        #[arg(long, value_parser = path)]
        cast: Option<String>,
        /// Replace frames or a recording that exist already.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        limits: LimitOptions,
    },
    /// Measure the engine's speed (agent-steps per second, single thread).
    Bench {
        /// Episodes per layer of uav-paper for each measured condition (300 when absent); with
        /// SCENARIO arguments it replaces their budgets too, even under --full.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        episodes: Option<u64>,
        /// Run whole uav-paper runs (10,000 episodes a layer) instead; SCENARIO arguments then
        /// keep their own budgets unless --episodes is given.
        #[arg(long)]
        full: bool,
        /// Scenarios to measure after uav-paper's conditions (built-in names or scenario JSON
        /// files, such as `cll scenarios import` writes), each with its own learner and memory,
        /// as `cll batch` runs them: the original configs' workload is `cll bench --full
        /// EA_4UAV_LL.json QL_4UAV_LL.json --episodes 300 --runs 4`.
        #[arg(value_name = "SCENARIO", conflicts_with = "ui")]
        scenarios: Vec<String>,
        /// With SCENARIO arguments: runs of each, with the seeds `cll batch --runs N` gives them.
        #[arg(long, default_value_t = 1, requires = "scenarios", value_parser = clap::value_parser!(u64).range(1..=10_000))]
        runs: u64,
        /// With SCENARIO arguments: replace their profile.
        #[arg(long, value_parser = named::<Profile>(), requires = "scenarios")]
        profile: Option<Profile>,
        /// Measure the interactive lab instead: a full frame at 160×48, and the wait of a key
        /// for its frame while training at full speed.
        #[arg(long, conflicts_with = "full")]
        ui: bool,
    },
    /// Print a shell completion script (source it, or put it where the shell loads completions).
    Completions {
        /// The shell.
        #[arg(value_parser = suggesting::<clap_complete::Shell>())]
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff) of `cll` or of one command: `cll man > cll.1; man ./cll.1`,
    /// `cll man tui` (the lab's options and keys), `cll man check policies`.
    Man {
        /// The command whose page to print (its words, as after `cll`); without it, `cll`'s.
        #[arg(value_name = "COMMAND")]
        command: Vec<String>,
    },
    /// Compare the lab with the reference simulator's measured behaviour.
    Check {
        #[command(subcommand)]
        what: CheckCommand,
    },
    /// List the built-in scenarios, print one as JSON, or `import FILE.xml` (one of the
    /// reference simulator's configs) as scenario JSON.
    Scenarios {
        /// A built-in scenario to print, or `import`.
        name: Option<String>,
        /// With `import`: the XML config to convert.
        #[arg(value_parser = path)]
        file: Option<String>,
    },
}

#[derive(Debug, Subcommand)]
pub enum CheckCommand {
    /// The hand-written policies NOP, P1, P2, P3 (REFERENCE-SIM §12 fact 16) on every subtask.
    Policies {
        /// Episodes per policy and subtask.
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(2..=10_000_000))]
        episodes: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The original configs EA/QL x LL/CLL at reduced budgets against REFERENCE-SIM §13.3.
    Reference {
        /// Runs per condition.
        #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u64).range(2..=100_000))]
        runs: u64,
        /// Episodes per layer.
        #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        episodes: u64,
        /// Learner semantics; the bar |z| <= 3.5 applies to compat-2014 only.
        #[arg(long, value_parser = named::<Profile>(), default_value = "compat-2014")]
        profile: Profile,
        /// Folder holding the authors' XML configs (EA_4UAV_LL.xml, ...); without it the built-in
        /// uav-paper scenario stands in for them (the same world and schedule).
        #[arg(long, value_parser = path)]
        configs: Option<String>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The forgetting metrics PD, DFM and MFM (REFERENCE-SIM §10.2) of a table of per-episode
    /// averages: a CSV from `cll report --curves`, or the reference's `Avg` sheet saved as CSV.
    Forgetting {
        /// The table: a header row, an optional index column (episode, generation or g), then
        /// one column per layer.
        #[arg(value_parser = path)]
        file: String,
        /// Also write the per-episode series of every metric as CSV to this file.
        #[arg(long, value_parser = path)]
        series: Option<String>,
        /// Replace the --series file if it exists.
        #[arg(long, requires = "series")]
        force: bool,
        #[arg(long, value_parser = named::<Format>(), default_value = "text")]
        format: Format,
    },
}

/// The choices that replace a scenario's own, but for the memory.
#[derive(Debug, Clone, clap::Args)]
pub struct Common {
    /// Seed of the run (a u64); the scenario's seed when absent.
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Learner: the (1+1) EA or Q-learning.
    #[arg(long, value_parser = named::<LearnerKind>())]
    pub(crate) learner: Option<LearnerKind>,
    /// Learner semantics: the paper's description or the reference simulator's (compat-2014).
    #[arg(long, value_parser = named::<Profile>())]
    pub(crate) profile: Option<Profile>,
    /// Set a scenario field by its JSON path, as the scenario format names it
    /// (ltm_probability=0.5, ea.mutation_rate=0.1, layers.2.episodes=500); repeatable, applied
    /// in order after the options above, and checked like the file.
    #[arg(long = "set", value_name = "PATH=VALUE", value_parser = Setting::parse)]
    pub(crate) set: Vec<Setting>,
}

impl Common {
    /// The one place the command line's choices become [`Overrides`].
    pub(super) fn overrides(&self, memory: Option<MemoryKind>, episodes: Option<u64>, limits: Limits) -> Overrides {
        Overrides::default()
            .limits(limits)
            .seed(self.seed)
            .learner(self.learner)
            .memory(memory)
            .episodes(episodes)
            .profile(self.profile)
            .set(self.set.clone())
    }
}

/// The parser of a closed set of names (the core types know nothing of clap): clap's error for
/// a value that is none of them, its "similar value" the one [`crate::named::closest`] finds,
/// as every other "did you mean" of the command line.
fn named<T: Named + Clone + Send + Sync>() -> ChoiceParser<T> {
    ChoiceParser { parse: |text| T::from_name(text).ok(), names: || T::names().iter().map(|n| n.to_string()).collect() }
}

/// [`named`] for a [`clap::ValueEnum`] (a shell): clap's own suggestion finds none for a swapped
/// pair of letters (`zhs`).
fn suggesting<T: clap::ValueEnum + Clone + Send + Sync + 'static>() -> ChoiceParser<T> {
    ChoiceParser {
        parse: |text| T::from_str(text, false).ok(),
        names: || {
            let values = T::value_variants().iter().filter_map(T::to_possible_value);
            values.filter(|v| !v.is_hide_set()).map(|v| v.get_name().to_string()).collect()
        },
    }
}

#[derive(Clone)]
struct ChoiceParser<T> {
    parse: fn(&str) -> Option<T>,
    names: fn() -> Vec<String>,
}

impl<T: Clone + Send + Sync + 'static> TypedValueParser for ChoiceParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        use clap::error::{ContextKind, ContextValue, ErrorKind};
        let text = value.to_string_lossy();
        (self.parse)(&text).ok_or_else(|| {
            let names = (self.names)();
            let mut error = clap::Error::new(ErrorKind::InvalidValue).with_cmd(cmd);
            let shown = arg.map_or_else(|| "...".to_string(), ToString::to_string);
            error.insert(ContextKind::InvalidArg, ContextValue::String(shown));
            error.insert(ContextKind::InvalidValue, ContextValue::String(text.to_string()));
            if let Some(closest) = crate::named::closest(&text, names.iter().map(String::as_str)) {
                error.insert(ContextKind::SuggestedValue, ContextValue::String(closest.to_string()));
            }
            error.insert(ContextKind::ValidValue, ContextValue::Strings(names));
            error
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new((self.names)().into_iter().map(clap::builder::PossibleValue::new)))
    }
}

/// The lab's choices: those of a run, with `both` memories side by side.
#[derive(Debug, Clone, clap::Args)]
pub struct LabChoices {
    #[command(flatten)]
    pub(crate) common: Common,
    /// Memory: LL, CLL, or both side by side from the same seed.
    #[arg(long, value_parser = named::<MemoryChoice>())]
    pub(crate) memory: Option<MemoryChoice>,
    /// Replace every layer's episode budget.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    pub(crate) episodes: Option<u64>,
}

/// Choices that replace the scenario's own.
#[derive(Debug, Clone, clap::Args)]
pub struct Choices {
    #[command(flatten)]
    pub(crate) common: Common,
    /// Memory: standard layered learning or complementary layered learning.
    #[arg(long, value_parser = named::<MemoryKind>())]
    pub(crate) memory: Option<MemoryKind>,
}

impl Choices {
    pub(super) fn overrides(&self, episodes: Option<u64>, limits: Limits) -> Overrides {
        self.common.overrides(self.memory, episodes, limits)
    }
}

pub(super) fn parse_size(text: &str) -> Result<(u16, u16), BadValue> {
    let range = crate::replay::script::size_range();
    crate::replay::script::parse_size(text).ok_or_else(|| BadValue(format!("expected {range}, got {text:?}")))
}

pub(super) fn parse_pair(text: &str) -> Result<(String, String), BadValue> {
    let bad =
        || BadValue(format!("expected AGENT:STATE (an agent name or index, a state id or its words), got {text:?}"));
    let (agent, state) = text.split_once(':').ok_or_else(bad)?;
    if agent.trim().is_empty() || state.trim().is_empty() {
        return Err(bad());
    }
    Ok((agent.trim().to_string(), state.trim().to_string()))
}

/// The parser of every path the command line takes: an empty one names no file or folder (to
/// one call the current folder, to another nothing) and is refused.
pub(super) fn path(text: &str) -> Result<String, BadValue> {
    if text.is_empty() { Err(BadValue("an empty path names no file or folder".into())) } else { Ok(text.to_string()) }
}
