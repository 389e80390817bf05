//! Lessons: narrated runs for a class. A lesson names a scenario and a list of narration steps,
//! each shown when its trigger first holds (a layer starts or ends, the first forgetting event,
//! an optimum, a pair brought back from long-term memory, ...). Lessons are JSON files
//! (`scenarios/lessons/*.json`, embedded), read as strictly as scenarios.
//!
//! Longer than 400 lines: the format, the checks made when a lesson loads and the plan of what
//! its runs cost are one reading of the same file, in the order a loading lesson meets them.

use serde::Deserialize;

use crate::claim::Claim;
use crate::claim::runs::Runs;
use crate::error::{Error, InputError, Result};
use crate::lab::Lab;
use crate::limits::Limits;
use crate::metrics::ForgettingEvent;
use crate::scenario::{MemoryKind, Request};

/// A lesson as written in its file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    pub name: String,
    pub title: String,
    /// The run the lesson starts on.
    pub(crate) run: Request,
    pub steps: Vec<Step>,
    /// What the lesson's runs may cost, alone and together: those it was checked under, and
    /// every run it opens carries.
    #[serde(skip)]
    pub(crate) limits: Limits,
}

/// One narration step.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// When the run pauses to show this step.
    pub when: Trigger,
    /// What the narration says.
    pub say: String,
    /// Open another run before waiting for the trigger (the trigger then reads the new run).
    #[serde(default)]
    pub(crate) open: Option<Request>,
    /// Claims that hold when the step is shown (`"lo == 8"`), as `cll walkthrough --check`
    /// measures them: what the narration says, checked on the run.
    #[serde(default)]
    pub expect: Vec<String>,
    /// A question asked before the run is played to the step: the screen stays where the step
    /// before left it (or on the step's new run, not yet played), and the next key runs to the
    /// trigger and reveals the answer (its narration and claims).
    #[serde(default)]
    pub(crate) ask: Option<String>,
    /// Claims that are the question's answer: measured with `expect` when the answer is shown,
    /// and, so that the question comes before the run shows its answer, none of those that read
    /// the run on screen may hold yet when it is asked (`cll walkthrough --check` checks both).
    #[serde(default)]
    pub(crate) answer: Vec<String>,
    /// Opens the event inspector on the latest forgetting event of this subtask, explained at
    /// its lowest point, when the step is shown (its claims are measured there).
    #[serde(default)]
    pub(crate) inspect: Option<String>,
    /// The panel the narration talks about, by its title (one of [`PANEL_NAMES`]).
    #[serde(default)]
    pub(crate) focus: Option<String>,
    /// The rows (state ids) the narration talks about, marked in the memory panels.
    #[serde(default)]
    pub(crate) rows: Vec<u16>,
}

/// The lab's panels by title: what a step's `focus` may name.
pub(crate) const PANEL_NAMES: [&str; 6] =
    ["World", "Agents", "Working memory", "Long-term memory", "Layer ends", "Scores"];

impl Step {
    /// The step's claims, its answer's last, parsed (a lesson that loaded has only valid ones).
    pub(crate) fn claims(&self) -> Vec<Claim> {
        self.expect.iter().chain(&self.answer).filter_map(|text| parse_claim(text).ok()).collect()
    }

    /// The claims that answer the step's question, parsed.
    pub(crate) fn answers(&self) -> Vec<Claim> {
        self.answer.iter().filter_map(|text| parse_claim(text).ok()).collect()
    }

    /// The step's claims as written, its answer's last.
    pub fn claim_texts(&self) -> impl Iterator<Item = &String> {
        self.expect.iter().chain(&self.answer)
    }

    /// Whether the step opens a run of its own.
    pub fn opens_a_run(&self) -> bool {
        self.open.is_some()
    }

    /// The step's question, if it asks one.
    pub fn question(&self) -> Option<&str> {
        self.ask.as_deref()
    }
}

/// A claim written as one string of three words.
pub(crate) fn parse_claim(text: &str) -> std::result::Result<Claim, String> {
    match text.split_whitespace().collect::<Vec<_>>().as_slice() {
        [quantity, op, value] => Claim::parse(quantity, op, value).map_err(|e| e.message),
        _ => Err(format!("{text:?} must be three words: QUANTITY OP VALUE (e.g. \"lo == 8\")")),
    }
}

