//! Headless sessions: replay scripts drive the lab's own [`crate::ui::App::update`] with the
//! keymap's actions and render with its own view code, into frames, styled frames and asciicast
//! recordings.

pub mod frames;
pub mod script;

use std::path::Path;

use ratatui::Terminal;
use ratatui::backend::TestBackend;

pub use script::{Command, Script, ScriptError};

use crate::error::{Error, Result};
use crate::output::write_whole;
use crate::scenario::Overrides;
use crate::ui::{Action, App, Budget, ViewModel, open_labs, render};

/// One frame a script asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedFrame {
    pub name: String,
    pub plain: String,
    pub ansi: String,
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

/// Draws the app's current frame.
pub fn render_app(app: &App, size: (u16, u16)) -> Result<ratatui::buffer::Buffer> {
    let failed = |e: std::convert::Infallible| Error::Failed(format!("drawing a frame: {e}"));
    let mut terminal = Terminal::new(TestBackend::new(size.0, size.1)).map_err(failed)?;
    let vm = ViewModel::build(app);
    terminal.draw(|f| render::draw(f, &vm)).map_err(failed)?;
    Ok(terminal.backend().buffer().clone())
}

/// The app a script starts from, `source` being its scenario as `Lab::open` takes it.
pub fn start(script: &Script, source: &str, size: (u16, u16)) -> Result<App> {
    let overrides = Overrides {
        seed: script.seed,
        learner: script.learner,
        memory: None,
        episodes: script.episodes,
        profile: script.profile,
    };
    let mut app = App::new(open_labs(source, &overrides, script.memory)?, Budget::Unlimited { episodes_per_tick: 1 });
    app.update(Action::Resize(size.0, size.1));
    Ok(app)
}

/// Runs `script` (read from `path`) at `size`.
pub fn run(script: &Script, path: &Path, size: (u16, u16)) -> Result<Session> {
    let source = script::scenario_source(script, path);
    let mut app = start(script, &source, size)?;
    let mut session = Session { frames: Vec::new(), cast: frames::Cast::new(size.0, size.1, CAST_STEP) };
    session.cast.push(&render_app(&app, size)?);
    for command in &script.commands {
        match command {
            Command::Act { action, count, .. } => {
                for _ in 0..*count {
                    app.update(*action);
                }
            }
            Command::Snapshot { name, .. } => {
                let buffer = render_app(&app, size)?;
                session.frames.push(NamedFrame {
                    name: name.clone(),
                    plain: frames::plain(&buffer),
                    ansi: frames::ansi(&buffer),
                });
            }
        }
        session.cast.push(&render_app(&app, size)?);
        if app.quit {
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
    while let Some((step, slug)) = app.guide.as_ref().and_then(|g| g.shown.map(|i| (i, g.lesson.steps[i].when.slug())))
    {
        let buffer = render_app(&app, size)?;
        frames.push(NamedFrame {
            name: format!("{:02}-{slug}", step + 1),
            plain: frames::plain(&buffer),
            ansi: frames::ansi(&buffer),
        });
        if app.lesson_done() {
            break;
        }
        app.update(Action::Advance);
    }
    Ok(frames)
}

/// Reads and parses a script file.
pub fn load(path: &Path) -> Result<Script> {
    let file = path.to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Usage(format!("{file}: file: cannot be read: {e}")))?;
    Ok(script::parse(&text, &file)?)
}

/// Writes every frame into `dir` as `NAME.txt` (and `NAME.ansi` with `ansi`).
pub fn write_frames(dir: &Path, frames: &[NamedFrame], ansi: bool) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io { context: dir.display().to_string(), source })?;
    for frame in frames {
        write_whole(&dir.join(format!("{}.txt", frame.name)), frame.plain.as_bytes())?;
        if ansi {
            write_whole(&dir.join(format!("{}.ansi", frame.name)), frame.ansi.as_bytes())?;
        }
    }
    Ok(())
}
