//! `cll bench`: throughput of the engine in agent-steps per second, single thread, for each
//! learner and profile on the UAV world, next to a baseline workload measured in the same
//! command (so that a slow or busy machine shows up as a low baseline, not as a regression);
//! then, if named, whole scenarios (the reference simulator's imported configs, for instance)
//! as a batch would run them.

use crate::named::Named;
use std::time::Instant;

use crate::error::Result;
use crate::lab::Lab;
use crate::scenario::{LearnerKind, MemoryKind, Overrides, Profile};

/// One measured workload.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub(crate) struct BenchRow {
    pub(crate) name: String,
    pub(crate) agent_steps: u64,
    pub(crate) seconds: f64,
    pub(crate) steps_per_second: f64,
    /// Throughput relative to the baseline row.
    pub(crate) ratio_to_baseline: f64,
}

fn timed(scenario: &str, overrides: &Overrides) -> Result<(u64, f64)> {
    let mut lab = Lab::open(&crate::scenario::Registry::builtin(), scenario, overrides)?;
    let start = Instant::now();
    lab.run_to_end();
    Ok((lab.counters().agent_steps, start.elapsed().as_secs_f64()))
}

fn generator_baseline() -> (u64, f64) {
    let mut rng = crate::rng::Rng::from_seed(1);
    let start = Instant::now();
    let mut acc = 0u32;
    let draws = 20_000_000u64;
    for _ in 0..draws {
        acc = acc.wrapping_add(rng.below(7));
    }
    std::hint::black_box(acc);
    (draws, start.elapsed().as_secs_f64())
}

/// Scenarios measured after the built-in conditions, each as its batch would run them.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct ScenarioWorkload {
    /// Built-in names or scenario files.
    pub(crate) sources: Vec<String>,
    /// Runs of each, with the seeds `cll batch` gives them.
    pub(crate) runs: u64,
    /// Replaces each scenario's profile.
    pub(crate) profile: Option<Profile>,
}

/// `runs` runs of `source` (seeds as a batch's) with every layer's budget replaced by
/// `episodes` when given: its row's name, agent-steps and seconds.
fn timed_scenario(
    source: &str,
    episodes: Option<u64>,
    runs: u64,
    profile: Option<Profile>,
) -> Result<(String, u64, f64)> {
    let overrides = Overrides::default().profile(profile).episodes(episodes);
    let scenario = crate::scenario::Registry::builtin().open(source, &overrides)?;
    let s = scenario.scenario();
    let budget = match episodes {
        Some(n) => format!("{n} episodes a layer"),
        None => "its budgets".to_string(),
    };
    let name =
        format!("{}: {} {} {} ({budget}, {runs} runs)", s.name, s.learner.name(), s.profile.name(), s.memory.name());
    let (mut steps, mut seconds) = (0, 0.0);
    for run in 0..runs {
        let mut lab = Lab::new(scenario.clone().with_seed(crate::rng::run_seed(scenario.seed, run)))?;
        let start = Instant::now();
        lab.run_to_end();
        seconds += start.elapsed().as_secs_f64();
        steps += lab.counters().agent_steps;
    }
    Ok((name, steps, seconds))
}

/// The workloads: `episodes` per layer of `uav-paper` (CLL), or whole runs with `full`; then
/// `scenarios`, under `episodes` a layer when it is given or `full` is not (300 by default),
/// else under their own budgets.
pub(crate) fn bench(episodes: Option<u64>, full: bool, scenarios: &ScenarioWorkload) -> Result<Vec<BenchRow>> {
    let scenario_budget = if full { episodes } else { Some(episodes.unwrap_or(DEFAULT_EPISODES)) };
    let episodes = episodes.unwrap_or(DEFAULT_EPISODES);
    let budget = if full { None } else { Some(episodes) };
    let condition = |learner, profile| {
        Overrides::default().learner(learner).memory(MemoryKind::Cll).profile(profile).episodes(budget).seed(1)
    };
    let mut rows = Vec::new();
    // Baseline: generator draws, a workload no engine change touches; its rate is counted as
    // agent-steps so that the ratio column compares like with like.
    let (steps, secs) = generator_baseline();
    let baseline = steps as f64 / secs.max(1e-9);
    rows.push(("baseline: 20M generator draws".to_string(), steps, secs));
    let size = if full { "full uav-paper run".to_string() } else { format!("uav-paper, {episodes} episodes a layer") };
    for (learner, profile) in
        [(LearnerKind::Ea, Profile::Paper), (LearnerKind::Q, Profile::Paper), (LearnerKind::Q, Profile::Compat2014)]
    {
        let (steps, secs) = timed("uav-paper", &condition(learner, profile))?;
        rows.push((format!("{} {} ({size})", learner.name(), profile.name()), steps, secs));
    }
    for source in &scenarios.sources {
        rows.push(timed_scenario(source, scenario_budget, scenarios.runs, scenarios.profile)?);
    }
    Ok(rows
        .into_iter()
        .map(|(name, agent_steps, seconds)| {
            let rate = agent_steps as f64 / seconds.max(1e-9);
            BenchRow { name, agent_steps, seconds, steps_per_second: rate, ratio_to_baseline: rate / baseline }
        })
        .collect())
}

/// Peak resident memory of this process in bytes (Linux; `None` elsewhere).
pub(crate) fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The bench table as text.
pub(crate) fn to_text(rows: &[BenchRow]) -> String {
    let mut out =
        format!("{:<48} {:>14} {:>9} {:>12} {:>9}\n", "workload", "agent-steps", "seconds", "M steps/s", "ratio");
    for r in rows {
        out.push_str(&format!(
            "{:<48} {:>14} {:>9.3} {:>12.2} {:>9.3}\n",
            r.name,
            r.agent_steps,
            r.seconds,
            r.steps_per_second / 1e6,
            r.ratio_to_baseline
        ));
    }
    if let Some(bytes) = peak_memory_bytes() {
        out.push_str(&format!("peak resident memory of the process: {:.1} MB\n", bytes as f64 / 1e6));
    }
    out
}

/// Episodes a layer when `--episodes` is not given (and `--full` is not, for the scenarios).
pub(crate) const DEFAULT_EPISODES: u64 = 300;

/// `cll bench`: the measured conditions' speeds written to `out`.
pub(crate) fn bench_command(
    episodes: Option<u64>,
    full: bool,
    scenarios: &ScenarioWorkload,
    out: &mut dyn std::io::Write,
) -> Result<()> {
    crate::fsio::write_out(out, &to_text(&bench(episodes, full, scenarios)?))
}
