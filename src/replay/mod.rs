//! Headless sessions: replay scripts drive the lab's own [`crate::ui::App::update`] with the
//! keymap's actions and render with its own view code, into frames, styled frames and asciicast
//! recordings. Frames are written as the script asks for them, never kept.

pub(crate) mod command;
mod figure;
pub mod frames;
pub mod glossary;
pub mod handout;
pub mod lesson;
pub mod script;
pub mod state;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use script::{Command, Script, ScriptError};

use crate::claim::Claim;
use crate::named::Named;

use crate::error::{Error, Result};
use crate::fsio::{self, Kind, Replace};
use crate::scenario::Registry;
use crate::ui::app::Side;
use crate::ui::{Action, App, Budget, open_labs};

/// One frame a script asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedFrame {
    pub name: String,
    pub plain: String,
    pub(crate) ansi: String,
}

impl NamedFrame {
    fn of(name: String, app: &App, size: (u16, u16)) -> Self {
        let buffer = crate::ui::frame(app, size);
        Self { name, plain: frames::plain(&buffer), ansi: frames::ansi(&buffer) }
    }
}

/// Seconds between the frames of a recording.
pub(crate) const CAST_STEP: f64 = 0.5;

/// The app a script starts from, `source` being its scenario as `Lab::open` takes it.
pub(crate) fn start(registry: &Registry, script: &Script, source: &str, size: (u16, u16)) -> Result<App> {
    let labs = open_labs(registry, source, &script.overrides, script.memory)?;
    let mut app = App::new(labs, Budget::Unlimited { episodes_per_tick: 1 });
    app.update(Action::Resize(size.0, size.1));
    Ok(app)
}

/// The app a script file starts from, once what can be known before running holds: the
/// scenario exists, and every `jump` is within the run's budget.
fn prepare(registry: &Registry, script: &Script, path: &Path, size: (u16, u16)) -> Result<App> {
    let file = path.display().to_string();
    let at = |line: usize, column: usize, message: String| ScriptError { file: file.clone(), line, column, message };
    let source = script::scenario_source(registry, script, path);
    if registry.scenario(&source).is_none() && !Path::new(&source).exists() {
        let names = registry.names();
        let guess = crate::named::did_you_mean(&script.scenario, names.iter().copied()).map(|d| format!("; {d}"));
        let message = format!(
            "unknown scenario {:?}: no built-in of that name{} (built-ins: {}) and no such file beside the script",
            script.scenario,
            guess.unwrap_or_default(),
            names.join(", ")
        );
        return Err(at(script.scenario_line, script.scenario_column, message).into());
    }
    let app = start(registry, script, &source, size)?;
    let total = app.lead().setup().total_episodes();
    for command in &script.commands {
        match command {
            Command::Act { action: Action::Jump(episode), line, .. } if *episode > total => {
                let message = format!("jump {episode}: episode {episode} is past the run's budget ({total} episodes)");
                return Err(at(*line, 1, message).into());
            }
            Command::Expect { claim, line, column } => {
                if claim.names_other_runs() {
                    let message =
                        "`ea.`, `q.` and `seeds:` name runs a replay does not show; a lesson's claims may name them";
                    return Err(at(*line, *column, message.into()).into());
                }
                for term in claim.terms() {
                    let Some(side) = side_of(term.pick.memory, app.sides()) else {
                        let memories: Vec<&str> = app.sides().iter().map(|s| s.memory().name()).collect();
                        let wanted = term.pick.memory.map_or("", |m| m.name());
                        let message = format!("no {wanted} run on screen; the script shows {}", memories.join(" and "));
                        return Err(at(*line, *column, message).into());
                    };
                    let one = Claim { other: None, quantity: term.quantity.clone(), ..claim.clone() };
                    one.check_against(&side.lab).map_err(|message| at(*line, *column, message.0))?;
                }
            }
            _ => {}
        }
    }
    Ok(app)
}