/// Counts taken when a step's wait begins.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Since {
    pub(crate) ltm_draws: u64,
    pub(crate) events: usize,
}

/// What a step waits for.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Trigger {
    /// At once.
    Now,
    /// Layer k (1-based) has started.
    LayerStart(usize),
    /// Layer k (1-based) has ended.
    LayerEnd(usize),
    /// Any subtask's score falls below its best by more than the threshold.
    FirstForgetting,
    /// The named subtask's score falls below its best by more than the threshold, after the
    /// step before (so an earlier drop does not count).
    Forgetting(String),
    /// The named subtask's score reaches its highest value.
    Optimum(String),
    /// A changed pair takes its action from long-term memory.
    LtmReintroduction,
    /// This many episodes are done.
    Episode(u64),
    /// The run has ended.
    End,
}

impl Trigger {
    /// A short name for frame files and headings.
    pub(crate) fn slug(&self) -> String {
        match self {
            Trigger::Now => "now".into(),
            Trigger::LayerStart(k) => format!("layer-{k}-start"),
            Trigger::LayerEnd(k) => format!("layer-{k}-end"),
            Trigger::FirstForgetting => "first-forgetting".into(),
            Trigger::Forgetting(s) => format!("forgetting-{s}"),
            Trigger::Optimum(s) => format!("optimum-{s}"),
            Trigger::LtmReintroduction => "ltm-reintroduction".into(),
            Trigger::Episode(n) => format!("episode-{n}"),
            Trigger::End => "end".into(),
        }
    }

    /// Whether the trigger holds for `lab`. `since` is what had happened when the wait began.
    pub(crate) fn holds(&self, lab: &Lab, since: Since, events: &[ForgettingEvent]) -> bool {
        let snap = lab.snapshot();
        let p = snap.position;
        match self {
            Trigger::Now => true,
            Trigger::LayerStart(k) => p.layer + 1 >= *k,
            Trigger::LayerEnd(k) => snap.layer_ends.len() >= *k,
            Trigger::FirstForgetting => !events.is_empty(),
            Trigger::Forgetting(id) => {
                snap.info.subtask(id).is_some_and(|j| events.iter().skip(since.events).any(|e| e.subtask == j.index()))
            }
            Trigger::Optimum(id) => snap.info.subtask(id).is_some_and(|j| {
                let max = snap.info.subtasks[j.index()].max;
                let last = snap.curve.len().checked_sub(1).map(|e| snap.curve.episode(e)[j.index()]);
                last.is_some_and(|v| v >= max - 1e-9)
            }),
            Trigger::LtmReintroduction => snap.counters.decisions.ltm_draws > since.ltm_draws,
            Trigger::Episode(n) => p.episode >= *n,
            Trigger::End => p.finished,
        }
    }

    /// Whether the wait should advance a time step at a time (to stop right at the moment).
    pub(crate) fn by_time_step(&self) -> bool {
        matches!(self, Trigger::LtmReintroduction)
    }
}

/// The run a lesson (or one of its steps) asks for.
pub(crate) fn open(request: &Request) -> Result<Lab> {
    Lab::new(request.open()?)
}

/// The built-in lessons, by name.
pub const BUILTIN_LESSONS: [(&str, &str); 5] = [
    ("lotz", include_str!("../scenarios/lessons/lotz.json")),
    ("lotz-ll-cll", include_str!("../scenarios/lessons/lotz-ll-cll.json")),
    ("lotz-ea-q", include_str!("../scenarios/lessons/lotz-ea-q.json")),
    ("lotz-reintroduction", include_str!("../scenarios/lessons/lotz-reintroduction.json")),
    ("uav-refuel", include_str!("../scenarios/lessons/uav-refuel.json")),
];

/// Loads a lesson by built-in name or path, and checks it under the default limits.
pub fn load(name: &str) -> Result<Lesson> {
    load_within(name, &Limits::default())
}

