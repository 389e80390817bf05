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

/// Walks the lesson on `app` to its end, calling `at` once for every frame a class sees first:
/// a step's question (`asking`), then the step; Enter's other work (the rest of a long
/// narration) is passed over.
pub(super) fn each_frame(app: &mut App, mut at: impl FnMut(&App, usize, bool) -> Result<()>) -> Result<()> {
    let mut last = None;
    let mut same = 0;
    while let Some(state) = app.lesson_run().and_then(|run| run.shown.map(|i| (i, run.asking))) {
        if last != Some(state) {
            at(app, state.0, state.1)?;
            (last, same) = (Some(state), 0);
        }
        if app.lesson_done() {
            break;
        }
        same += 1;
        // A lesson that no longer moves (its run cannot be opened) ends the walk.
        if same > STILL {
            break;
        }
        app.update(Action::NextStep);
    }
    Ok(())
}

/// Enter presses after which a lesson that shows nothing new has stopped moving.
const STILL: usize = 10_000;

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
    let name_of = |app: &App, i: usize, asking: bool| {
        app.lesson_run().map_or_else(String::new, |run| frame_name(&run.lesson, i, asking))
    };
    each_frame(&mut app, |app, i, asking| sink.frame(NamedFrame::of(name_of(app, i, asking), app, size)))
}

/// `cll walkthrough --check`: runs the lesson without a terminal and prints every step's claims
/// with the values measured when the step is shown, and for a step that asks, its answer's
/// claims as measured when the question was asked: none that reads the run on screen may hold
/// then (the screen would show the answer). Fails naming each claim that does not hold.
pub(crate) fn check_lesson(lesson: crate::lesson::Lesson, out: &mut impl Write) -> Result<()> {
    let name = lesson.name.clone();
    let mut report = format!("lesson {}: {}\n", crate::text::clean(&name), crate::text::clean(&lesson.title));
    let mut app = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 })?;
    let (mut claims, mut failed, mut asked) = (0, Vec::new(), String::new());
    each_frame(&mut app, |app, i, asking| {
        let Some(lesson_run) = app.lesson_run() else { return Ok(()) };
        let m = app.lead().moment();
        let step = &lesson_run.lesson.steps[i];
        if asking {
            asked = format!(
                "  asks   {} (asked at episode {}, time step {})\n",
                crate::text::clean(step.question().unwrap_or_default()),
                m.episode,
                m.time_step
            );
            for verdict in &lesson_run.unseen {
                let values = verdict.values();
                let claim = crate::text::clean(&verdict.claim);
                if !verdict.on_screen {
                    asked.push_str(&format!("  off    {claim}  (not on screen; measured {values})\n"));
                } else if verdict.holds {
                    asked.push_str(&format!("  SHOWN  {claim}  (holds when asked: measured {values})\n"));
                    failed.push(format!(
                        "step {}: the answer {} holds when the question is asked",
                        i + 1,
                        verdict.claim
                    ));
                } else {
                    asked.push_str(&format!("  unseen {claim}  (measured {values} when asked)\n"));
                }
            }
            return Ok(());
        }
        report.push_str(&format!(
            "step {} {} (episode {}, time step {})\n",
            i + 1,
            step.when.slug(),
            m.episode,
            m.time_step
        ));
        report.push_str(&std::mem::take(&mut asked));
        for verdict in &lesson_run.verdicts {
            report.push_str(&format!("  {}\n", crate::text::clean(&verdict.to_string())));
            claims += 1;
            if !verdict.holds {
                failed.push(format!("step {}: {} (measured {})", i + 1, verdict.claim, verdict.values()));
            }
        }
        Ok(())
    })?;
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
