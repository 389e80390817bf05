//! `cll walkthrough NAME --handout FILE.md [--student]`: a lesson as a printable Markdown
//! handout. The teacher's gives each step its moment, its question (with the frame it is asked
//! at), its narration, what it checks in words with the values measured when it was shown, and
//! its frame as a text block, drawn without the narration pane (printed above it) and without
//! key hints. The student's gives the questions with room to answer and neither the answers
//! nor what is checked. Both end with the score curves of every run they show played as a
//! figure (an SVG written beside the Markdown) and a glossary of the marks the frames use. The
//! same lesson gives the same handout, byte for byte. Steps are written to the file as they are
//! made, never kept.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::frames;
use super::glossary::Seen;
use crate::error::{Error, Result};
use crate::fsio::{self, Replace};
use crate::lesson::{Lesson, Trigger};
use crate::text::clean;
use crate::ui::{Action, App, Budget};

/// Who a handout is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reader {
    /// Answers, and what each step checks with its measured values.
    Teacher,
    /// Questions with room to answer; no answers, nothing checked.
    Student,
}

/// The size a handout's frames are drawn at unless `--size` says otherwise: wide and tall
/// enough that the panels' lines and rows are not cut.
pub const HANDOUT_SIZE: (u16, u16) = (160, 48);

/// The teacher's handout of `lesson`, its frames `size` large, kept (for tests and small
/// lessons); its figures are named, not written.
pub fn handout(lesson: Lesson, size: (u16, u16)) -> Result<String> {
    handout_for(lesson, size, Reader::Teacher)
}

/// The handout of `lesson` for `reader`, kept; its figures are named, not written.
pub fn handout_for(lesson: Lesson, size: (u16, u16), reader: Reader) -> Result<String> {
    let mut bytes = Vec::new();
    let stem = lesson.name.clone();
    handout_to(lesson, size, reader, &stem, &mut bytes, "the handout", &mut |_, _| Ok(()))?;
    String::from_utf8(bytes).map_err(Error::not_text("the handout is not UTF-8"))
}

/// What a figure is written with: its file name beside the handout, and its SVG.
type Figures<'a> = dyn FnMut(&str, &str) -> Result<()> + 'a;

/// A run's figure, drawn at the last frame of that run the handout shows.
struct Figure {
    run: usize,
    caption: String,
    svg: String,
}

/// The handout of `lesson` onto `out` (`name` names it in errors), each step's text and frame
/// written as it is made and never kept: a lesson of many steps at a large size holds one frame
/// at a time. Each run's figure goes to `figures` as `<stem>-scores-<run>.svg`.
pub(crate) fn handout_to(
    lesson: Lesson,
    size: (u16, u16),
    reader: Reader,
    stem: &str,
    out: &mut impl Write,
    name: &str,
    figures: &mut Figures<'_>,
) -> Result<()> {
    let steps = lesson.steps.len();
    let questions = lesson.steps.iter().filter(|s| s.question().is_some()).count();
    let mut text = format!("# {}\n\n", clean(&lesson.title));
    text.push_str(&match reader {
        Reader::Teacher => format!(
            "Lesson `{}`, {steps} steps, {questions} questions. Every check was measured on the run when its step was \
             shown; a question is asked before the run is played to its step. Every frame is the lab at that moment \
             ({} × {}).\n",
            clean(&lesson.name),
            size.0,
            size.1
        ),
        Reader::Student => format!(
            "{steps} steps, {questions} questions. Every frame is the lab at that moment ({} × {}). A question is \
             asked before the run reaches what answers it: answer it before you read on. The glossary at the end \
             explains the marks.\n",
            size.0, size.1
        ),
    });
    let opens: Vec<usize> = lesson
        .steps
        .iter()
        .scan(1, |run, s| {
            *run += usize::from(s.open.is_some());
            Some(*run)
        })
        .collect();
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 })?.with_handout(true);
    app.update(Action::Resize(size.0, size.1));
    let (mut seen, mut figure, mut asked) = (Seen::default(), None::<Figure>, String::new());
    super::lesson::each_frame(&mut app, |app, i, asking| {
        let Some(lesson_run) = app.lesson_run() else { return Ok(()) };
        let step = &lesson_run.lesson.steps[i];
        let run = opens.get(i).copied().unwrap_or(1);
        if figure.as_ref().is_some_and(|f| f.run != run) {
            text.push_str(&place(figure.take(), stem, figures)?);
        }
        // A student sees an asking step only at its question.
        let shown_to_reader = reader == Reader::Teacher || asking || step.question().is_none();
        let frame = frames::plain(&crate::ui::frame(app, size));
        if shown_to_reader {
            seen.add(&frame);
        }
        // A run shown only before its first episode has no curve to draw: it gets no figure.
        if shown_to_reader && !app.lead().snapshot().curve.is_empty() {
            figure = Some(Figure {
                run,
                caption: caption(app, run),
                svg: super::figure::scores_svg(app.lead(), &caption(app, run))?,
            });
        }
        let m = app.lead().moment();
        let block = format!("\n```text\n{}\n```\n", frame.trim_end_matches('\n'));
        match (reader, asking) {
            (Reader::Student, true) => {
                text.push_str(&format!("\n## Step {} of {steps} · {}\n", i + 1, when_words(&step.when)));
                text.push_str(&block);
                text.push_str(&format!(
                    "\n**Question.** {}\n\n**Your answer:**\n\n{}\n",
                    clean(step.question().unwrap_or_default()),
                    ["___"; 3].join("\n\n")
                ));
            }
            (Reader::Student, false) if step.question().is_none() => {
                text.push_str(&format!("\n## Step {} of {steps} · {}\n\n", i + 1, when_words(&step.when)));
                text.push_str(&format!("{}\n", clean(&step.say)));
                text.push_str(&block);
            }
            (Reader::Student, false) => {}
            (Reader::Teacher, true) => {
                asked = format!(
                    "**Question**, asked at episode {}, time step {}, before the run is played to this step: {}\n{block}\n",
                    m.episode,
                    m.time_step,
                    clean(step.question().unwrap_or_default())
                );
            }
            (Reader::Teacher, false) => {
                text.push_str(&format!(
                    "\n## Step {} of {steps} · {} (episode {}, time step {})\n\n",
                    i + 1,
                    step.when.slug(),
                    m.episode,
                    m.time_step
                ));
                let answer = if asked.is_empty() { "" } else { "**Answer.** " };
                text.push_str(&std::mem::take(&mut asked));
                text.push_str(&format!("{answer}{}\n", clean(&step.say)));
                if !lesson_run.verdicts.is_empty() {
                    text.push_str("\n| Checked | Measured | |\n| --- | --- | --- |\n");
                    for v in &lesson_run.verdicts {
                        let mark = if v.holds { "holds" } else { "**fails**" };
                        let said =
                            crate::lesson::parse_claim(&v.claim).map_or_else(|_| clean(&v.claim), |c| c.sentence());
                        text.push_str(&format!("| {} | {} | {mark} |\n", said.replace('|', "\\|"), v.values()));
                    }
                }
                text.push_str(&block);
            }
        }
        out.write_all(text.as_bytes()).map_err(Error::io(name))?;
        text.clear();
        Ok(())
    })?;
    text.push_str(&place(figure.take(), stem, figures)?);
    text.push_str(&seen.section());
    out.write_all(text.as_bytes()).map_err(Error::io(name))
}