/// Loads a lesson by built-in name or path, and checks it under `limits`.
pub(crate) fn load_within(name: &str, limits: &Limits) -> Result<Lesson> {
    let (file, text) = match BUILTIN_LESSONS.iter().find(|(n, _)| *n == name) {
        Some((n, text)) => (format!("builtin:lessons/{n}"), (*text).to_string()),
        None => {
            let path = std::path::Path::new(name);
            if !path.exists() {
                let names: Vec<&str> = BUILTIN_LESSONS.iter().map(|(n, _)| *n).collect();
                let guess = crate::named::did_you_mean(name, names.iter().copied()).map(|d| format!("; {d}"));
                return Err(Error::Usage(format!(
                    "{}: file: no such file and no built-in lesson of that name{} (built-in lessons: {})",
                    crate::text::clean(name),
                    guess.unwrap_or_default(),
                    names.join(", ")
                )));
            }
            let text = crate::fsio::read_text(path, crate::fsio::Kind::Lesson)?;
            (name.to_string(), text)
        }
    };
    parse_within(&text, &file, limits)
}

fn problem(file: &str, location: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Input(InputError::one(file, location, message))
}

/// Parses and checks lesson text under the default limits; `file` names it in errors.
#[cfg(test)]
pub(crate) fn parse(text: &str, file: &str) -> Result<Lesson> {
    parse_within(text, file, &Limits::default())
}

/// Parses and checks lesson text under `limits`; `file` names it in errors.
pub(crate) fn parse_within(text: &str, file: &str, limits: &Limits) -> Result<Lesson> {
    if text.trim().is_empty() {
        return Err(problem(file, "file", "is empty; expected a lesson JSON object"));
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let mut lesson: Lesson = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let at = if inner.is_syntax() || inner.is_eof() || path == "." {
            format!("line {}, column {}", inner.line(), inner.column())
        } else {
            format!("{path} (line {}, column {})", inner.line(), inner.column())
        };
        let message = inner.to_string();
        let message = message.split(" at line ").next().unwrap_or(&message).to_string();
        problem(file, at, message)
    })?;
    if lesson.steps.is_empty() {
        return Err(problem(file, "steps", "must list at least one step"));
    }
    // Every run the lesson opens, and every run its claims read (made from these), is checked
    // under the lesson's limits.
    lesson.limits = *limits;
    for request in std::iter::once(&mut lesson.run).chain(lesson.steps.iter_mut().filter_map(|s| s.open.as_mut())) {
        request.overrides.limits = Some(*limits);
    }
    // Every run the lesson opens must load, and every optimum name one of its subtasks.
    let mut run = open(&lesson.run).map_err(|e| problem(file, "run", e.to_string()))?;
    let mut request = &lesson.run;
    for (i, step) in lesson.steps.iter().enumerate() {
        if let Some(open) = &step.open {
            run = self::open(open).map_err(|e| problem(file, format!("steps[{i}].open"), e.to_string()))?;
            request = open;
        }
        if step.say.trim().is_empty() {
            return Err(problem(file, format!("steps[{i}].say"), "must not be empty"));
        }
        if step.ask.as_ref().is_some_and(|a| a.trim().is_empty()) {
            return Err(problem(
                file,
                format!("steps[{i}].ask"),
                "must not be empty; leave it out for a step that asks nothing",
            ));
        }
        if step.ask.is_none() && !step.answer.is_empty() {
            return Err(problem(file, format!("steps[{i}].answer"), "answers a question: the step must `ask` one"));
        }
        if let Some(focus) = step.focus.as_ref().filter(|f| !PANEL_NAMES.contains(&f.as_str())) {
            return Err(problem(
                file,
                format!("steps[{i}].focus"),
                format!("unknown panel {:?}; allowed: {}", crate::text::clean(focus), PANEL_NAMES.join(", ")),
            ));
        }
        let states = run.snapshot().info.states;
        for (j, state) in step.rows.iter().enumerate() {
            if usize::from(*state) >= states {
                return Err(problem(
                    file,
                    format!("steps[{i}].rows[{j}]"),
                    format!("state {state} does not exist; the run has states 0 to {}", states.saturating_sub(1)),
                ));
            }
        }
        let written = step.expect.iter().enumerate().map(|(j, t)| (format!("steps[{i}].expect[{j}]"), t));
        let answers = step.answer.iter().enumerate().map(|(j, t)| (format!("steps[{i}].answer[{j}]"), t));
        for (at, text) in written.chain(answers) {
            let claim = parse_claim(text).map_err(|m| problem(file, &at, m))?;
            Runs::check(&claim, &run, request).map_err(|m| problem(file, &at, m.to_string()))?;
        }
        if let Some(id) = step.inspect.as_ref().filter(|id| run.snapshot().info.subtask(id).is_none()) {
            return Err(problem(
                file,
                format!("steps[{i}].inspect"),
                format!(
                    "unknown subtask {:?}; allowed: {}",
                    crate::text::clean(id),
                    run.snapshot().info.subtask_ids().join(", ")
                ),
            ));
        }
        let layers = run.setup().layers.len();
        match &step.when {
            Trigger::LayerStart(k) | Trigger::LayerEnd(k) if !(1..=layers).contains(k) => {
                return Err(problem(
                    file,
                    format!("steps[{i}].when"),
                    format!("layer {k} does not exist; the run has layers 1 to {layers}"),
                ));
            }
            Trigger::Optimum(id) | Trigger::Forgetting(id) if run.snapshot().info.subtask(id).is_none() => {
                return Err(problem(
                    file,
                    format!("steps[{i}].when"),
                    format!("unknown subtask {id:?}; allowed: {}", run.snapshot().info.subtask_ids().join(", ")),
                ));
            }
            Trigger::LtmReintroduction if run.setup().memory() != MemoryKind::Cll => {
                return Err(problem(
                    file,
                    format!("steps[{i}].when"),
                    "ltm_reintroduction needs a run with memory cll",
                ));
            }
            _ => {}
        }
    }
    plan(&lesson, file)?;
    Ok(lesson)
}