/// Where a session's frames and states go, one at a time.
pub trait Sink {
    fn frame(&mut self, frame: NamedFrame) -> Result<()>;
    /// A `snapshot-json` state, as indented JSON with a final newline.
    fn state(&mut self, name: &str, json: String) -> Result<()>;
}

/// Everything a session wrote, kept (for tests and small scripts).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Kept {
    pub frames: Vec<NamedFrame>,
    /// `snapshot-json` states by name, in script order.
    pub states: Vec<(String, String)>,
}

impl Sink for Kept {
    fn frame(&mut self, frame: NamedFrame) -> Result<()> {
        self.frames.push(frame);
        Ok(())
    }

    fn state(&mut self, name: &str, json: String) -> Result<()> {
        self.states.push((name.to_string(), json));
        Ok(())
    }
}

/// Frames as `NAME.txt` (and `NAME.ansi`) files in a folder.
struct ToDir<'a> {
    dir: &'a Path,
    ansi: bool,
    replace: Replace,
}

impl ToDir<'_> {
    fn state_path(&self, name: &str) -> PathBuf {
        self.dir.join(format!("{name}.json"))
    }

    fn paths(&self, name: &str) -> Vec<PathBuf> {
        let mut out = vec![self.dir.join(format!("{name}.txt"))];
        if self.ansi {
            out.push(self.dir.join(format!("{name}.ansi")));
        }
        out
    }
}

impl Sink for ToDir<'_> {
    fn frame(&mut self, frame: NamedFrame) -> Result<()> {
        fsio::write_file(&self.dir.join(format!("{}.txt", frame.name)), frame.plain.as_bytes(), self.replace)?;
        if self.ansi {
            fsio::write_file(&self.dir.join(format!("{}.ansi", frame.name)), frame.ansi.as_bytes(), self.replace)?;
        }
        Ok(())
    }

    fn state(&mut self, name: &str, json: String) -> Result<()> {
        fsio::write_file(&self.state_path(name), json.as_bytes(), self.replace)
    }
}

/// Frames on an output stream, each under a `── NAME ──` line.
struct ToStream<'a, W: Write>(&'a mut W);

impl<W: Write> Sink for ToStream<'_, W> {
    fn frame(&mut self, frame: NamedFrame) -> Result<()> {
        write!(self.0, "── {} ──\n{}", frame.name, frame.plain).map_err(Error::io(crate::error::OUTPUT))
    }

    fn state(&mut self, name: &str, json: String) -> Result<()> {
        write!(self.0, "── {name}.json ──\n{json}").map_err(Error::io(crate::error::OUTPUT))
    }
}

/// A sink that counts what it is handed on to `inner` (`None`: nothing is kept), for the
/// summary `cll replay` prints when its snapshots go to files or only to a recording.
struct Counted<S> {
    inner: Option<S>,
    frames: usize,
    states: usize,
}

impl<S: Sink> Sink for Counted<S> {
    fn frame(&mut self, frame: NamedFrame) -> Result<()> {
        self.frames += 1;
        self.inner.as_mut().map_or(Ok(()), |inner| inner.frame(frame))
    }

    fn state(&mut self, name: &str, json: String) -> Result<()> {
        self.states += 1;
        self.inner.as_mut().map_or(Ok(()), |inner| inner.state(name, json))
    }
}

/// The line `cll replay` prints instead of the frames when it writes them elsewhere: what went
/// where, and how many.
fn summary<S>(counted: &Counted<S>, dir: Option<&Path>, cast: Option<(&Path, usize)>, size: (u16, u16)) -> String {
    let many = |n: usize, one: &str| if n == 1 { format!("1 {one}") } else { format!("{n} {one}s") };
    let mut parts = Vec::new();
    if let Some(dir) = dir {
        let mut what = many(counted.frames, "snapshot");
        if counted.states > 0 {
            what += &format!(" and {}", many(counted.states, "state"));
        }
        parts.push(format!("{what} into {}", dir.display()));
    }
    if let Some((file, frames)) = cast {
        let (w, h) = size;
        parts.push(format!("a recording of {} into {} (asciicast v2, {w}x{h})", many(frames, "frame"), file.display()));
    }
    format!("wrote {}\n", parts.join("; "))
}