/// A figure's caption: the run and the moment it is drawn at.
fn caption(app: &App, run: usize) -> String {
    let setup = app.lead().setup();
    format!(
        "Run {run}: {} seed {}, {} {}, scores to episode {}",
        clean(&setup.scenario.name),
        setup.seed(),
        crate::named::Named::name(setup.learner()),
        crate::named::Named::name(setup.memory()),
        app.lead().moment().episode
    )
}

/// Writes a run's figure beside the handout and links it.
fn place(figure: Option<Figure>, stem: &str, figures: &mut Figures<'_>) -> Result<String> {
    let Some(figure) = figure else { return Ok(String::new()) };
    let file = format!("{stem}-scores-{}.svg", figure.run);
    figures(&file, &figure.svg)?;
    Ok(format!("\n![{}]({file})\n", figure.caption))
}

/// When a step is shown, in words.
fn when_words(when: &Trigger) -> String {
    match when {
        Trigger::Now => "at once".into(),
        Trigger::LayerStart(k) => format!("when layer {k} starts"),
        Trigger::LayerEnd(k) => format!("at the end of layer {k}"),
        Trigger::FirstForgetting => "at the first forgetting".into(),
        Trigger::Forgetting(s) => format!("when {} is forgotten", clean(s)),
        Trigger::Optimum(s) => format!("when {} reaches its optimum", clean(s)),
        Trigger::LtmReintroduction => "when an action is taken from long-term memory".into(),
        Trigger::Episode(n) => format!("after episode {n}"),
        Trigger::End => "at the end of the run".into(),
    }
}

/// The figures of a handout at `path`: `<stem>-scores-<run>.svg` beside it.
fn figure_path(path: &Path, file: &str) -> PathBuf {
    path.parent().map_or_else(|| PathBuf::from(file), |dir| dir.join(file))
}

/// Writes the handout to `path` as every output is written: never onto one of `inputs` (the
/// lesson's file, the scenario files it names), never over a file unless `replace` allows it;
/// the file appears whole when the last step is written, or not at all. Its figures are
/// written beside it the same way.
pub(crate) fn write_handout(
    lesson: Lesson,
    size: (u16, u16),
    reader: Reader,
    path: &Path,
    replace: Replace,
    inputs: &[&Path],
) -> Result<()> {
    let stem = path.file_stem().map_or_else(|| "handout".to_string(), |s| s.to_string_lossy().into_owned());
    let runs = 1 + lesson.steps.iter().filter(|s| s.open.is_some()).count();
    let mut planned = vec![path.to_path_buf()];
    planned.extend((1..=runs).map(|run| figure_path(path, &format!("{stem}-scores-{run}.svg"))));
    fsio::can_write_all(&planned, replace)?;
    fsio::not_an_input(&planned.iter().map(PathBuf::as_path).collect::<Vec<_>>(), inputs)?;
    let file = path.display().to_string();
    let mut out = std::io::BufWriter::new(fsio::create(path, replace)?);
    let mut written = |name: &str, svg: &str| fsio::write_file(&figure_path(path, name), svg.as_bytes(), replace);
    handout_to(lesson, size, reader, &stem, &mut out, &file, &mut written)?;
    out.into_inner().map_err(|e| Error::io(&file)(e.into_error()))?.commit()
}
