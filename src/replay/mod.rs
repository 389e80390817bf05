//! Headless sessions: replay scripts drive the lab's own [`crate::ui::App::update`] with the
//! keymap's actions and render with its own view code, into frames, styled frames and asciicast
//! recordings.

pub mod frames;
pub mod script;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use script::{Command, Script, ScriptError};

use crate::error::{Error, Result};
use crate::output::write_whole;
use crate::ui::{Action, App, Budget, open_labs};

/// One frame a script asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedFrame {
    pub name: String,
    pub plain: String,
    pub ansi: String,
}

impl NamedFrame {
    fn of(name: String, app: &App, size: (u16, u16)) -> Self {
        let buffer = crate::ui::frame(app, size);
        Self { name, plain: frames::plain(&buffer), ansi: frames::ansi(&buffer) }
    }
}

/// What a replay produced.
#[derive(Clone, Debug)]
pub struct Session {
    pub frames: Vec<NamedFrame>,
    /// The whole session, a frame after every command.
    pub cast: frames::Cast,
}

/// Seconds between the frames of a recording.
pub const CAST_STEP: f64 = 0.5;

/// The app a script starts from, `source` being its scenario as `Lab::open` takes it.
pub fn start(script: &Script, source: &str, size: (u16, u16)) -> Result<App> {
    let mut app =
        App::new(open_labs(source, &script.overrides, script.memory)?, Budget::Unlimited { episodes_per_tick: 1 });
    app.update(Action::Resize(size.0, size.1));
    Ok(app)
}

/// Runs `script` (read from `path`) at `size`.
pub fn run(script: &Script, path: &Path, size: (u16, u16)) -> Result<Session> {
    let source = script::scenario_source(script, path);
    let mut app = start(script, &source, size)?;
    let mut session = Session { frames: Vec::new(), cast: frames::Cast::new(size.0, size.1, CAST_STEP) };
    session.cast.push(&crate::ui::frame(&app, size));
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
            Command::Snapshot { name, .. } => session.frames.push(NamedFrame::of(name.clone(), &app, size)),
        }
        session.cast.push(&crate::ui::frame(&app, size));
        if app.quit() {
            break;
        }
    }
    Ok(session)
}

/// The frames of a walkthrough without a terminal: one after each narration step, named
/// `NN-<trigger>`.
pub fn walkthrough_frames(lesson: crate::lesson::Lesson, size: (u16, u16)) -> Result<Vec<NamedFrame>> {
    let mut app = App::guided(lesson, Budget::Unlimited { episodes_per_tick: 1 })?;
    app.update(Action::Resize(size.0, size.1));
    let mut frames = Vec::new();
    while let Some((step, slug)) = app.guide().and_then(|g| g.shown.map(|i| (i, g.lesson.steps[i].when.slug()))) {
        frames.push(NamedFrame::of(format!("{:02}-{slug}", step + 1), &app, size));
        if app.lesson_done() {
            break;
        }
        app.update(Action::NextStep);
    }
    Ok(frames)
}

/// Writes the frames of a walkthrough into `dir`.
pub fn write_walkthrough(lesson: crate::lesson::Lesson, size: (u16, u16), dir: &Path) -> Result<()> {
    write_frames(dir, &walkthrough_frames(lesson, size)?, false)
}

/// Reads and parses a script file.
pub fn load(path: &Path) -> Result<Script> {
    let file = path.to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Usage(format!("{file}: file: cannot be read: {e}")))?;
    Ok(script::parse(&text, &file)?)
}

/// Where a replay's frames go.
#[derive(Clone, Debug, Default)]
pub struct Outputs {
    /// Terminal size, instead of the script's.
    pub size: Option<(u16, u16)>,
    /// Folder for the frames (`NAME.txt`); without it they go to the output stream.
    pub dir: Option<PathBuf>,
    /// Also write each frame with its styles as `NAME.ansi`.
    pub ansi: bool,
    /// An asciicast v2 recording of the whole session.
    pub cast: Option<PathBuf>,
}

/// `cll replay`: runs the script at `path` and writes what `outputs` asks for.
pub fn replay_file(path: &Path, outputs: &Outputs, out: &mut impl Write) -> Result<()> {
    let script = load(path)?;
    let session = run(&script, path, outputs.size.unwrap_or(script.size))?;
    match &outputs.dir {
        Some(dir) => write_frames(dir, &session.frames, outputs.ansi)?,
        None => {
            for frame in &session.frames {
                out.write_all(format!("── {} ──\n{}", frame.name, frame.plain).as_bytes())
                    .map_err(Error::io("writing the output"))?;
            }
            out.flush().map_err(Error::io("writing the output"))?;
        }
    }
    if let Some(cast) = &outputs.cast {
        write_whole(cast, session.cast.to_text().as_bytes())?;
    }
    Ok(())
}

/// Writes every frame into `dir` as `NAME.txt` (and `NAME.ansi` with `ansi`).
pub fn write_frames(dir: &Path, frames: &[NamedFrame], ansi: bool) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(Error::io(dir.display().to_string()))?;
    for frame in frames {
        write_whole(&dir.join(format!("{}.txt", frame.name)), frame.plain.as_bytes())?;
        if ansi {
            write_whole(&dir.join(format!("{}.ansi", frame.name)), frame.ansi.as_bytes())?;
        }
    }
    Ok(())
}