/// Runs `script` (read from `path`) at `size`, handing every snapshot to `sink` and, with
/// `cast`, every frame to the recording.
pub(crate) fn run<W: Write>(
    registry: &Registry,
    script: &Script,
    path: &Path,
    size: (u16, u16),
    sink: &mut impl Sink,
    mut cast: Option<&mut frames::Cast<W>>,
) -> Result<()> {
    let mut app = prepare(registry, script, path, size)?;
    let recording = |app: &App, cast: &mut Option<&mut frames::Cast<W>>| -> Result<()> {
        match cast {
            Some(cast) => cast.push(&crate::ui::frame(app, size)).map_err(Error::io("writing the recording")),
            None => Ok(()),
        }
    };
    recording(&app, &mut cast)?;
    for command in &script.commands {
        match command {
            Command::Act { action, count, line } => {
                for _ in 0..*count {
                    app.update(*action);
                }
                if let Action::Jump(episode) = action
                    && app.lead().moment() != (crate::engine::Moment { episode: *episode, time_step: 0 })
                {
                    let message = app.notice().unwrap_or("the jump did not land there").to_string();
                    let file = path.display().to_string();
                    return Err(ScriptError {
                        file,
                        line: *line,
                        column: 1,
                        message: format!("jump {episode}: {message}"),
                    }
                    .into());
                }
            }
            Command::Snapshot { name, .. } => sink.frame(NamedFrame::of(name.clone(), &app, size))?,
            Command::SnapshotJson { name, .. } => sink.state(name, state_json(name, &app)?)?,
            Command::Expect { claim, line, column } => expect(claim, &app, path, *line, *column)?,
        }
        recording(&app, &mut cast)?;
        if app.quit() {
            break;
        }
    }
    Ok(())
}

/// The lab's state as `snapshot-json` writes it.
fn state_json(name: &str, app: &App) -> Result<String> {
    let mut json = serde_json::to_string_pretty(&state::LabState::of(name, app))
        .map_err(Error::encode(format!("cannot encode the state {name:?}")))?;
    json.push('\n');
    Ok(json)
}

/// The run a claim's term reads: the side of its memory, or the lead run.
fn side_of(memory: Option<crate::scenario::MemoryKind>, sides: &[Side]) -> Option<&Side> {
    match memory {
        Some(memory) => sides.iter().find(|s| s.memory() == memory),
        None => sides.first(),
    }
}

/// An `expect` line: an error naming the line, the claim and the measured value unless it holds.
fn expect(claim: &Claim, app: &App, path: &Path, line: usize, column: usize) -> Result<()> {
    let verdict = claim.judge_with(|term| {
        side_of(term.pick.memory, app.sides())
            .and_then(|side| crate::claim::measure(&term.quantity, &side.lab, side.events_now()))
    });
    if verdict.holds {
        return Ok(());
    }
    let m = app.lead().moment();
    Err(Error::CheckFailed(format!(
        "{}: line {line}, column {column}: expected {}, got {} (after episode {}, time step {})",
        path.display(),
        claim.text,
        verdict.values(),
        m.episode,
        m.time_step
    )))
}

/// Every frame and state of `script` (of a built-in domain), kept.
pub fn session_of(script: &Script, path: &Path, size: (u16, u16)) -> Result<Kept> {
    let mut kept = Kept::default();
    run::<Vec<u8>>(&Registry::builtin(), script, path, size, &mut kept, None)?;
    Ok(kept)
}

/// Where a session's frames go.
#[derive(Clone, Debug, Default)]
pub(crate) struct Outputs {
    /// Terminal size, instead of the script's.
    pub(crate) size: Option<(u16, u16)>,
    /// Folder for the frames (`NAME.txt`); without it they go to the output stream.
    pub(crate) dir: Option<PathBuf>,
    /// Also write each frame with its styles as `NAME.ansi`.
    pub(crate) ansi: bool,
    /// An asciicast v2 recording of the whole session.
    pub(crate) cast: Option<PathBuf>,
    /// Existing files may be replaced (`--force`).
    pub(crate) replace: Replace,
    /// What the session's runs may cost.
    pub(crate) limits: crate::limits::Limits,
}

