//! Lessons without a terminal: a lesson's frames, one per narration step (`cll walkthrough
//! --headless`), and `cll walkthrough --check`, which prints every claim the lesson makes with
//! its measured value.

use std::io::Write;
use std::path::Path;

use super::{Kept, NamedFrame, Sink, ToDir, ToStream};
use crate::error::{Error, Result};
use crate::fsio::{self, Replace};
use crate::ui::{Action, App, Budget};

/// The name of step `i`'s frame (`NN-<trigger>`), or of its question's (`NN-<trigger>-question`).
pub(crate) fn frame_name(lesson: &crate::lesson::Lesson, i: usize, question: bool) -> String {
    let slug = lesson.steps.get(i).map_or_else(String::new, |s| s.when.slug());
    format!("{:02}-{slug}{}", i + 1, if question { "-question" } else { "" })
}

/// Every frame name of a lesson, in order.
pub fn frame_names(lesson: &crate::lesson::Lesson) -> Vec<String> {
    let mut names = Vec::new();
    for (i, step) in lesson.steps.iter().enumerate() {
        if step.ask.is_some() {
            names.push(frame_name(lesson, i, true));
        }
        names.push(frame_name(lesson, i, false));
    }
    names
}

/// The frames of a lesson without a terminal: one after each narration step, named
/// `NN-<trigger>` (and before it `NN-<trigger>-question` for a step that asks), handed to
/// `sink` one at a time.
pub fn lesson_frames_to(
    lesson: crate::lesson::Lesson,
    size: (u16, u16),
    present: bool,
    sink: &mut impl Sink,
) -> Result<()> {
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 })?.with_present(present);
    app.update(Action::Resize(size.0, size.1));
    while let Some(name) = app.lesson_run().and_then(|run| run.shown.map(|i| frame_name(&run.lesson, i, run.asking))) {
        sink.frame(NamedFrame::of(name, &app, size))?;
        if app.lesson_done() {
            break;
        }
        app.update(Action::NextStep);
    }
    Ok(())
}

/// `cll walkthrough --check`: runs the lesson without a terminal and prints every step's claims
/// with the values measured when the step is shown; fails naming each claim that does not hold.
pub(crate) fn check_lesson(lesson: crate::lesson::Lesson, out: &mut impl Write) -> Result<()> {
    let name = lesson.name.clone();
    let mut report = format!("lesson {}: {}\n", crate::text::clean(&name), crate::text::clean(&lesson.title));
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 })?;
    let (mut claims, mut failed) = (0, Vec::new());
    while let Some(lesson_run) = app.lesson_run() {
        let Some(i) = lesson_run.shown else { break };
        let m = app.lead().moment();
        let slug = lesson_run.lesson.steps[i].when.slug();
        report.push_str(&format!("step {} {slug} (episode {}, time step {})\n", i + 1, m.episode, m.time_step));
        if let Some(question) = &lesson_run.lesson.steps[i].ask {
            report.push_str(&format!("  asks   {}\n", crate::text::clean(question)));
        }
        for verdict in &lesson_run.verdicts {
            report.push_str(&format!("  {}\n", crate::text::clean(&verdict.to_string())));
            claims += 1;
            if !verdict.holds {
                failed.push(format!("step {}: {} (measured {})", i + 1, verdict.claim, verdict.values()));
            }
        }
        if app.lesson_done() {
            break;
        }
        // On to the next step, past a question's answer (its claims are printed already).
        if !past_step(&mut app, i) {
            break;
        }
    }
    if failed.is_empty() {
        report.push_str(&format!("{claims} claims, all hold\n"));
    }
    out.write_all(report.as_bytes()).and_then(|()| out.flush()).map_err(Error::io(crate::error::OUTPUT))?;
    if failed.is_empty() {
        return Ok(());
    }
    Err(Error::CheckFailed(crate::text::clean(&format!(
        "lesson {name}: {} of {claims} claims fail: {}",
        failed.len(),
        failed.join("; ")
    ))))
}

/// The frames of a lesson, kept.
pub fn lesson_frames(lesson: crate::lesson::Lesson, size: (u16, u16)) -> Result<Vec<NamedFrame>> {
    presenter_frames(lesson, size, false)
}

/// The frames of a lesson in the presenter layout (or not), kept.
pub fn presenter_frames(lesson: crate::lesson::Lesson, size: (u16, u16), present: bool) -> Result<Vec<NamedFrame>> {
    let mut kept = Kept::default();
    lesson_frames_to(lesson, size, present, &mut kept)?;
    Ok(kept.frames)
}

/// `cll walkthrough --headless`: the lesson's frames into `dir`, or onto `out` without one.
/// No frame may land on one of `inputs` (the lesson's file, the scenario files it names).
#[allow(clippy::too_many_arguments)]
pub fn write_lesson_frames(
    lesson: crate::lesson::Lesson,
    size: (u16, u16),
    present: bool,
    dir: Option<&Path>,
    replace: Replace,
    inputs: &[&Path],
    out: &mut impl Write,
) -> Result<()> {
    match dir {
        Some(dir) => {
            let sink = ToDir { dir, ansi: false, replace };
            let planned: Vec<_> = frame_names(&lesson).iter().flat_map(|n| sink.paths(n)).collect();
            fsio::can_make_dir(dir)?;
            fsio::can_write_all(&planned, replace)?;
            fsio::not_an_input(&planned.iter().map(|p| p.as_path()).collect::<Vec<_>>(), inputs)?;
            fsio::make_dir(dir)?;
            lesson_frames_to(lesson, size, present, &mut ToDir { ..sink })
        }
        None => {
            lesson_frames_to(lesson, size, present, &mut ToStream(out))?;
            out.flush().map_err(Error::io(crate::error::OUTPUT))
        }
    }
}

/// Moves a lesson on from step `i`, past its question's answer if it asks one; false when no
/// other step follows.
pub(super) fn past_step(app: &mut App, i: usize) -> bool {
    while app.lesson_run().and_then(|run| run.shown) == Some(i) && !app.lesson_done() {
        app.update(Action::NextStep);
    }
    app.lesson_run().and_then(|run| run.shown) != Some(i)
}
