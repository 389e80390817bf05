//! `cll walkthrough`: which form of a lesson is asked for (a handout, its claims checked, its
//! frames written, or the lab following it) and the lesson's inputs that no output may replace.

use std::io::Write;
use std::path::Path;

use crate::error::Result;
use crate::fsio::Replace;

/// What `cll walkthrough` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct WalkthroughOptions {
    /// The lesson, built-in or a file (the built-in `lotz` when `None`).
    pub(crate) name: Option<String>,
    /// Write every step's frame instead of opening the lab.
    pub(crate) headless: bool,
    /// With `headless`: the folder for the frames (the output stream without one).
    pub(crate) dir: Option<String>,
    pub(crate) replace: Replace,
    /// The frames' size (`--size`); each output has its own default.
    pub(crate) size: Option<(u16, u16)>,
    /// Print every claim with its measured value instead.
    pub(crate) check: bool,
    /// The presenter layout.
    pub(crate) present: bool,
    /// Write the lesson as a Markdown handout into this file instead.
    pub(crate) handout: Option<String>,
    /// The handout is a student's: questions without answers, nothing checked.
    pub(crate) student: bool,
    /// List the built-in lessons with their titles instead.
    pub(crate) list: bool,
    /// What the lesson's runs may cost.
    pub(crate) limits: crate::limits::Limits,
}

/// `cll walkthrough`: the lesson as a handout, checked, its frames written, or in the lab.
pub(crate) fn walkthrough_command(options: &WalkthroughOptions, mut out: &mut dyn Write) -> Result<()> {
    if options.list {
        return list_lessons(out);
    }
    let lesson = crate::lesson::load_within(options.name.as_deref().unwrap_or("lotz"), &options.limits)?;
    // The lesson's file and every scenario file it opens are inputs.
    let requests = std::iter::once(&lesson.run).chain(lesson.steps.iter().filter_map(|s| s.open.as_ref()));
    let input_names: Vec<String> = options.name.iter().cloned().chain(requests.map(|r| r.source.clone())).collect();
    let inputs: Vec<&Path> = input_names.iter().map(Path::new).collect();
    if let Some(file) = &options.handout {
        let reader = if options.student { super::handout::Reader::Student } else { super::handout::Reader::Teacher };
        let size = options.size.unwrap_or(super::handout::HANDOUT_SIZE);
        super::handout::write_handout(lesson, size, reader, Path::new(file), options.replace, &inputs)
    } else if options.check {
        super::lesson::check_lesson(lesson, &mut out)
    } else if options.headless {
        let dir = options.dir.as_deref().map(Path::new);
        super::lesson::write_lesson_frames(
            lesson,
            options.size.unwrap_or(FRAME_SIZE),
            options.present,
            dir,
            options.replace,
            &inputs,
            &mut out,
        )
    } else {
        crate::ui::run_lesson(lesson, options.present)
    }
}

/// The size of `--headless` frames unless `--size` says otherwise.
pub(crate) const FRAME_SIZE: (u16, u16) = (100, 32);

/// `cll walkthrough --list`: every built-in lesson, its name and title, one a line.
fn list_lessons(out: &mut dyn Write) -> Result<()> {
    let mut text = String::new();
    let width = crate::lesson::BUILTIN_LESSONS.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, _) in crate::lesson::BUILTIN_LESSONS {
        let lesson = crate::lesson::load(name)?;
        text.push_str(&format!("{name:<width$}  {}\n", crate::text::clean(&lesson.title)));
    }
    crate::fsio::write_out(out, &text)
}