/// Reads and parses a script file.
pub fn load(path: &Path) -> Result<Script> {
    let text = fsio::read_text(path, Kind::Script)?;
    Ok(script::parse(&text, &path.display().to_string())?)
}

/// `cll replay`: runs the script at `path` and writes what `outputs` asks for. Every file it
/// would write is checked first, so a refused one leaves nothing half done.
pub(crate) fn replay_file(registry: &Registry, path: &Path, outputs: &Outputs, out: &mut impl Write) -> Result<()> {
    let mut script = load(path)?;
    script.overrides = script.overrides.clone().limits(outputs.limits);
    let size = outputs.size.unwrap_or(script.size);
    let cast_path = outputs.cast.as_deref();
    // No output may be the script or the scenario file it names, --force or not.
    let scenario = PathBuf::from(script::scenario_source(registry, &script, path));
    let inputs = [path, scenario.as_path()];
    fsio::not_an_input(&cast_path.into_iter().collect::<Vec<_>>(), &inputs)?;
    // The recording's folder must exist before the frames' folder is made.
    if let Some(cast) = cast_path {
        fsio::folder_of(cast)?;
    }
    if let Some(dir) = &outputs.dir {
        let sink = ToDir { dir, ansi: outputs.ansi, replace: outputs.replace };
        let mut planned: Vec<PathBuf> = script
            .commands
            .iter()
            .flat_map(|c| match c {
                Command::Snapshot { name, .. } => sink.paths(name),
                Command::SnapshotJson { name, .. } => vec![sink.state_path(name)],
                _ => Vec::new(),
            })
            .collect();
        planned.extend(cast_path.map(Path::to_path_buf));
        fsio::can_make_dir(dir)?;
        fsio::can_write_all(&planned, outputs.replace)?;
        fsio::not_an_input(&planned.iter().map(PathBuf::as_path).collect::<Vec<_>>(), &inputs)?;
        fsio::make_dir(dir)?;
        let mut counted = Counted { inner: Some(sink), frames: 0, states: 0 };
        let recorded =
            with_cast(cast_path, size, outputs.replace, |cast| run(registry, &script, path, size, &mut counted, cast))?;
        let line = summary(&counted, Some(dir), cast_path.zip(recorded), size);
        fsio::write_out(out, &line)
    } else if let Some(cast) = cast_path {
        fsio::can_write_all(&[cast.to_path_buf()], outputs.replace)?;
        let mut counted = Counted::<ToDir> { inner: None, frames: 0, states: 0 };
        let recorded = with_cast(Some(cast), size, outputs.replace, |recording| {
            run(registry, &script, path, size, &mut counted, recording)
        })?;
        fsio::write_out(out, &summary(&counted, None, Some(cast).zip(recorded), size))
    } else {
        run::<Vec<u8>>(registry, &script, path, size, &mut ToStream(out), None)?;
        out.flush().map_err(Error::io(crate::error::OUTPUT))
    }
}

/// Runs `body` with a recording into `path` (if any), which is written whole at the end or not
/// at all; the frames it holds.
fn with_cast(
    path: Option<&Path>,
    size: (u16, u16),
    replace: Replace,
    body: impl FnOnce(Option<&mut frames::Cast<std::io::BufWriter<fsio::Writing>>>) -> Result<()>,
) -> Result<Option<usize>> {
    let Some(path) = path else { return body(None).map(|()| None) };
    let file = path.display().to_string();
    let out = std::io::BufWriter::new(fsio::create(path, replace)?);
    let mut cast = frames::Cast::new(size.0, size.1, CAST_STEP, out).map_err(Error::io(&file))?;
    body(Some(&mut cast))?;
    let frames = cast.frames();
    let out = cast.finish().map_err(Error::io(&file))?;
    out.into_inner().map_err(|e| Error::io(&file)(e.into_error()))?.commit()?;
    Ok(Some(frames))
}
