//! `cll walkthrough NAME --handout FILE.md`: a lesson as a printable Markdown handout. Each step
//! gives its moment, its question, its narration, its claims with the values measured when it
//! was shown, and its frame as a text block, drawn without the narration pane (printed above it)
//! and without key hints. The same lesson gives the same handout, byte for byte. Steps are
//! written to the file as they are made, never kept.

use std::io::Write;
use std::path::Path;

use super::frames;
use crate::error::{Error, Result};
use crate::fsio::{self, Replace};
use crate::lesson::Lesson;
use crate::text::clean;
use crate::ui::{Action, App, Budget};

/// The handout of `lesson`, its frames `size` large, kept (for tests and small lessons).
pub fn handout(lesson: Lesson, size: (u16, u16)) -> Result<String> {
    let mut bytes = Vec::new();
    handout_to(lesson, size, &mut bytes, "the handout")?;
    String::from_utf8(bytes).map_err(Error::not_text("the handout is not UTF-8"))
}

/// The handout of `lesson` onto `out` (`name` names it in errors), each step's text and frame
/// written as it is made and never kept: a lesson of many steps at a large size holds one frame
/// at a time.
pub(crate) fn handout_to(lesson: Lesson, size: (u16, u16), out: &mut impl Write, name: &str) -> Result<()> {
    let steps = lesson.steps.len();
    let mut text = format!("# {}\n\n", clean(&lesson.title));
    text.push_str(&format!(
        "Lesson `{}`, {steps} steps. Every claim was measured on the run when its step was shown; every \
         frame is the lab at that moment ({} × {}).\n",
        clean(&lesson.name),
        size.0,
        size.1
    ));
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 })?.with_handout(true);
    app.update(Action::Resize(size.0, size.1));
    while let Some(lesson_run) = app.lesson_run() {
        let Some(i) = lesson_run.shown else { break };
        let step = &lesson_run.lesson.steps[i];
        let m = app.lead().moment();
        text.push_str(&format!(
            "\n## Step {} of {steps} · {} (episode {}, time step {})\n\n",
            i + 1,
            step.when.slug(),
            m.episode,
            m.time_step
        ));
        if let Some(question) = &step.ask {
            text.push_str(&format!("**Question.** {}\n\n**Answer.** ", clean(question)));
        }
        text.push_str(&format!("{}\n", clean(&step.say)));
        if !lesson_run.verdicts.is_empty() {
            text.push_str("\n| Claim | Measured | |\n| --- | --- | --- |\n");
            for v in &lesson_run.verdicts {
                let mark = if v.holds { "holds" } else { "**fails**" };
                text.push_str(&format!("| `{}` | {} | {mark} |\n", clean(&v.claim), v.values()));
            }
        }
        let frame = frames::plain(&crate::ui::frame(&app, size));
        text.push_str(&format!("\n```text\n{}\n```\n", frame.trim_end_matches('\n')));
        out.write_all(text.as_bytes()).map_err(Error::io(name))?;
        text.clear();
        if app.lesson_done() {
            break;
        }
        // On to the next step (past a question's answer, which the handout has printed).
        if !super::lesson::past_step(&mut app, i) {
            break;
        }
    }
    out.write_all(text.as_bytes()).map_err(Error::io(name))
}

/// Writes the handout to `path` as every output is written: never onto one of `inputs` (the
/// lesson's file, the scenario files it names), never over a file unless `replace` allows it;
/// the file appears whole when the last step is written, or not at all.
pub(crate) fn write_handout(
    lesson: Lesson,
    size: (u16, u16),
    path: &Path,
    replace: Replace,
    inputs: &[&Path],
) -> Result<()> {
    fsio::can_write_all(&[path.to_path_buf()], replace)?;
    fsio::not_an_input(&[path], inputs)?;
    let file = path.display().to_string();
    let mut out = std::io::BufWriter::new(fsio::create(path, replace)?);
    handout_to(lesson, size, &mut out, &file)?;
    out.into_inner().map_err(|e| Error::io(&file)(e.into_error()))?.commit()
}
