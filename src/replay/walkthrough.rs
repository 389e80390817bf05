//! Walkthroughs without a terminal: a lesson's frames, one per narration step, and
//! `cll walkthrough --check`, which prints every claim the lesson makes with its measured value.

use std::io::Write;
use std::path::Path;

use super::{Kept, NamedFrame, Sink, ToDir, ToStream};
use crate::claim::Shown;
use crate::error::{Error, Result};
use crate::fsio::{self, Replace};
use crate::ui::{Action, App, Budget};

/// The frames of a walkthrough without a terminal: one after each narration step, named
/// `NN-<trigger>`, handed to `sink` one at a time.
pub fn walkthrough(lesson: crate::lesson::Lesson, size: (u16, u16), sink: &mut impl Sink) -> Result<()> {
    let mut app = App::guided(lesson, Budget::Unlimited { episodes_per_tick: 1 })?;
    app.update(Action::Resize(size.0, size.1));
    while let Some((step, slug)) = app.guide().and_then(|g| g.shown.map(|i| (i, g.lesson.steps[i].when.slug()))) {
        sink.frame(NamedFrame::of(format!("{:02}-{slug}", step + 1), &app, size))?;
        if app.lesson_done() {
            break;
        }
        app.update(Action::NextStep);
    }
    Ok(())
}

/// `cll walkthrough --check`: runs the lesson without a terminal and prints every step's claims
/// with the values measured when the step is shown; fails naming each claim that does not hold.
pub fn check_lesson(lesson: crate::lesson::Lesson, out: &mut impl Write) -> Result<()> {
    let name = lesson.name.clone();
    let mut report = format!("lesson {}: {}\n", crate::text::clean(&name), crate::text::clean(&lesson.title));
    let mut app = App::guided(lesson, Budget::Unlimited { episodes_per_tick: 1 })?;
    let (mut claims, mut failed) = (0, Vec::new());
    while let Some(guide) = app.guide() {
        let Some(i) = guide.shown else { break };
        let m = app.lead().moment();
        let slug = guide.lesson.steps[i].when.slug();
        report.push_str(&format!("step {} {slug} (episode {}, time step {})\n", i + 1, m.episode, m.time_step));
        for verdict in &guide.verdicts {
            report.push_str(&format!("  {}\n", crate::text::clean(&verdict.to_string())));
            claims += 1;
            if !verdict.holds {
                failed.push(format!("step {}: {} (measured {})", i + 1, verdict.claim, Shown(verdict.measured)));
            }
        }
        if app.lesson_done() {
            break;
        }
        app.update(Action::NextStep);
    }
    if failed.is_empty() {
        report.push_str(&format!("{claims} claims, all hold\n"));
    }
    out.write_all(report.as_bytes()).and_then(|()| out.flush()).map_err(Error::io("writing the output"))?;
    if failed.is_empty() {
        return Ok(());
    }
    Err(Error::Failed(crate::text::clean(&format!(
        "lesson {name}: {} of {claims} claims fail: {}",
        failed.len(),
        failed.join("; ")
    ))))
}

/// The frames of a walkthrough, kept.
pub fn walkthrough_frames(lesson: crate::lesson::Lesson, size: (u16, u16)) -> Result<Vec<NamedFrame>> {
    let mut kept = Kept::default();
    walkthrough(lesson, size, &mut kept)?;
    Ok(kept.frames)
}

/// `cll walkthrough --headless`: the lesson's frames into `dir`, or onto `out` without one.
/// No frame may land on one of `inputs` (the lesson's file, the scenario files it names).
pub fn write_walkthrough(
    lesson: crate::lesson::Lesson,
    size: (u16, u16),
    dir: Option<&Path>,
    replace: Replace,
    inputs: &[&Path],
    out: &mut impl Write,
) -> Result<()> {
    match dir {
        Some(dir) => {
            let sink = ToDir { dir, ansi: false, replace };
            let names = lesson.steps.iter().enumerate().map(|(i, s)| format!("{:02}-{}", i + 1, s.when.slug()));
            let planned: Vec<_> = names.flat_map(|n| sink.paths(&n)).collect();
            fsio::can_write_all(&planned, replace)?;
            fsio::not_an_input(&planned.iter().map(|p| p.as_path()).collect::<Vec<_>>(), inputs)?;
            fsio::make_dir(dir)?;
            walkthrough(lesson, size, &mut ToDir { ..sink })
        }
        None => {
            walkthrough(lesson, size, &mut ToStream(out))?;
            out.flush().map_err(Error::io("writing the output"))
        }
    }
}