/// The runs a lesson's claims read besides those on screen, planned (none is run): what the
/// lab following the lesson measures them with.
pub fn claim_runs(lesson: &Lesson) -> Runs {
    // A lesson that loaded was planned once already, under the same limits.
    plan(lesson, &lesson.name).unwrap_or_default()
}

/// Plans every run `lesson` opens or its claims read, step by step, and refuses it at the first
/// run or claim that takes its cost over the limit (docs/limits.md): the estimate of every run,
/// on screen or read by a claim, each counted once.
fn plan(lesson: &Lesson, file: &str) -> Result<Runs> {
    let limit = lesson.limits.lesson_steps;
    let mut runs = Runs::default();
    let mut total = 0u64;
    let over = |total: u64, at: String, what: String| {
        problem(
            file,
            at,
            format!(
                "the lesson's runs may simulate up to {total} agent decisions with {what}, over the limit of {limit} for a lesson (--max-lesson-steps raises it)"
            ),
        )
    };
    let mut request = &lesson.run;
    let mut on_screen = opened(request, "run", file)?;
    total = total.saturating_add(on_screen.agent_steps);
    if total > limit {
        return Err(over(total, "run".into(), format!("its run ({})", on_screen.label)));
    }
    for (i, step) in lesson.steps.iter().enumerate() {
        if let Some(open) = &step.open {
            let at = format!("steps[{i}].open");
            on_screen = opened(open, &at, file)?;
            request = open;
            total = total.saturating_add(on_screen.agent_steps);
            if total > limit {
                return Err(over(total, at, format!("this run ({})", on_screen.label)));
            }
        }
        for (j, claim) in step.claims().iter().enumerate() {
            let at = match j.checked_sub(step.expect.len()) {
                Some(k) => format!("steps[{i}].answer[{k}]"),
                None => format!("steps[{i}].expect[{j}]"),
            };
            let mut added = Vec::new();
            for term in claim.terms().iter().filter(|t| !t.pick.is_on_screen(on_screen.memory, on_screen.learner)) {
                added.push(runs.plan(request, term).map_err(|m| problem(file, &at, m.to_string()))?);
            }
            total = added.iter().fold(total, |sum, a| sum.saturating_add(a.agent_steps()));
            if total > limit {
                let what: Vec<String> =
                    added.iter().map(|a| format!("{} runs of {} up to {} each", a.runs, a.scenario, a.each)).collect();
                return Err(over(total, at, format!("this claim's new runs ({})", what.join(", "))));
            }
        }
    }
    Ok(runs)
}

/// A run a lesson shows: what it may cost, and which of the runs a claim names it is.
struct OnScreen {
    agent_steps: u64,
    label: String,
    memory: MemoryKind,
    learner: crate::scenario::LearnerKind,
}

fn opened(request: &Request, at: &str, file: &str) -> Result<OnScreen> {
    let valid = request.open().map_err(|e| problem(file, at, e.to_string()))?;
    Ok(OnScreen {
        agent_steps: valid.agent_steps(),
        label: valid.label(),
        memory: valid.memory,
        learner: valid.learner,
    })
}

#[cfg(test)]
mod tests;
